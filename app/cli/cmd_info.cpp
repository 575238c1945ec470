// gtstudio-cli info: what a dataset holds.
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "gts/dataset/summary.h"
#include "gts/io/open_dataset.h"
#include "stderr_progress.h"

namespace gts::cli {

namespace {
const VisibilityLabel kLabels[] = {VisibilityLabel::Visible, VisibilityLabel::Partial,
                                   VisibilityLabel::FullyOccluded, VisibilityLabel::Ignore,
                                   VisibilityLabel::Unknown};

int count(const std::map<VisibilityLabel, int>& m, VisibilityLabel l) {
  auto it = m.find(l);
  return it == m.end() ? 0 : it->second;
}

void printText(const Dataset& d, const DatasetSummary& s, bool perScene) {
  std::cout << "dataset:   " << d.root().string() << "\n"
            << "format:    " << s.format << "\n"
            << "models:    " << s.models << " (" << s.modelsWithMesh << " with mesh, "
            << s.trainingViews << " training views)\n"
            << "scenes:    " << s.scenes << "\n"
            << "views:     " << s.views << " (" << s.viewsWithCameraPose << " with camera pose)\n"
            << "instances: " << s.instances << " (" << s.withFraction << " with visible fraction)\n"
            << "labels:   ";
  for (auto l : kLabels)
    std::cout << " " << toString(l) << "=" << count(s.labels, l);
  std::cout << "\n";
  if (d.gravity)
    std::cout << "gravity:   " << d.gravity->x() << " " << d.gravity->y() << " " << d.gravity->z()
              << "\n";
  for (const auto& n : d.notes)
    std::cout << "note:      " << n << "\n";
  if (!perScene) return;
  std::size_t k = 0;
  for (const auto& scene : d.scenes()) {
    int inst = 0;
    for (std::size_t v = 0; v < scene.views.size(); ++v)
      inst += s.perView[k++].instances;
    std::cout << "  scene " << std::setw(3) << scene.id << "  " << std::left << std::setw(28)
              << scene.name << std::right << std::setw(4) << scene.views.size() << " views "
              << std::setw(5) << inst << " instances\n";
  }
}

nlohmann::json toJson(const Dataset& d, const DatasetSummary& s) {
  nlohmann::json labels;
  for (auto l : kLabels)
    labels[toString(l)] = count(s.labels, l);
  nlohmann::json scenes = nlohmann::json::array();
  for (const auto& scene : d.scenes())
    scenes.push_back({{"id", scene.id}, {"name", scene.name}, {"views", scene.views.size()}});
  return {{"dataset", d.root().string()},
          {"format", s.format},
          {"models", s.models},
          {"models_with_mesh", s.modelsWithMesh},
          {"training_views", s.trainingViews},
          {"scenes", s.scenes},
          {"views", s.views},
          {"instances", s.instances},
          {"with_fraction", s.withFraction},
          {"labels", labels},
          {"scene_list", scenes},
          {"notes", d.notes}};
}
}  // namespace

void addInfoCommand(CLI::App& app, int& exitCode) {
  struct Args {
    std::string dataset;
    bool json = false, scenes = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "info", "Show a dataset's format, scenes, views, models, instances and label counts");
  cmd->add_option("DATASET", args->dataset, "Dataset folder (Willow/Challenge, BOP, PCD folder)")
      ->required();
  cmd->add_flag("--json", args->json, "Print JSON instead of text");
  cmd->add_flag("--scenes", args->scenes, "List every scene");
  cmd->callback([args, &exitCode]() {
    auto dataset = openDataset(args->dataset);
    StderrProgress progress;
    const DatasetSummary s = summarizeDataset(*dataset, progress);
    progress.done();
    if (args->json)
      std::cout << toJson(*dataset, s).dump(2) << "\n";
    else
      printText(*dataset, s, args->scenes);
    exitCode = kOk;
  });
}

}  // namespace gts::cli
