// Planning the default cycle (the report's example) at 1 ms: every straight line with IK at
// every 1 ms sample, every sample with FK, the Jacobian and all checks. Target: under 5 ms.
// Counters: cycle time of the plan [s], samples, IK solutions, and how many times faster than
// real time planning is.
#include <benchmark/benchmark.h>

#include "pickplace/formats/task_file.hpp"
#include "pickplace/program/planner.hpp"
#include "pickplace/sim/simulator.hpp"

namespace pickplace::bench {
namespace {

const TaskFile& defaultProgram() {
  static const TaskFile task = *defaultTask();
  return task;
}

void reportPlan(benchmark::State& state, const Plan& plan) {
  state.counters["cycle_s"] = plan.report.cycle_time_s;
  state.counters["samples"] = static_cast<double>(plan.samples.size());
  state.counters["ik_solves"] = plan.report.ik_solves;
  state.counters["x_realtime"] =
      benchmark::Counter(plan.report.cycle_time_s, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_PlanDefaultCycle(benchmark::State& state) {
  const TaskFile& task = defaultProgram();
  PlanOptions options;
  options.dt = 1e-3;
  Result<Plan> plan = planProgram(task, options);
  if (!plan) {
    state.SkipWithError(plan.error().message.c_str());
    return;
  }
  for (auto _ : state) {
    plan = planProgram(task, options);
    benchmark::DoNotOptimize(plan);
  }
  reportPlan(state, *plan);
}
BENCHMARK(BM_PlanDefaultCycle)->Unit(benchmark::kMillisecond);

/// The same from the YAML text (what POST /api/plan does).
void BM_ParseAndPlanDefaultCycle(benchmark::State& state) {
  for (auto _ : state) {
    auto plan = planTaskText(defaultTaskYaml(), "<default>");
    if (!plan) {
      state.SkipWithError(plan.error().message.c_str());
      return;
    }
    benchmark::DoNotOptimize(plan);
  }
}
BENCHMARK(BM_ParseAndPlanDefaultCycle)->Unit(benchmark::kMillisecond);

/// Reading the default task text alone: YAML, the robot, every section (what each edit in the
/// studio pays before planning).
void BM_ParseDefaultTask(benchmark::State& state) {
  for (auto _ : state) {
    auto task = parseTaskYaml(defaultTaskYaml(), "<default>");
    if (!task) {
      state.SkipWithError(task.error().message.c_str());
      return;
    }
    benchmark::DoNotOptimize(task);
  }
}
BENCHMARK(BM_ParseDefaultTask)->Unit(benchmark::kMicrosecond);

void BM_SimulateDefaultCycle(benchmark::State& state) {
  auto plan = planProgram(defaultProgram());
  if (!plan) {
    state.SkipWithError(plan.error().message.c_str());
    return;
  }
  for (auto _ : state) {
    Run run = simulate(*plan);
    benchmark::DoNotOptimize(run);
  }
  reportPlan(state, *plan);
}
BENCHMARK(BM_SimulateDefaultCycle)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace pickplace::bench
