// Opening a dataset of 24 scenes x 20 views must take well under a second: opening reads only
// the index. The dataset is written once with the real Willow and BOP writers (small images, 8
// instances per view), then opened repeatedly.
#include <benchmark/benchmark.h>

#include "bench_check.h"

#include <unistd.h>
#include <filesystem>
#include <fstream>

#include "gts/dataset/summary.h"
#include "gts/io/dataset_writer.h"
#include "gts/io/open_dataset.h"

namespace fs = std::filesystem;

namespace {

fs::path makeDataset(gts::DatasetFormat format) {
  const fs::path root =
      fs::temp_directory_path() /
      ("gts_bench_open_" + std::string(gts::toString(format)) + "_" + std::to_string(::getpid()));
  if (fs::exists(root / "done")) return root;
  auto writer = gts::makeDatasetWriter(format, root, {true});
  gts::CameraIntrinsics k{52.5, 52.5, 31.5, 23.5, 64, 48};
  for (int s = 1; s <= 24; ++s) {
    gts::SceneInfo scene;
    scene.id = s;
    scene.name = "T_" + std::string(s < 10 ? "0" : "") + std::to_string(s) + "_bench";
    for (int v = 0; v < 20; ++v) {
      gts::View view;
      view.sceneId = s;
      view.viewId = v;
      view.intrinsics = k;
      view.color = cv::Mat(48, 64, CV_8UC3, cv::Scalar(40, 80, 120));
      view.depth = cv::Mat(48, 64, CV_32F, cv::Scalar(1.0f));
      for (int i = 0; i < 8; ++i) {
        gts::GtInstance g;
        g.objectId = i + 1;
        g.pose.translation() = Eigen::Vector3d(0.05 * i, 0, 1.0);
        g.visibleFraction = 0.5;
        view.instances.push_back(g);
      }
      writer->writeView(scene, view);
    }
  }
  writer->finish();
  std::ofstream(root / "done") << "1";
  return root;
}

void openDataset(benchmark::State& state, gts::DatasetFormat format) {
  const fs::path root = makeDataset(format);
  std::size_t views = 0;
  for (auto _ : state) {
    auto d = gts::openDataset(root);
    views = d->viewCount();
    benchmark::DoNotOptimize(views);
  }
  gts::bench::check(state, views == 24 * 20, "opened " + std::to_string(views) + " views, not 480");
  state.counters["views"] = double(views);
}

void summarize(benchmark::State& state, gts::DatasetFormat format) {
  const fs::path root = makeDataset(format);
  auto d = gts::openDataset(root);
  gts::NullProgress quiet;
  int instances = 0;
  for (auto _ : state) {
    auto s = gts::summarizeDataset(*d, quiet);
    instances = s.instances;
    benchmark::DoNotOptimize(s.instances);
  }
  gts::bench::check(state, instances == 24 * 20 * 8,
                    "summary counts " + std::to_string(instances) + " instances, not 3840");
}

BENCHMARK_CAPTURE(openDataset, willow_24x20, gts::DatasetFormat::Willow)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(openDataset, bop_24x20, gts::DatasetFormat::Bop)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(summarize, willow_24x20_all_annotations, gts::DatasetFormat::Willow)
    ->Unit(benchmark::kMillisecond);

}  // namespace

GTS_BENCHMARK_MAIN()
