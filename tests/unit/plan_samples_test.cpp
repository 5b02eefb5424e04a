// A plan kept as its segments (program/plan_samples.hpp): the sample times as runs, the samples
// evaluated on demand, the same in any order of access, and the memory of a long plan.
#include <gtest/gtest.h>
#include <malloc.h>

#include <algorithm>
#include <random>
#include <string>

#include "pickplace/formats/task_file.hpp"
#include "pickplace/program/plan_samples.hpp"
#include "pickplace/program/planner.hpp"
#include "plan_helpers.hpp"

namespace pickplace {
namespace {

Plan examplePlan(const std::string& name, double dt = 0) {
  auto file = loadTaskFile(std::string(PICKPLACE_SOURCE_DIR) + "/" + name);
  if (!file) throw std::runtime_error(file.error().message);
  PlanOptions options;
  options.dt = dt;
  auto plan = planProgram(*file, options);
  if (!plan) throw std::runtime_error(plan.error().message);
  return std::move(plan).value();
}

void expectSame(const TrajectorySample& a, const TrajectorySample& b, size_t i) {
  ASSERT_EQ(a.t, b.t) << i;
  ASSERT_EQ(a.segment, b.segment) << i;
  ASSERT_EQ(a.q, b.q) << i;
  ASSERT_EQ(a.qd, b.qd) << i;
  ASSERT_EQ(a.qdd, b.qdd) << i;
  ASSERT_EQ(a.qddd, b.qddd) << i;
  ASSERT_EQ(a.X_WT.matrix(), b.X_WT.matrix()) << i;
}

// The cache hands out the same numbers whatever the order of access: in time order, backwards,
// at random (seeded) and evaluated one by one.
TEST(PlanSamples, EveryOrderOfAccessGivesTheSameSamples) {
  for (const char* name : {"examples/pick_place.yaml", "examples/pick_place_zones.yaml",
                           "examples/post_cell.yaml", "examples/pallet.yaml"}) {
    SCOPED_TRACE(name);
    const Plan plan = examplePlan(name);
    const std::vector<TrajectorySample> in_order = PlanSamples(plan).all();
    const std::vector<double> gripper = PlanSamples(plan).allGripper();
    const std::vector<int> stages = PlanSamples(plan).allStages();
    ASSERT_EQ(in_order.size(), plan.sample_times.size());
    ASSERT_GT(in_order.size(), PlanSamples::kChunk * PlanSamples::kSlots);
    const PlanSamples backwards(plan);
    for (size_t i = in_order.size(); i-- > 0;) {
      expectSame(backwards[i], in_order[i], i);
      ASSERT_EQ(backwards.gripper(i), gripper[i]) << i;
      ASSERT_EQ(backwards.stage(i), stages[i]) << i;
    }
    const PlanSamples random(plan);
    std::mt19937_64 rng(7);
    std::uniform_int_distribution<size_t> pick(0, in_order.size() - 1);
    // Each read far from the last refills a chunk: 500 of them (256 evaluations each) keep the
    // sanitizer build's run short.
    for (int n = 0; n < 500; ++n) {
      const size_t i = pick(rng);
      expectSame(random[i], in_order[i], i);
      ASSERT_EQ(random.gripper(i), gripper[i]) << i;
      ASSERT_EQ(random.gripperAt(i), gripper[i]) << i;
      expectSame(random.evaluate(i), in_order[i], i);
    }
    // A reference stays valid while fewer than kSlots chunks are read past it.
    const PlanSamples window(plan);
    const TrajectorySample& held = window[5];
    for (size_t i = 0; i < (PlanSamples::kSlots - 1) * PlanSamples::kChunk; ++i) (void)window[i];
    expectSame(held, in_order[5], 5);
  }
}

// The times: increasing, on the dt grid from 0, with every stage boundary a sample of its own and
// the stage ranges the samples between them.
TEST(PlanSamples, TimesAreTheGridAndEveryBoundary) {
  for (const char* name : {"examples/pick_place.yaml", "examples/pick_place_zones.yaml"}) {
    SCOPED_TRACE(name);
    const Plan plan = examplePlan(name);
    const SampleTimes& times = plan.sample_times;
    const double dt = plan.dt;
    for (size_t i = 1; i < times.size(); ++i) ASSERT_GT(times.time(i), times.time(i - 1)) << i;
    EXPECT_EQ(times.time(0), 0.0);
    EXPECT_DOUBLE_EQ(times.time(times.size() - 1), plan.trajectory.duration());
    size_t off_grid = 0;
    for (size_t i = 0; i < times.size(); ++i) {
      const double k = std::round(times.time(i) / dt);
      if (times.time(i) != k * dt) ++off_grid;
    }
    // Every grid point in the cycle is a sample, unless a boundary lies within 1e-9 s of it.
    size_t grid_points = 0;
    for (long k = 0; static_cast<double>(k) * dt < plan.trajectory.duration() - 1e-9; ++k) {
      ++grid_points;
    }
    EXPECT_GE(times.size(), grid_points);
    EXPECT_LE(times.size() - off_grid, grid_points + 1);
    for (const Stage& stage : plan.stages) {
      EXPECT_DOUBLE_EQ(times.time(static_cast<size_t>(stage.first_sample)), stage.start_s)
          << stage.name;
      EXPECT_DOUBLE_EQ(times.time(static_cast<size_t>(stage.last_sample)), stage.end_s)
          << stage.name;
      EXPECT_EQ(times.countBefore(stage.start_s), static_cast<size_t>(stage.first_sample))
          << stage.name;
    }
  }
}

// What a plan holds grows with its stages, not its samples: ten times the samples at a tenth of
// the sample time, the same runs.
TEST(PlanSamples, TheTimesGrowWithTheStagesNotTheSamples) {
  const Plan coarse = examplePlan("examples/pick_place.yaml", 0.001);
  const Plan fine = examplePlan("examples/pick_place.yaml", 0.0001);
  EXPECT_GT(fine.sample_times.size(), 9 * coarse.sample_times.size());
  EXPECT_EQ(fine.sample_times.runCount(), coarse.sample_times.runCount());
  EXPECT_LE(coarse.sample_times.runCount(), 4 * coarse.trajectory.segments().size() + 1);
}

#if !defined(__SANITIZE_ADDRESS__)
/// Bytes the heap holds now (glibc: the arenas in use and the mmapped blocks).
size_t heapInUse() {
  const struct mallinfo2 info = mallinfo2();
  return info.uordblks + info.hblkhd;
}
#endif

// The palletising program of 64 boxes: several minutes of cycle, and a plan that holds
// less than 10 MB (the samples alone at 1 ms would be over 100 MB).
TEST(PlanSamples, ASixtyFourBoxPalletPlanHoldsUnderTenMegabytes) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "the sanitizer's allocator does not report to mallinfo2";
#else
  auto file = loadTaskFile(std::string(PICKPLACE_SOURCE_DIR) + "/tests/data/pallet_64.yaml");
  ASSERT_TRUE(file) << file.error().message;
  ASSERT_EQ(file->objects.size(), 64u);
  const size_t before = heapInUse();
  auto plan = planProgram(*file);
  const size_t held = heapInUse() - before;
  ASSERT_TRUE(plan) << plan.error().message;
  EXPECT_GT(plan->report.cycle_time_s, 200.0);
  const double per_sample_bytes =
      static_cast<double>(sizeof(TrajectorySample) + sizeof(double) + sizeof(int));
  RecordProperty("cycle_s", std::to_string(plan->report.cycle_time_s));
  RecordProperty("held_bytes", std::to_string(held));
  EXPECT_GT(static_cast<double>(plan->sample_times.size()) * per_sample_bytes, 100e6);
  EXPECT_LT(held, 10u << 20) << "the plan holds " << held << " bytes";
#endif
}

}  // namespace
}  // namespace pickplace
