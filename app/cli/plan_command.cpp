// pickplace plan | simulate | new: pick-and-place programs from task files.
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <iostream>

#include "cli/cli_util.hpp"
#include "cli/commands.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/io/atomic_file.hpp"
#include "pickplace/io/task_file.hpp"
#include "pickplace/program/plan_json.hpp"
#include "pickplace/program/planner.hpp"
#include "pickplace/sim/simulator.hpp"

namespace pickplace::cli {
namespace {

struct PlanArgs {
  std::string task;  ///< empty: the built-in default program
  std::string csv;
  std::string json;
  double dt = 0;
  bool samples = false;
};

TaskFile loadTaskOrDie(const std::string& path) {
  if (path.empty()) return orDie(defaultTask());
  return orDie(loadTaskFile(path));
}

Plan planOrDie(const TaskFile& task, double dt) {
  PlanOptions options;
  options.dt = dt;
  return orDie(planProgram(task, options), kExitFailure);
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
  }
  const PlanReport& r = plan.report;
  out += fmt::format("cycle time: {:.3f} s ({} samples at {:g} ms)\n", r.cycle_time_s,
                     plan.samples.size(), plan.dt * 1e3);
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

void addPlan(CLI::App& app) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* cmd = app.add_subcommand(
      "plan", "Plan a pick-and-place program (a task file; without one the built-in default)");
  cmd->add_option("task", args->task, "task file (YAML or JSON)");
  cmd->add_option("--csv", args->csv,
                  "write the trajectory as CSV: t,q1..q6,qd1..qd6,qdd1..qdd6,tcp_x,tcp_y,tcp_z,"
                  "gripper (SI; '-' = stdout)");
  cmd->add_option("--json", args->json, "write the plan report as JSON ('-' = stdout)");
  cmd->add_flag("--samples", args->samples, "include every sample in the JSON");
  cmd->add_option("--dt", args->dt, "sample time [s] (default: the task file's motion.dt)")
      ->check(CLI::Range(1e-5, 0.1));
  cmd->callback([args] {
    const TaskFile task = loadTaskOrDie(args->task);
    const Plan plan = planOrDie(task, args->dt);
    // Every output is built before any is written: a failure leaves no file touched.
    std::string csv, json;
    if (!args->csv.empty()) csv = orDie(planToCsv(plan), kExitFailure);
    if (!args->json.empty()) json = planToJson(plan, args->samples).dump(2) + "\n";
    if (!args->csv.empty()) writeOutput(args->csv, csv);
    if (!args->json.empty()) writeOutput(args->json, json);
    printSummary(summary(plan), args->csv == "-" || args->json == "-");
  });
}

void addSimulate(CLI::App& app) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* cmd = app.add_subcommand(
      "simulate", "Plan a program and run it on the simulated arm: gripper, objects, checks");
  cmd->add_option("task", args->task, "task file (YAML or JSON)");
  cmd->add_option("--json", args->json,
                  "write the run as JSON: objects with final poses, events ('-' = stdout)");
  cmd->add_flag("--samples", args->samples, "include every step in the JSON");
  cmd->add_option("--dt", args->dt, "step [s] (default: the task file's motion.dt)")
      ->check(CLI::Range(1e-5, 0.1));
  cmd->callback([args] {
    const TaskFile task = loadTaskOrDie(args->task);
    const Plan plan = planOrDie(task, args->dt);
    SimOptions options;
    options.record_samples = args->samples;
    const Run run = simulate(plan, options);
    if (!args->json.empty()) writeOutput(args->json, runToJson(run, args->samples).dump(2) + "\n");
    printSummary(runSummary(plan, run), args->json == "-");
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
    orDie(writeFileAtomically(*path, exampleTaskYaml()), kExitFailure);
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
