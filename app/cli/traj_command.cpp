// Placeholder until the traj command lands.
#include "cli/commands.hpp"

namespace pickplace::cli {

void addTrajCommand(CLI::App& /*app*/) {}

}  // namespace pickplace::cli
