#include "ground_truth_source.h"

#include <filesystem>
#include <iostream>

#include "gts/annotate/project.h"
#include "gts/io/open_dataset.h"

namespace gts::cli {

InstancesOf GroundTruthSource::instancesOf() const {
  return [this](std::size_t s, std::size_t v) {
    return document ? document->instances(s, v) : dataset->instances(s, v);
  };
}

GroundTruthSource openGroundTruth(const std::string& source, const std::string& verb) {
  GroundTruthSource g;
  if (std::filesystem::path(source).extension() == ".gtsproj") {
    const Project project = readProject(source);
    g.dataset = openDataset(project.dataset);
    g.document =
        std::make_unique<AnnotationDocument>(AnnotationDocument::fromProject(g.dataset, project));
    std::cerr << verb << " the corrected labels of " << source << " ("
              << project.corrections.log.entries().size() << " logged changes)\n";
  } else {
    g.dataset = openDataset(source);
  }
  return g;
}

}  // namespace gts::cli
