#pragma once
// Benchmarks check that their output is right, and a wrong output fails the process: Google
// Benchmark's SkipWithError only marks the run in the report, the exit code stays 0, so CTest
// would pass a benchmark whose code under test is broken.
#include <benchmark/benchmark.h>

#include <atomic>
#include <cstdio>
#include <string>

namespace gts::bench {

inline std::atomic<int>& failedChecks() {
  static std::atomic<int> n{0};
  return n;
}

// When `ok` is false: the run is marked with `what` and the process will exit with 1.
inline bool check(benchmark::State& state, bool ok, const std::string& what) {
  if (ok) return true;
  ++failedChecks();
  std::fprintf(stderr, "CHECK FAILED: %s\n", what.c_str());
  state.SkipWithError(what.c_str());
  return false;
}

// Initialize, run, shut down; 1 when a check failed or an argument was not understood.
inline int runBenchmarks(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  const int failed = failedChecks().load();
  if (failed) std::fprintf(stderr, "%d benchmark check(s) failed\n", failed);
  return failed ? 1 : 0;
}

}  // namespace gts::bench

#define GTS_BENCHMARK_MAIN()                      \
  int main(int argc, char** argv) {               \
    return gts::bench::runBenchmarks(argc, argv); \
  }
