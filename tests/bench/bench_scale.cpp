// Scale figures for batch runs over datasets of BOP's size (tens of thousands of images).
// - BM_VisibilityPerCore/<workers>: computeDatasetVisibility over a BOP-layout dataset written
//   by the generator (2 scenes x 8 views of 640 x 480, 4 to 6 objects each; loading the PNGs
//   included) with 1 worker (each view's renders on every core): views per second; and with a
//   worker per core (0; each renders on its own core): views per second per core.
// - BM_Open50kViews: opening a synthetic BOP tree of 50,000 views (50 scenes x 1,000 views,
//   3 instances each, 4 x 4 images: the index is what opening reads), and the heap it keeps.
// - The extrapolation, printed by BM_Extrapolate50kOn16Cores: 50,000 images on 16 cores from
//   the per-core rate with a worker per core (every core busy, as on a loaded node) plus the
//   measured opening time; the target is under an hour.
#include <benchmark/benchmark.h>

#include "bench_check.h"

#include <malloc.h>
#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <thread>
#include <vector>

#include "gts/io/open_dataset.h"
#include "gts/synth/synthesize.h"
#include "gts/visibility/accuracy.h"
#include "gts/visibility/dataset_visibility.h"

namespace {

namespace fs = std::filesystem;
using namespace gts;

constexpr int kBigScenes = 50, kBigViewsPerScene = 1000;
constexpr double kTargetViews = 50000, kTargetCores = 16, kTargetSeconds = 3600;

// Removed when the process ends: the 50,000-view tree is 100,000 directory entries.
fs::path tempRoot(const std::string& name) {
  static std::vector<fs::path> made;
  if (made.empty())
    std::atexit([] {
      std::error_code ec;
      for (const fs::path& p : made)
        fs::remove_all(p, ec);
    });
  made.push_back(fs::temp_directory_path() /
                 ("gts_bench_scale_" + name + "_" + std::to_string(::getpid())));
  return made.back();
}

const fs::path& bopDataset() {
  static const fs::path root = [] {
    const fs::path r = tempRoot("bop");
    SynthOptions o = SynthOptions::small();
    o.format = DatasetFormat::Bop;
    o.scenes = 2;
    o.viewsPerScene = 8;
    o.force = true;
    NullProgress quiet;
    synthesizeDataset(o, r, quiet);
    return r;
  }();
  return root;
}

// The measured figures the extrapolation uses (set by the benchmarks before it runs).
struct Measured {
  double viewsPerSecondPerCore = 0;  // a worker per core
  double openSeconds = 0;
} measured;

void BM_VisibilityPerCore(benchmark::State& state) {
  // 0: a worker per core, each rendering on its own core (as a batch run on a node does).
  const int cores = std::max(1, int(std::thread::hardware_concurrency()));
  const int workers = state.range(0) > 0 ? int(state.range(0)) : cores;
  auto dataset = openDataset(bopDataset());
  DatasetVisibilityOptions o;
  o.threads = workers;
  NullProgress quiet;
  DatasetVisibility r;
  double seconds = 0;
  std::size_t views = 0;
  for (auto _ : state) {
    r = computeDatasetVisibility(*dataset, o, quiet);
    seconds += r.seconds;
    views += r.views.size();
  }
  // Right answers, not only fast ones: every instance computed, close to the generator's exact
  // fractions.
  const AccuracyReport a = scoreAccuracy(r);
  bench::check(state,
               r.skippedInstanceCount() == 0 && a.instances == r.instanceCount() && a.instances > 0,
               "not every instance was computed and scored");
  bench::check(state, a.occluderAware.meanAbsError < 0.01,
               "mean error " + std::to_string(a.occluderAware.meanAbsError) + " >= 0.01");
  // One worker renders each view on every core; with a worker per core, each has one of its own.
  const double rate = double(views) / seconds;
  if (state.range(0) == 0) {
    measured.viewsPerSecondPerCore = rate / cores;
    state.counters["views_per_s_per_core"] = rate / cores;
    state.counters["cores"] = cores;
  } else {
    state.counters["views_per_s"] = rate;
  }
  state.counters["views"] = double(r.views.size());
  state.counters["mean_abs_error"] = a.occluderAware.meanAbsError;
}
BENCHMARK(BM_VisibilityPerCore)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();

// 4 x 4 images hard-linked from one file each: BOP's tree of image files at 50,000 views costs
// seconds to make this way, and opening lists the files, it does not decode them.
const fs::path& bigBopTree() {
  static const fs::path root = [] {
    const fs::path r = tempRoot("50k");
    fs::remove_all(r);
    fs::create_directories(r / "models");
    std::ofstream(r / "models" / "models_info.json")
        << R"({"1": {"diameter": 100.0}, "2": {"diameter": 120.0}, "3": {"diameter": 80.0}})";
    const fs::path rgb = r / "tiny_rgb.png", depth = r / "tiny_depth.png";
    cv::imwrite(rgb.string(), cv::Mat(4, 4, CV_8UC3, cv::Scalar(90, 120, 150)));
    cv::imwrite(depth.string(), cv::Mat(4, 4, CV_16U, cv::Scalar(1000)));
    std::ofstream(r / "camera.json")
        << R"({"cx": 2.0, "cy": 2.0, "fx": 4.0, "fy": 4.0, "width": 4, "height": 4, "depth_scale": 1.0})";
    char id[16];
    for (int s = 1; s <= kBigScenes; ++s) {
      std::snprintf(id, sizeof id, "%06d", s);
      const fs::path scene = r / "test" / id;
      fs::create_directories(scene / "rgb");
      fs::create_directories(scene / "depth");
      std::ofstream cam(scene / "scene_camera.json"), gt(scene / "scene_gt.json"),
          info(scene / "scene_gt_info.json");
      cam << "{";
      gt << "{";
      info << "{";
      for (int v = 0; v < kBigViewsPerScene; ++v) {
        const char* sep = v ? ",\n" : "\n";
        cam << sep << '"' << v
            << R"(": {"cam_K": [4, 0, 2, 0, 4, 2, 0, 0, 1], "depth_scale": 1.0})";
        gt << sep << '"' << v << "\": [";
        info << sep << '"' << v << "\": [";
        for (int o = 1; o <= 3; ++o) {
          gt << (o > 1 ? ", " : "")
             << R"({"cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [)" << 50 * o
             << R"(, 0, 1000], "obj_id": )" << o << "}";
          info << (o > 1 ? ", " : "")
               << R"({"bbox_obj": [0, 0, 2, 2], "bbox_visib": [0, 0, 2, 2], "px_count_all": 4, )"
                  R"("px_count_valid": 4, "px_count_visib": 3, "visib_fract": 0.75})";
        }
        gt << "]";
        info << "]";
        std::snprintf(id, sizeof id, "%06d", v);
        fs::create_hard_link(rgb, scene / "rgb" / (std::string(id) + ".png"));
        fs::create_hard_link(depth, scene / "depth" / (std::string(id) + ".png"));
      }
      cam << "\n}\n";
      gt << "\n}\n";
      info << "\n}\n";
    }
    return r;
  }();
  return root;
}

std::size_t heapInUse() {
  malloc_trim(0);
  return mallinfo2().uordblks;
}

void BM_Open50kViews(benchmark::State& state) {
  const fs::path& root = bigBopTree();
  std::size_t views = 0, heap = 0;
  double seconds = 0;
  int runs = 0;
  for (auto _ : state) {
    const std::size_t before = heapInUse();
    const auto start = std::chrono::steady_clock::now();
    auto d = openDataset(root);
    views = d->viewCount();
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ++runs;
    heap = heapInUse() - before;
  }
  bench::check(state, views == std::size_t(kBigScenes) * kBigViewsPerScene,
               "opened " + std::to_string(views) + " views, not 50000");
  bench::check(state, heap < std::size_t(1) << 30,
               "opening keeps " + std::to_string(heap >> 20) + " MiB (limit 1 GiB)");
  measured.openSeconds = seconds / runs;
  state.counters["open_s"] = measured.openSeconds;
  state.counters["views"] = double(views);
  state.counters["heap_MiB"] = double(heap) / (1 << 20);
  state.counters["heap_bytes_per_view"] = double(heap) / double(views);
}
BENCHMARK(BM_Open50kViews)->Unit(benchmark::kMillisecond)->Iterations(2);

void BM_Extrapolate50kOn16Cores(benchmark::State& state) {
  const double perCore = measured.viewsPerSecondPerCore, open = measured.openSeconds;
  for (auto _ : state)
    benchmark::DoNotOptimize(perCore);
  if (!bench::check(state, perCore > 0, "no per-core rate measured before the extrapolation"))
    return;
  const double seconds = kTargetViews / (perCore * kTargetCores) + open;
  std::printf(
      "extrapolation: 50000 views / (%.2f views/s per core x 16 cores) + %.2f s to open = %.0f s "
      "(%.1f min; target < 60 min)\n",
      perCore, open, seconds, seconds / 60);
  bench::check(state, seconds < kTargetSeconds,
               "50,000 views on 16 cores would take " + std::to_string(seconds) + " s");
  state.counters["seconds_50k_16_cores"] = seconds;
}
BENCHMARK(BM_Extrapolate50kOn16Cores)->Iterations(1);

}  // namespace

GTS_BENCHMARK_MAIN()
