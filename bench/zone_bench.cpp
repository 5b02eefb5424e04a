// Zones (issue 13): the default cycle with a 10 mm zone at every intermediate point beside the
// same cycle stopped at every point, at the same limits, in the same run. Counters: the cycle
// time [s] each plans, and on the blended one how much shorter it is than the stopped one
// (target >= 25 %). Planning time: target < 5 ms.
#include <benchmark/benchmark.h>

#include "pickplace/formats/task_file.hpp"
#include "pickplace/program/planner.hpp"

namespace pickplace::bench {
namespace {

/// The default task with `zone_m` [m] at every intermediate point (0: stopped).
TaskFile defaultWithZone(double zone_m) {
  TaskFile task = *defaultTask();
  task.motion.zone = zone_m;
  for (PickPlaceTask& t : task.tasks) t.zone = zone_m;
  return task;
}

double cycleTime(const TaskFile& task) {
  auto plan = planProgram(task);
  return plan ? plan->report.cycle_time_s : 0.0;
}

void planLoop(benchmark::State& state, const TaskFile& task) {
  Result<Plan> plan = planProgram(task);
  if (!plan) {
    state.SkipWithError(plan.error().message.c_str());
    return;
  }
  for (auto _ : state) {
    plan = planProgram(task);
    benchmark::DoNotOptimize(plan);
  }
  state.counters["cycle_s"] = plan->report.cycle_time_s;
  state.counters["samples"] = static_cast<double>(plan->samples.size());
}

void BM_PlanDefaultCycleStopped(benchmark::State& state) {
  planLoop(state, defaultWithZone(0));
}
BENCHMARK(BM_PlanDefaultCycleStopped)->Unit(benchmark::kMillisecond);

void BM_PlanDefaultCycleZone10mm(benchmark::State& state) {
  const TaskFile task = defaultWithZone(0.010);
  planLoop(state, task);
  const double stopped = cycleTime(defaultWithZone(0));
  state.counters["stopped_cycle_s"] = stopped;
  state.counters["shorter_pct"] = 100 * (1 - cycleTime(task) / stopped);
}
BENCHMARK(BM_PlanDefaultCycleZone10mm)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace pickplace::bench
