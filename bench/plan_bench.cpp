// Planning the default cycle (the report's example) at 1 ms: every straight line with IK at its
// knots, every sample with FK, the Jacobian and all checks. Target: under 5 ms.
// Counters: cycle time of the plan [s], samples, IK solutions, and how many times faster than
// real time planning is. And a long plan: the 64-box palletising program, with the heap the plan
// holds (issue 13: a plan as its segments, under 10 MB).
#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <malloc.h>

#include <fstream>
#include <iterator>
#include <string>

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
  state.counters["samples"] = static_cast<double>(plan.sample_times.size());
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

/// tests/data/pallet_64.yaml with 1, 2 or 4 layers (the first argument: 16, 32 or 64 boxes and
/// tasks; 64: 382 s of cycle), and the second argument's count of idle boxes (16 per layer) on a
/// stack of their own beside the arm, never picked: what the objects the arm does not go near
/// cost (the broad phase, collision/sphere_sweep.hpp). `held_MB`: the heap the plan holds
/// (glibc's mallinfo2 before and after planning it, the plan alive); `time_per_task`: whether
/// planning stays linear in the tasks.
void BM_PlanPallet(benchmark::State& state) {
  const std::string path = std::string(PICKPLACE_SOURCE_DIR) + "/tests/data/pallet_64.yaml";
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string layers = fmt::format("layers: {},", state.range(0) / 16);
  const std::string four = "layers: 4,";
  for (size_t at = text.find(four); at != std::string::npos;
       at = text.find(four, at + layers.size()))
    text.replace(at, four.size(), layers);
  if (state.range(1) > 0) {
    const std::string idle = fmt::format(
        "  - name: idle\n    size: [15, 15, 15]\n    at: {{xyz: [-160, -120, 0], rpy: [180, 0, "
        "0]}}\n"
        "    pattern: {{rows: 4, columns: 4, layers: {}, pitch: [25, 25, 15]}}\n",
        state.range(1) / 16);
    text.insert(text.find("tasks:"), idle);
  }
  auto task = parseTaskYaml(text, path);
  if (!task) {
    state.SkipWithError(task.error().message.c_str());
    return;
  }
  const auto heap = [] {
    const struct mallinfo2 info = mallinfo2();
    return static_cast<double>(info.uordblks + info.hblkhd);
  };
  double held = 0;
  for (auto _ : state) {
    const double before = heap();
    Result<Plan> plan = planProgram(*task);
    held = heap() - before;
    if (!plan) {
      state.SkipWithError(plan.error().message.c_str());
      return;
    }
    reportPlan(state, *plan);
    benchmark::DoNotOptimize(plan);
  }
  state.counters["held_MB"] = held / (1 << 20);
  // The planning time per task (printed in s with an SI prefix: "7.8ms").
  state.counters["time_per_task"] = benchmark::Counter(
      static_cast<double>(task->tasks.size()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_PlanPallet)
    ->Args({16, 0})
    ->Args({32, 0})
    ->Args({64, 0})
    ->Args({16, 48})
    ->Unit(benchmark::kMillisecond);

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
