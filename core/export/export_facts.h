#pragma once
// What changes.md says first about an export (private to core/export): where it came from and
// how it was made. The counts are kept apart from the text around them, so that `merge export`
// can sum the shards' counts and say what a single export would have said.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "gts/annotate/document.h"
#include "gts/export/export.h"

namespace gts::detail {

struct ExportFacts {
  std::string source;       // "`ROOT` (FORMAT), N scenes"
  std::string corrections;  // the corrections line, whole
  std::string visibility;  // how visibility was recomputed, up to its counts; empty when it was not
  int views = 0, computed = 0, kept = 0;
  std::vector<std::string> notes;
};

ExportFacts exportFacts(const AnnotationDocument& doc, const ExportOptions& options,
                        const ExportReport& report);
std::vector<std::string> preambleLines(const ExportFacts& facts);

nlohmann::json exportFactsJson(const ExportFacts& facts);
ExportFacts exportFactsFromJson(const nlohmann::json& j);

}  // namespace gts::detail
