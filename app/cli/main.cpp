// pickplace: program pick-and-place tasks for a 6-DOF arm and run them on a simulated arm.
#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>
#include <new>

#include "cli/cli_util.hpp"
#include "cli/commands.hpp"

namespace {

/// The command the user got to (the deepest subcommand parsed so far).
const CLI::App* deepestCommand(const CLI::App& app) {
  const CLI::App* command = &app;
  for (;;) {
    const auto parsed = command->get_subcommands();
    if (parsed.empty()) return command;
    command = parsed.front();
  }
}

/// "usage: pickplace traj ptp [OPTIONS]; 'pickplace traj ptp --help' says more".
std::string usageLine(const CLI::App& app) {
  const CLI::App* command = deepestCommand(app);
  std::string path;
  for (const CLI::App* c = command; c != nullptr; c = c->get_parent()) {
    path = c->get_name() + (path.empty() ? "" : " " + path);
  }
  std::string usage = path + " [OPTIONS]";
  for (const CLI::Option* positional :
       command->get_options([](const CLI::Option* o) { return o->get_positional(); })) {
    usage += " [" + positional->get_name() + "]";
  }
  const bool needs_subcommand = command->get_require_subcommand_min() > 0;
  if (needs_subcommand) usage += " SUBCOMMAND";
  return "usage: " + usage + "; '" + path + " --help' lists " +
         (needs_subcommand ? "the subcommands" : "the options");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pickplace: kinematics, trajectories and pick-and-place programs for 6-DOF arms"};
  app.name("pickplace");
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
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, --version
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // Every usage error is bad input (exit 2), not CLI11's own codes (106, 109, ...).
    std::cerr << "pickplace: " << e.what() << "\n" << usageLine(app) << "\n";
    return pickplace::cli::kExitBadInput;
  } catch (const std::bad_alloc&) {
    pickplace::cli::die("out of memory", pickplace::cli::kExitFailure);
  } catch (const std::exception& e) {
    pickplace::cli::die(std::string("internal error: ") + e.what(), pickplace::cli::kExitFailure);
  }
  return 0;
}
