// gtstudio-cli visibility: placeholder until the visibility labeller lands.
#include "commands.h"

namespace gts::cli {

void addVisibilityCommand(CLI::App&, int&) {}

}  // namespace gts::cli
