// gtstudio-cli: the batch side of GT Studio. Exit codes: 0 ok, 1 failed, 2 bad usage,
// 3 done but some instances not computed (commands.h).
#include <CLI/CLI.hpp>
#include <iostream>

#include "commands.h"
#include "gts/common/error.h"

int main(int argc, char** argv) {
  using namespace gts::cli;
  // Named, so that help (and the man page made from it) says gtstudio-cli, not argv[0].
  CLI::App app{
      "GT Studio command line: generate, inspect, convert, relabel (visibility), score and "
      "export RGB-D object-instance datasets (Willow/Challenge TUW layout, BOP, folders of PCD "
      "clouds); train, run and evaluate the detector. Batch jobs split over machines with "
      "--shard K/N and merge.",
      "gtstudio-cli"};
  app.set_version_flag("--version", "gtstudio-cli " GTS_VERSION);
  app.require_subcommand(1);
  int exitCode = kOk;
  addSynthCommand(app, exitCode);
  addInfoCommand(app, exitCode);
  addConvertCommand(app, exitCode);
  addDiffCommand(app, exitCode);
  addVisibilityCommand(app, exitCode);
  addScoreCommand(app, exitCode);
  addEvalCommand(app, exitCode);
  addExportCommand(app, exitCode);
  addSensorStatsCommand(app, exitCode);
  addTrainCommand(app, exitCode);
  addDetectCommand(app, exitCode);
  addMergeCommand(app, exitCode);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kBadUsage;
  } catch (const gts::Cancelled&) {
    std::cerr << "gtstudio-cli: cancelled; nothing of the output is complete\n";
    return kFailed;
  } catch (const gts::Error& e) {
    std::cerr << "gtstudio-cli: error: " << e.what() << "\n";
    return kFailed;
  } catch (const std::exception& e) {
    std::cerr << "gtstudio-cli: unexpected error: " << e.what() << "\n";
    return kFailed;
  }
  return exitCode;
}
