// gtstudio-cli sensor-stats: how noisy and holey the sensor behind some organized clouds is
// (the figures the generator's sensor model is calibrated to).
#include <iomanip>
#include <iostream>
#include <sstream>

#include "commands.h"
#include "gts/common/error.h"
#include "gts/common/numbers.h"
#include "gts/eval/sensor_stats.h"
#include "gts/io/pcd_io.h"
#include "stderr_progress.h"

namespace gts::cli {

namespace {

std::string percent(long part, long whole) {
  return formatFixed(whole > 0 ? 100.0 * double(part) / double(whole) : 0.0, 1) + " %";
}

void print(std::ostream& out, const SensorStats& s) {
  out << "  depth bin    plane points   RMS about plane   along the ray\n";
  for (const DepthBinStats& b : s.bins) {
    if (b.points == 0) continue;
    std::ostringstream row;
    row.imbue(std::locale::classic());
    row << "  " << formatFixed(b.zMin, 1) << "-" << formatFixed(b.zMax, 1) << " m  "
        << std::setw(12) << b.points << "   " << std::setw(10) << formatFixed(b.rms() * 1000.0, 2)
        << " mm   " << std::setw(10) << formatFixed(b.rmsAlongRay() * 1000.0, 2) << " mm";
    out << row.str() << "\n";
  }
  if (s.depthStepNear1m)
    out << "  depth step near 1 m: " << formatFixed(*s.depthStepNear1m * 1000.0, 2) << " mm ("
        << s.distinctDepthsNear1m << " distinct values in 0.95-1.05 m)\n";
  else
    out << "  depth step near 1 m: unknown (" << s.distinctDepthsNear1m
        << " distinct values in 0.95-1.05 m)\n";
  const MissingDepthStats& m = s.missing;
  out << "  missing depth: " << percent(m.missing, m.pixels) << " of pixels in " << m.components
      << " regions; of those pixels " << percent(m.inSpecks, m.missing) << " in specks (1-2 px), "
      << percent(m.inClusters, m.missing) << " in clusters (>= 10 px), "
      << percent(m.atDepthEdges, m.missing) << " at depth edges, "
      << percent(m.outOfRange, m.missing) << " out of range\n";
  out << "  gaps at depth edges along rows: " << m.gapsLeftOfNearer
      << " px left of the nearer side, " << m.gapsRightOfNearer
      << " px right of it (a projector to the camera's right shadows the left)\n";
}

}  // namespace

void addSensorStatsCommand(CLI::App& app, int& exitCode) {
  struct Args {
    std::vector<std::string> clouds;
    double binWidth = 0.10;
    bool quiet = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "sensor-stats",
      "Measure a depth sensor on organized clouds: depth RMS about the dominant plane per depth "
      "bin, the depth step near 1 m, where depth is missing");
  cmd->add_option("clouds", args->clouds, "Organized PCD files")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--bin", args->binWidth, "Depth bin width in metres")
      ->check(CLI::Range(0.01, 1.0));
  cmd->add_flag("--quiet,-q", args->quiet, "No progress on stderr");
  cmd->callback([args, &exitCode]() {
    StderrProgress progress(args->quiet);
    SensorStatsOptions options;
    options.binWidth = args->binWidth;
    std::vector<SensorStats> measured;
    int failed = 0;
    for (std::size_t i = 0; i < args->clouds.size(); ++i) {
      if (progress.cancelled()) break;
      const std::string& file = args->clouds[i];
      progress.report(double(i) / double(args->clouds.size()), "measuring " + file);
      try {
        const OrganizedCloud cloud = readOrganizedPcd(file);
        measured.push_back(measureSensor(cloud.xyz, file, options));
        std::cout << file << "\n";
        print(std::cout, measured.back());
      } catch (const Error& e) {
        std::cerr << "error: " << e.what() << "\n";
        ++failed;
      }
    }
    progress.done();
    if (progress.cancelled()) {
      std::cerr << "cancelled after " << measured.size() << " clouds\n";
      exitCode = kFailed;
      return;
    }
    if (measured.size() > 1) {
      std::cout << "all " << measured.size() << " clouds pooled\n";
      print(std::cout, poolSensorStats(measured));
    }
    exitCode = failed > 0 ? kFailed : kOk;
  });
}

}  // namespace gts::cli
