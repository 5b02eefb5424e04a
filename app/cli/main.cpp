// pickplace: program pick-and-place tasks for a 6-DOF arm and run them on a simulated arm.
#include <CLI/CLI.hpp>

#include "cli/commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"pickplace: kinematics, trajectories and pick-and-place programs for 6-DOF arms"};
  app.set_version_flag("--version", std::string("pickplace ") + PICKPLACE_VERSION);
  app.require_subcommand(1);
  pickplace::cli::addRobotCommand(app);
  pickplace::cli::addFkCommand(app);
  pickplace::cli::addIkCommand(app);
  pickplace::cli::addTrajCommand(app);
  pickplace::cli::addPlanCommands(app);
  pickplace::cli::addServeCommand(app);
  pickplace::cli::addDiagramCommand(app);
  pickplace::cli::addExportCommand(app);
  CLI11_PARSE(app, argc, argv);
  return 0;
}
