// pickplace export: the planned program as a program for the robot's own controller
// (docs/export.md): URScript, ABB RAPID, KUKA KRL (.src + .dat) or a ROS JointTrajectory.
#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <utility>
#include <vector>

#include "cli/cli_util.hpp"
#include "cli/commands.hpp"
#include "pickplace/formats/atomic_file.hpp"
#include "pickplace/formats/export.hpp"
#include "pickplace/formats/task_file.hpp"
#include "pickplace/program/planner.hpp"

namespace pickplace::cli {
namespace {

struct ExportArgs {
  std::string task;  ///< empty: the built-in default program
  std::string format;
  std::string output;
  double dt = 0;
};

/// Where each file of the export goes: KRL's NAME.src and NAME.dat, else the path as given.
struct Destination {
  std::vector<std::string> paths;  ///< in the order of ExportedProgram::files; "-": stdout
  std::string program_name;        ///< the file's name without its extension
};

Destination destinationOrDie(ExportFormat format, const std::string& output) {
  namespace fs = std::filesystem;
  if (format == ExportFormat::Krl) {
    if (!output.ends_with(".src") || fs::path(output).stem().empty()) {
      die(fmt::format("-o {}: KRL writes NAME.src and NAME.dat: give the .src file's name",
                      output));
    }
    const std::string stem = output.substr(0, output.size() - 4);
    return {{stem + ".src", stem + ".dat"}, fs::path(output).stem().string()};
  }
  if (output == "-") return {{"-"}, "pickplace"};
  return {{output}, fs::path(output).stem().string()};
}

}  // namespace

void addExportCommand(CLI::App& app) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "export",
      "Plan a program and write it for the robot's controller: URScript, ABB RAPID, KUKA KRL "
      "or a ROS JointTrajectory (docs/export.md)");
  cmd->add_option("task", args->task, "task file (YAML or JSON); without one the default program");
  cmd->add_option("--format", args->format, "urscript | rapid | krl | jointtrajectory")->required();
  cmd->add_option("-o,--output", args->output,
                  "the file to write (atomically; '-' = stdout); krl: NAME.src, which writes "
                  "NAME.src and NAME.dat")
      ->required();
  cmd->add_option("--dt", args->dt,
                  "sample time [s] of the plan and of the jointtrajectory points (default: the "
                  "task file's motion.dt)")
      ->check(CLI::Range(1e-5, 0.1));
  cmd->callback([args] {
    const auto format = parseExportFormat(args->format);
    if (!format) {
      die(fmt::format("--format: '{}' is not an export format; the formats are {}", args->format,
                      fmt::join(kExportFormatNames, ", ")));
    }
    const Destination destination = destinationOrDie(*format, args->output);
    // Before planning: an output that cannot be written fails now, with nothing written.
    for (const std::string& path : destination.paths) {
      if (path != "-") orDie(checkWritable(path));
    }
    const TaskFile task = orDie(loadTaskWarning(args->task));
    PlanOptions plan_options;
    plan_options.dt = args->dt;
    const Plan plan = orDie(planProgram(task, plan_options));
    ExportOptions options;
    options.program_name = destination.program_name;
    const ExportedProgram exported = orDie(exportProgram(plan, *format, options));

    std::vector<std::pair<std::string, std::string>> files;
    for (std::size_t i = 0; i < exported.files.size(); ++i) {
      files.emplace_back(destination.paths[i], exported.files[i].text);
    }
    const bool to_stdout = destination.paths.front() == "-";
    if (to_stdout) {
      writeOutput("-", files.front().second);
    } else {
      orDie(writeFilesAtomically(files));
    }
    for (const std::string& note : exported.notes) std::cerr << "pickplace: note: " << note << "\n";
    std::vector<std::string> written;
    for (const auto& [path, text] : files) written.push_back(path);
    (to_stdout ? std::cerr : std::cout) << fmt::format(
        "wrote {}: {} for robot {}, {} stages, cycle time {:.3f} s\n", fmt::join(written, " and "),
        args->format, plan.task.robot.name(), plan.stages.size(), plan.report.cycle_time_s);
  });
}

}  // namespace pickplace::cli
