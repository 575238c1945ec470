// Reading one 640 x 480 view from disk - what a cold view switch in the window starts with. A
// Willow view is a binary_compressed PCD (Kinect layout: x y z rgb) plus its pose files.
// - BM_ReadOrganizedPcd: the PCD alone, into the XYZ and colour images the views use.
// - BM_LoadView: the whole view through the dataset (cloud, depth, colour, instances).
// The small preset (640 x 480 views) is written once to a temp folder and not measured.
// Target: a view read in <= 40 ms, so that a cold switch (read + visibility + upload) stays
// within the window's 150 ms.
#include <benchmark/benchmark.h>

#include "bench_check.h"

#include <unistd.h>
#include <cmath>
#include <filesystem>

#include "gts/dataset/dataset.h"
#include "gts/io/open_dataset.h"
#include "gts/io/pcd_io.h"
#include "gts/synth/synthesize.h"

namespace {

namespace fs = std::filesystem;
using namespace gts;

fs::path made;  // the dataset written, removed at the end

const fs::path& smallDataset() {
  static const fs::path root = [] {
    const fs::path out =
        fs::temp_directory_path() / ("gts_bench_read_view_" + std::to_string(::getpid()));
    SynthOptions o = SynthOptions::small();
    o.scenes = 1;
    o.viewsPerScene = 2;
    o.trainingViews = 2;
    o.force = true;
    NullProgress quiet;
    synthesizeDataset(o, out, quiet);
    made = out;
    return out;
  }();
  return root;
}

fs::path firstCloud(const fs::path& root) {
  for (const auto& e : fs::recursive_directory_iterator(root / "test_set"))
    if (e.path().extension() == ".pcd") return e.path();
  return {};
}

int validPoints(const cv::Mat& xyz) {
  int n = 0;
  for (int r = 0; r < xyz.rows; ++r)
    for (int c = 0; c < xyz.cols; ++c)
      n += std::isfinite(xyz.at<cv::Vec3f>(r, c)[2]);
  return n;
}

void BM_ReadOrganizedPcd(benchmark::State& state) {
  const fs::path file = firstCloud(smallDataset());
  OrganizedCloud cloud;
  for (auto _ : state) {
    cloud = readOrganizedPcd(file);
    benchmark::DoNotOptimize(cloud.xyz.data);
  }
  const int valid = validPoints(cloud.xyz);
  bench::check(state,
               cloud.xyz.rows == 480 && cloud.xyz.cols == 640 && !cloud.color.empty() &&
                   valid > 640 * 480 / 2,
               "read " + std::to_string(cloud.xyz.cols) + " x " + std::to_string(cloud.xyz.rows) +
                   " with " + std::to_string(valid) + " valid points");
  state.counters["valid_points"] = valid;
  state.counters["file_MB"] = double(fs::file_size(file)) / 1e6;
}
BENCHMARK(BM_ReadOrganizedPcd)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_LoadView(benchmark::State& state) {
  const auto dataset = openDataset(smallDataset());
  // A cache of one view, and the two views in turn: every read is a miss, as on a cold switch.
  dataset->setCacheCapacity(1);
  std::size_t next = 0;
  std::shared_ptr<const View> loaded;
  for (auto _ : state) {
    loaded = dataset->view(0, next);
    next = 1 - next;
    benchmark::DoNotOptimize(loaded->depth.data);
  }
  const View& view = *loaded;
  bench::check(state,
               view.depth.cols == 640 && view.depth.rows == 480 && !view.instances.empty() &&
                   !view.color.empty(),
               "the view loaded is " + std::to_string(view.depth.cols) + " x " +
                   std::to_string(view.depth.rows) + " with " +
                   std::to_string(view.instances.size()) + " instances");
  state.counters["instances"] = double(view.instances.size());
}
BENCHMARK(BM_LoadView)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  const int rc = gts::bench::runBenchmarks(argc, argv);
  std::error_code ignored;
  if (!made.empty()) fs::remove_all(made, ignored);
  return rc;
}
