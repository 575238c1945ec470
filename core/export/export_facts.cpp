#include "export_facts.h"

#include "gts/common/numbers.h"

namespace gts::detail {

ExportFacts exportFacts(const AnnotationDocument& doc, const ExportOptions& o,
                        const ExportReport& r) {
  const Dataset& d = doc.dataset();
  const Corrections& c = doc.corrections();
  ExportFacts f;
  f.source = "`" + d.root().string() + "` (" + d.format() + "), " +
             std::to_string(d.scenes().size()) + " scenes";
  f.corrections = c.empty()
                      ? std::string("Corrections: none (the source's ground truth).")
                      : "Corrections: " + std::to_string(c.instances.size()) + " instance edits, " +
                            std::to_string(c.rejected.size()) + " rejected hypotheses, " +
                            std::to_string(c.log.size()) + " change-log entries.";
  const LabelPolicy& p = o.visibility.policy;
  if (o.recomputeVisibility)
    f.visibility =
        "recomputed at the corrected poses, rule " + std::string(toString(o.visibility.rule)) +
        ", delta " + formatGeneral(o.visibility.delta * 1e3, 6) +
        " mm; auto labels: fully occluded below " + formatGeneral(p.fullyOccludedBelow, 6) +
        ", partial below " + formatGeneral(p.partialBelow, 6) + "; Willow-20 from " +
        formatGeneral(p.twentyThreshold, 6);
  f.views = r.views;
  f.computed = r.computedInstances;
  f.kept = r.keptInstances;
  f.notes = r.notes;
  return f;
}

std::vector<std::string> preambleLines(const ExportFacts& f) {
  std::vector<std::string> lines;
  lines.push_back("Source: " + f.source + ", " + std::to_string(f.views) + " views.");
  lines.push_back(f.corrections);
  lines.push_back(f.visibility.empty()
                      ? std::string("Visibility: not recomputed (the document's fractions and "
                                    "labels).")
                      : "Visibility: " + f.visibility + "; " + std::to_string(f.computed) +
                            " instances computed, " + std::to_string(f.kept) +
                            " kept as they were.");
  for (const std::string& n : f.notes)
    lines.push_back("Note: " + n);
  return lines;
}

nlohmann::json exportFactsJson(const ExportFacts& f) {
  return {{"source", f.source}, {"corrections", f.corrections}, {"visibility", f.visibility},
          {"views", f.views},   {"computed", f.computed},       {"kept", f.kept},
          {"notes", f.notes}};
}

ExportFacts exportFactsFromJson(const nlohmann::json& j) {
  ExportFacts f;
  f.source = j.at("source").get<std::string>();
  f.corrections = j.at("corrections").get<std::string>();
  f.visibility = j.at("visibility").get<std::string>();
  f.views = j.at("views").get<int>();
  f.computed = j.at("computed").get<int>();
  f.kept = j.at("kept").get<int>();
  f.notes = j.at("notes").get<std::vector<std::string>>();
  return f;
}

}  // namespace gts::detail
