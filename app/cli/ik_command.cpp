// Placeholder until the ik command lands.
#include "cli/commands.hpp"

namespace pickplace::cli {

void addIkCommand(CLI::App& /*app*/) {}

}  // namespace pickplace::cli
