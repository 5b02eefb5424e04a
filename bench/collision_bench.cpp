// A collision check of one configuration in the post cell (examples/post_cell.yaml: the table,
// a post between pick and place, the resting cube), with the cube held at the TCP: FK of all
// links, the tool and the held object against the cell and the arm against itself. Ours
// (CollisionChecker::collides) beside FCL on the same link poses, as MoveIt's FCL checker asks
// it: one fcl::CollisionObject per link piece, the held object and every body of the cell, the
// cell in an fcl::DynamicAABBTreeCollisionManager, each arm object collided with it and the
// self pairs collided directly. The same 1024 random configurations, in the same run.
#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <string>
#include <vector>

#include "fcl_scene.hpp"
#include "pickplace/collision/checker.hpp"
#include "pickplace/formats/task_file.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"

namespace pickplace::bench {
namespace {

const TaskFile& postCell() {
  static const TaskFile task = [] {
    auto file = loadTaskFile(std::string(PICKPLACE_SOURCE_DIR) + "/examples/post_cell.yaml");
    if (!file) throw std::runtime_error(file.error().message);
    return *file;
  }();
  return task;
}

/// The cube held 0 mm below the TCP, as the pick leaves it.
HeldObject heldCube() {
  return {.object = 0, .X_TO = Pose::Identity(), .gripper_closed = 1.0, .gripped = -1};
}

std::vector<JointVector> configurations(const RobotModel& robot) {
  std::mt19937_64 rng(1);
  std::vector<JointVector> qs;
  for (int k = 0; k < 1024; ++k) {
    JointVector q;
    for (int i = 0; i < kDof; ++i) {
      q[i] = std::uniform_real_distribution<double>(std::max(robot.limits(i).min, -3.14),
                                                    std::min(robot.limits(i).max, 3.14))(rng);
    }
    qs.push_back(q);
  }
  return qs;
}

/// The benchmark loop both checkers run: the same configurations in the same order.
template <class Collides>
void checkEach(benchmark::State& state, const RobotModel& robot, Collides&& collides) {
  const std::vector<JointVector> qs = configurations(robot);
  size_t k = 0, hits = 0;
  for (auto _ : state) {
    if (collides(qs[k])) ++hits;
    k = (k + 1) % qs.size();
  }
  state.counters["colliding_fraction"] =
      static_cast<double>(hits) / static_cast<double>(state.iterations());
}

void BM_CollisionCheckOneConfiguration(benchmark::State& state) {
  const TaskFile& task = postCell();
  const CollisionChecker checker(task.robot, cellOf(task), task.tool_geometry, heldCube());
  checkEach(state, task.robot, [&](const JointVector& q) { return checker.collides(q); });
}
BENCHMARK(BM_CollisionCheckOneConfiguration);

void BM_FclCollisionCheckOneConfiguration(benchmark::State& state) {
  const TaskFile& task = postCell();
  const HeldObject cube = heldCube();
  FclScene scene(task.robot, cellOf(task), task.tool_geometry, cube.object, cube.X_TO);
  // The same question: how many of the configurations the two answer differently (ours counts
  // a contact deeper than the tolerance, 1 mm; FCL any contact).
  const CollisionChecker checker(task.robot, cellOf(task), task.tool_geometry, heldCube());
  int differ = 0;
  for (const JointVector& q : configurations(task.robot)) {
    if (checker.collides(q) != scene.collides(q)) ++differ;
  }
  checkEach(state, task.robot, [&](const JointVector& q) { return scene.collides(q); });
  state.counters["answers_differ"] = differ;
}
BENCHMARK(BM_FclCollisionCheckOneConfiguration);

/// The default cycle planned with every check on, the collision pass included.
void BM_PlanPostCell(benchmark::State& state) {
  const TaskFile& task = postCell();
  for (auto _ : state) {
    auto plan = planProgram(task);
    if (!plan) {
      state.SkipWithError(plan.error().message.c_str());
      return;
    }
    benchmark::DoNotOptimize(plan);
  }
}
BENCHMARK(BM_PlanPostCell)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace pickplace::bench
