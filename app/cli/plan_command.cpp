// pickplace plan | simulate | new: pick-and-place programs from task files.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <iostream>
#include <optional>
#include <utility>
#include <vector>

#include "cli/cli_util.hpp"
#include "cli/commands.hpp"
#include "cli/kinematics_answers.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/formats/atomic_file.hpp"
#include "pickplace/formats/plan_json.hpp"
#include "pickplace/formats/robot_file.hpp"
#include "pickplace/formats/task_file.hpp"
#include "pickplace/program/planner.hpp"
#include "pickplace/sim/simulator.hpp"

namespace pickplace::cli {
namespace {

struct PlanArgs {
  std::string task;   ///< empty: the built-in default program
  std::string robot;  ///< empty: the task file's own robot
  std::string csv;
  std::string json;
  double dt = 0;
  bool samples = false;
  bool no_avoid = false;  ///< --no-avoid: colliding joint moves are not routed
  /// plan: the collision pass fails a colliding plan; simulate leaves contacts to the
  /// simulator, which reports every one as a violation with the same model and words.
  bool check_collisions = true;
};

Result<TaskFile> loadTask(const PlanArgs& args) {
  if (args.robot.empty()) return loadTaskWarning(args.task);
  // --robot: the file's robot is replaced (its tool stays); no file it names is opened.
  TaskReadOptions options;
  const std::string robot = args.robot;
  options.robot_lookup = [robot](const std::string&) { return loadRobotWarning(robot, {}); };
  if (args.task.empty()) return parseTaskYaml(defaultTaskYaml(), "<default program>", options);
  PICKPLACE_TRY(const std::string text, readTextFile(args.task));
  // Mesh obstacles as without --robot: relative to the task file.
  options.base_dir = std::filesystem::path(args.task).parent_path().string();
  return parseTaskYaml(text, args.task, options);
}

Result<Plan> loadAndPlan(const PlanArgs& args, std::vector<PlanCollision>& collisions) {
  PICKPLACE_TRY(TaskFile task, loadTask(args));
  if (args.no_avoid) task.planning.avoid_collisions = false;
  PlanOptions options;
  options.dt = args.dt;
  options.check_collisions = args.check_collisions;
  options.collisions_out = &collisions;
  return planProgram(task, options);
}

/// The task planned, or the command dies with the error (the exit code of its kind) after
/// writing it to --json as {"ok": false, "error": {kind, message, location}} for scripts, with
/// "collisions" (collisionsJson) when the plan failed on one.
Plan planOrDie(const PlanArgs& args) {
  std::vector<PlanCollision> collisions;
  auto plan = loadAndPlan(args, collisions);
  if (plan) return std::move(*plan);
  if (!args.json.empty()) {
    nlohmann::json answer = {{"ok", false}, {"error", errorJson(plan.error())}};
    if (plan.error().kind == ErrorKind::Collision)
      answer["collisions"] = collisionsJson(collisions);
    const std::string text = dumpJson(answer, 2) + "\n";
    if (args.json == "-") {
      std::cout << text;
    } else if (auto written = writeFileAtomically(args.json, text); !written) {
      std::cerr << "pickplace: " << written.error().message << "\n";
    }
  }
  die(plan.error());
}

/// "     limited by j1 velocity 1.200 s, j1 acceleration 0.800 s": each limit that binds in the
/// stage with the time it binds, in order of first binding ("at its peak" for an instant).
std::string limitsLine(const Stage& stage) {
  std::vector<std::pair<std::string, double>> total;
  for (const StageLimitSpan& span : stage.limited_by) {
    auto it = std::find_if(total.begin(), total.end(),
                           [&](const auto& entry) { return entry.first == span.limit; });
    if (it == total.end()) it = total.insert(total.end(), {span.limit, 0.0});
    it->second += span.to_s - span.from_s;
  }
  std::string out;
  for (const auto& [limit, seconds] : total) {
    out += out.empty() ? "     limited by " : ", ";
    out += seconds > 0 ? fmt::format("{} {:.3f} s", limit, seconds)
                       : fmt::format("{} at its peak", limit);
  }
  return out.empty() ? out : out + "\n";
}

std::string summary(const Plan& plan) {
  const TaskFile& task = plan.task;
  std::string out =
      fmt::format("program: {} (robot {}, {} {}, {} object{})\n", task.source, task.robot.name(),
                  task.explicit_program ? task.program.size() : task.tasks.size(),
                  task.explicit_program ? "steps" : (task.tasks.size() == 1 ? "task" : "tasks"),
                  task.objects.size(), task.objects.size() == 1 ? "" : "s");
  out += fmt::format("{:>3}  {:<18} {:<8} {:>9} {:>9} {:>9}  {}\n", "#", "stage", "kind",
                     "start [s]", "end [s]", "took [s]", "of");
  for (size_t i = 0; i < plan.stages.size(); ++i) {
    const Stage& s = plan.stages[i];
    std::string name = s.name;
    if (!s.object.empty() && name.find(s.object) == std::string::npos) name += " " + s.object;
    out += fmt::format("{:>3}  {:<18} {:<8} {:>9.3f} {:>9.3f} {:>9.3f}  {}\n", i + 1, name,
                       stageKindName(s.kind), s.start_s, s.end_s, s.duration(), s.context);
    if (s.blend) {
      out += fmt::format(
          "     zone {:.1f} mm: blended into the next stage from {:.3f} to {:.3f} s ({:.3f} s), "
          "the path within {:.1f} mm of the point\n",
          s.zone_m * 1e3, s.blend->start_s, s.blend->end_s, s.blend->end_s - s.blend->start_s,
          s.blend->reach_m * 1e3);
    }
    out += limitsLine(s);
    if (!s.routed_around.empty()) {
      out += fmt::format("     routed around {} through {} waypoint{}\n",
                         fmt::join(s.routed_around, ", "), s.routed_waypoints,
                         s.routed_waypoints == 1 ? "" : "s");
    }
  }
  const PlanReport& r = plan.report;
  out += fmt::format("cycle time: {:.3f} s ({} samples at {:g} ms)\n", r.cycle_time_s,
                     plan.sample_times.size(), plan.dt * 1e3);
  out += "peak joint speed [% of limit]:";
  for (int i = 0; i < kDof; ++i) {
    out += fmt::format("  {} {:.1f}", task.robot.joint(i).name,
                       100 * r.peak_speed_fraction[static_cast<size_t>(i)]);
  }
  out += "\n";
  const Stage& low = plan.stages[static_cast<size_t>(r.min_manipulability_stage)];
  out += fmt::format("lowest manipulability: {:.3e} m^3 at t = {:.3f} s ({}, {})\n",
                     r.min_manipulability, r.min_manipulability_t, low.context, low.name);
  if (task.table_z) {
    out += fmt::format(
        "table top at z = {:.1f} mm; lowest TCP or held-object point {:.1f} mm "
        "above it\n",
        *task.table_z * 1e3,
        std::abs(r.min_table_clearance) < 5e-8 ? 0.0 : r.min_table_clearance * 1e3);
  }
  for (const auto& warning : r.warnings) out += fmt::format("warning: {}\n", warning);
  return out;
}

std::string runSummary(const Plan& plan, const Run& run) {
  std::string out;
  for (const SimEvent& e : run.events) {
    if (e.kind == SimEvent::Kind::Start || e.kind == SimEvent::Kind::End) continue;
    out += fmt::format("{:>8.3f} s  {:<9}  {}\n", e.t, simEventName(e.kind), e.message);
  }
  out += "final object poses (grasp frame, mm):\n";
  for (const ObjectResult& o : run.objects) {
    const Vector3 p = o.final_pose.translation() * 1e3;
    out += fmt::format("  {:<12} ({:8.2f}, {:8.2f}, {:8.2f})  on {}\n", o.name, p.x(), p.y(), p.z(),
                       o.resting_on.empty() ? "nothing (unsupported)" : o.resting_on);
  }
  const ArmClearance& c = run.arm_clearance;
  if (std::isfinite(c.distance)) {
    out += fmt::format("closest link to an obstacle: {:.1f} mm, {} to {} at t = {:.3f} s\n",
                       c.distance * 1e3, c.link, c.obstacle == "table" ? "the table" : c.obstacle,
                       c.t);
  }
  out +=
      fmt::format("cycle time {:.3f} s: {}\n", plan.report.cycle_time_s,
                  run.ok() ? fmt::format("the run completes with {} warning{}", run.warnings,
                                         run.warnings == 1 ? "" : "s")
                           : fmt::format("the run FAILS with {} violation{}", run.violations.size(),
                                         run.violations.size() == 1 ? "" : "s"));
  return out;
}

/// The summary goes to stdout unless an output does.
void printSummary(const std::string& text, bool stdout_taken) {
  (stdout_taken ? std::cerr : std::cout) << text;
}

/// What plan and simulate say about their options in --help.
struct ProgramCommandHelp {
  const char* name;
  const char* description;
  const char* csv;  ///< nullptr: the command has no --csv
  const char* json;
  const char* samples;
  const char* dt;
};

/// The subcommand with the options plan and simulate share, bound to args: the task file,
/// [--csv], --json, --samples, --dt.
CLI::App* addProgramCommand(CLI::App& app, PlanArgs& args, const ProgramCommandHelp& help) {
  CLI::App* cmd = app.add_subcommand(help.name, help.description);
  cmd->add_option("task", args.task, "task file (YAML or JSON)");
  cmd->add_option("--robot", args.robot,
                  "built-in robot name or robot file instead of the task file's robot (its tool "
                  "stays)");
  if (help.csv) cmd->add_option("--csv", args.csv, help.csv);
  cmd->add_option("--json", args.json, help.json);
  cmd->add_flag("--samples", args.samples, help.samples);
  cmd->add_option("--dt", args.dt, help.dt)->check(CLI::Range(kMinSampleTime, kMaxSampleTime));
  cmd->add_flag("--no-avoid", args.no_avoid,
                "keep every joint move straight: no routing around obstacles (the task file's "
                "planning.avoid_collisions: false)");
  return cmd;
}

/// One output of a command: where it goes (empty: not asked for; "-": stdout) and how to build it.
struct Output {
  const std::string& path;
  std::function<std::string()> build;
};

/// Builds every output asked for, then renames all the files into place together (the
/// temporaries written first: a failure leaves every file as it was) and prints the one for
/// stdout last. Returns whether one went to stdout.
bool writeOutputs(std::initializer_list<Output> outputs) {
  std::vector<std::pair<std::string, std::string>> files;
  std::optional<std::string> for_stdout;
  for (const Output& output : outputs) {
    if (output.path.empty()) continue;
    if (output.path == "-") {
      for_stdout = output.build();
    } else {
      files.emplace_back(output.path, output.build());
    }
  }
  if (!files.empty()) orDie(writeFilesAtomically(files));
  if (for_stdout) writeOutput("-", *for_stdout);
  return for_stdout.has_value();
}

void addPlan(CLI::App& app) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* cmd = addProgramCommand(
      app, *args,
      {.name = "plan",
       .description =
           "Plan a pick-and-place program (a task file; without one the built-in default)",
       .csv = "write the trajectory as CSV: t,q1..q6,qd1..qd6,qdd1..qdd6,tcp_x,tcp_y,tcp_z,"
              "gripper (SI; '-' = stdout)",
       .json = "write the plan report as JSON, or {\"ok\": false, \"error\"} when the task cannot "
               "be read or planned ('-' = stdout)",
       .samples = "include every sample in the JSON",
       .dt = "sample time [s] (default: the task file's motion.dt)"});
  cmd->callback([args] {
    checkOutputsOrDie({&args->csv, &args->json});
    const Plan plan = planOrDie(*args);
    auto json = [&] {
      nlohmann::json report = planToJson(plan, args->samples);
      report["ok"] = true;
      return dumpJson(report, 2) + "\n";
    };
    const bool stdout_taken =
        writeOutputs({{args->csv, [&] { return orDie(planToCsv(plan)); }}, {args->json, json}});
    printSummary(summary(plan), stdout_taken);
  });
}

void addSimulate(CLI::App& app) {
  auto args = std::make_shared<PlanArgs>();
  args->check_collisions = false;
  CLI::App* cmd = addProgramCommand(
      app, *args,
      {.name = "simulate",
       .description = "Plan a program and run it on the simulated arm: gripper, objects, checks",
       .csv = nullptr,
       .json = "write the run as JSON: objects with final poses, events; {\"ok\": false, "
               "\"error\"} when the task cannot be read or planned ('-' = stdout)",
       .samples = "include every step in the JSON",
       .dt = "step [s] (default: the task file's motion.dt)"});
  cmd->callback([args] {
    checkOutputsOrDie({&args->json});
    const Plan plan = planOrDie(*args);
    SimOptions options;
    options.record_samples = args->samples;
    const Run run = simulate(plan, options);
    const bool stdout_taken = writeOutputs(
        {{args->json, [&] { return dumpJson(runToJson(run, args->samples), 2) + "\n"; }}});
    printSummary(runSummary(plan, run), stdout_taken);
    if (!run.ok()) {
      for (const SimEvent& v : run.violations) std::cerr << "pickplace: " << v.message << "\n";
      std::exit(kExitFailure);
    }
  });
}

void addNew(CLI::App& app) {
  auto path = std::make_shared<std::string>();
  auto force = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand("new", "Write a commented example task file to start from");
  cmd->add_option("file", *path, "the task file to write (.yaml)")->required();
  cmd->add_flag("--force", *force, "replace an existing file");
  cmd->callback([path, force] {
    if (std::filesystem::exists(*path) && !*force) {
      die(fmt::format("{} exists already; use --force to replace it", *path));
    }
    orDie(writeFileAtomically(*path, exampleTaskYaml()));
    std::cout << fmt::format("wrote {}: plan it with 'pickplace plan {}'\n", *path, *path);
  });
}

}  // namespace

void addPlanCommands(CLI::App& app) {
  addPlan(app);
  addSimulate(app);
  addNew(app);
}

}  // namespace pickplace::cli
