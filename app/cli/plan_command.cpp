// Placeholder until the plan command lands.
#include "cli/commands.hpp"

namespace pickplace::cli {

void addPlanCommands(CLI::App& /*app*/) {}

}  // namespace pickplace::cli
