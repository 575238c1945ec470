#pragma once
// The subcommands of gtstudio-cli. Each adds itself to the app; its callback runs the same core
// function the GUI uses and returns the process exit code through the `exitCode` reference.
#include <CLI/CLI.hpp>

namespace gts::cli {

// 3: the run completed and wrote its output, but some instances could not be computed (their
// object's mesh is missing or unusable); stderr names the files.
enum ExitCode { kOk = 0, kFailed = 1, kBadUsage = 2, kIncomplete = 3 };

void addSynthCommand(CLI::App& app, int& exitCode);
void addInfoCommand(CLI::App& app, int& exitCode);
void addConvertCommand(CLI::App& app, int& exitCode);
void addDiffCommand(CLI::App& app, int& exitCode);
void addVisibilityCommand(CLI::App& app, int& exitCode);
void addScoreCommand(CLI::App& app, int& exitCode);
void addEvalCommand(CLI::App& app, int& exitCode);
void addExportCommand(CLI::App& app, int& exitCode);
void addSensorStatsCommand(CLI::App& app, int& exitCode);
void addTrainCommand(CLI::App& app, int& exitCode);
void addDetectCommand(CLI::App& app, int& exitCode);
void addMergeCommand(CLI::App& app, int& exitCode);

}  // namespace gts::cli
