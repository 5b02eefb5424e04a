// Placeholder until the serve command lands.
#include "cli/commands.hpp"

namespace pickplace::cli {

void addServeCommand(CLI::App& /*app*/) {}

}  // namespace pickplace::cli
