// Renderer speed: a 640 x 480 frame of six posed ~10k-triangle meshes, as the visibility stage
// renders per view. Target: depth + instance id <= 15 ms per frame on two cores.
#include <benchmark/benchmark.h>

#include "bench_check.h"

#include <Eigen/Geometry>

#include <opencv2/core.hpp>

#include "gts/render/primitives.h"
#include "gts/render/renderer.h"

namespace {

struct Scene {
  gts::Renderer renderer;
  std::vector<gts::RenderInstance> instances;
  gts::CameraIntrinsics camera;  // Kinect-like 640 x 480, fx = fy = 525
};

// Three UV spheres (2 * 100 * 49 = 9800 triangles) and three boxes (12 * 29^2 = 10092), each its
// own mesh, on a 3 x 2 grid in front of the camera, the boxes tilted so three faces show.
Scene& sixMeshes() {
  // Renderer is neither copyable nor movable, so the scene is built in place, once.
  static Scene* scene = [] {
    auto* s = new Scene;
    cv::Mat texture(256, 256, CV_8UC3);
    cv::randu(texture, cv::Scalar::all(0), cv::Scalar::all(255));
    for (int i = 0; i < 6; ++i) {
      gts::Mesh mesh = i % 2 == 0 ? gts::makeUvSphere(0.06f + 0.01f * i, 100, 50)
                                  : gts::makeBox(0.1f, 0.12f, 0.08f + 0.01f * i, 29);
      mesh.texture = texture;
      const int handle = s->renderer.addMesh(std::make_shared<const gts::Mesh>(std::move(mesh)));
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      pose.linear() = Eigen::AngleAxisd(0.5 + 0.3 * i, Eigen::Vector3d(1, 1, 0.3).normalized())
                          .toRotationMatrix();
      pose.translation() = Eigen::Vector3d(-0.25 + 0.25 * (i % 3), i < 3 ? -0.1 : 0.1, 0.8);
      s->instances.push_back({handle, pose});
    }
    return s;
  }();
  return *scene;
}

void renderFrame(benchmark::State& state, bool shaded) {
  Scene& scene = sixMeshes();
  gts::RenderOptions options;
  options.normals = options.color = shaded;
  options.threads = int(state.range(0));
  int covered = 0;
  double nearest = 0, farthest = 0;
  for (auto _ : state) {
    const gts::RenderOutput out = scene.renderer.render(scene.camera, scene.instances, options);
    covered = cv::countNonZero(out.depth);
    cv::minMaxLoc(out.depth, nullptr, &farthest);
    cv::minMaxLoc(out.depth, &nearest, nullptr, nullptr, nullptr, out.depth > 0);
    benchmark::DoNotOptimize(out.depth.data);
  }
  // Six objects of 6-20 cm at 0.8 m: their surfaces lie between 0.65 and 0.95 m, and they cover
  // a good part of the image but not all of it.
  gts::bench::check(state, nearest > 0.65 && farthest < 0.95,
                    "rendered depth outside [0.65, 0.95] m: " + std::to_string(nearest) + " to " +
                        std::to_string(farthest));
  // ms per frame is the reported time (Unit(kMillisecond)); also rays per second and coverage.
  const double rays = double(scene.camera.width) * scene.camera.height;
  state.counters["Mrays/s"] =
      benchmark::Counter(rays * 1e-6 * double(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["covered%"] = 100.0 * covered / rays;
  gts::bench::check(
      state, covered > 0.05 * rays && covered < 0.6 * rays,
      "coverage " + std::to_string(100.0 * covered / rays) + " % is not that of the scene");
}

void BM_RenderDepthInstanceId(benchmark::State& state) {
  renderFrame(state, false);
}
void BM_RenderDepthIdNormalsColor(benchmark::State& state) {
  renderFrame(state, true);
}

// Arg = threads (0 = all hardware threads). Real time, since the work runs on worker threads.
BENCHMARK(BM_RenderDepthInstanceId)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderDepthIdNormalsColor)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Adding a mesh builds its BVH once; this is what loading a dataset's models costs.
void BM_AddMesh10k(benchmark::State& state) {
  const auto mesh = std::make_shared<const gts::Mesh>(gts::makeUvSphere(0.1f, 100, 50));
  gts::Renderer renderer;
  for (auto _ : state)
    benchmark::DoNotOptimize(renderer.addMesh(mesh));
}
BENCHMARK(BM_AddMesh10k)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

GTS_BENCHMARK_MAIN()
