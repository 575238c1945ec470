#pragma once
// The subcommands of gtstudio-cli. Each adds itself to the app; its callback runs the same core
// function the GUI uses and returns the process exit code through the `exitCode` reference.
#include <CLI/CLI.hpp>

namespace gts::cli {

enum ExitCode { kOk = 0, kFailed = 1, kBadUsage = 2 };

void addSynthCommand(CLI::App& app, int& exitCode);
void addInfoCommand(CLI::App& app, int& exitCode);
void addConvertCommand(CLI::App& app, int& exitCode);
void addDiffCommand(CLI::App& app, int& exitCode);
void addVisibilityCommand(CLI::App& app, int& exitCode);
void addScoreCommand(CLI::App& app, int& exitCode);
void addExportCommand(CLI::App& app, int& exitCode);

}  // namespace gts::cli
