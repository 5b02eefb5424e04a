// Placeholder until the diagram command lands.
#include "cli/commands.hpp"

namespace pickplace::cli {

void addDiagramCommand(CLI::App& /*app*/) {}

}  // namespace pickplace::cli
