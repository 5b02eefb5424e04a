// A collision check of one configuration in the post cell (examples/post_cell.yaml: the table,
// a post between pick and place, the resting cube), with the cube held at the TCP: FK of all
// links, the tool and the held object against the cell and the arm against itself. Ours
// (CollisionChecker::collides) beside FCL on the same link poses, as MoveIt's FCL checker asks
// it: one fcl::CollisionObject per link piece, the held object and every body of the cell, the
// cell in an fcl::DynamicAABBTreeCollisionManager, each arm object collided with it and the
// self pairs collided directly. The same 1024 random configurations, in the same run.
#include <benchmark/benchmark.h>
#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/halfspace.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>

#include <memory>
#include <random>
#include <string>
#include <vector>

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

fcl::Transform3d toFcl(const Pose& X) {
  fcl::Transform3d T = fcl::Transform3d::Identity();
  T.linear() = X.linear();
  T.translation() = X.translation();
  return T;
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

/// FCL as MoveIt asks it, on the same shapes and link poses (our FK).
struct FclScene {
  explicit FclScene(const TaskFile& task) : model(task.robot), robot(task.robot) {
    for (const ArmPiece& piece : model.pieces()) {
      std::shared_ptr<fcl::CollisionGeometryd> g;
      if (piece.shape == ArmPiece::Shape::Capsule) {
        g = std::make_shared<fcl::Capsuled>(piece.radius, piece.length);
      } else {
        g = std::make_shared<fcl::Cylinderd>(piece.radius, piece.length);
      }
      links.push_back(std::make_unique<fcl::CollisionObjectd>(g));
    }
    const ObjectSpec& cube = task.objects[0];
    held = std::make_unique<fcl::CollisionObjectd>(std::make_shared<fcl::Boxd>(cube.size));
    if (task.table_z) {
      cell.push_back(std::make_unique<fcl::CollisionObjectd>(
          std::make_shared<fcl::Halfspaced>(fcl::Vector3d(0, 0, 1), *task.table_z)));
    }
    for (const Obstacle& o : task.obstacles) {
      auto object = std::make_unique<fcl::CollisionObjectd>(std::make_shared<fcl::Boxd>(o.size));
      object->setTransform(toFcl(obstacleCentre(o)));
      cell.push_back(std::move(object));
    }
    for (auto& object : cell) {
      object->computeAABB();
      manager.registerObject(object.get());
    }
    manager.setup();
    const ArmCollisionChecker arm(task.robot, cellOf(task), task.tool_geometry);
    const auto& pieces = model.pieces();
    for (size_t a = 0; a < pieces.size(); ++a) {
      for (size_t b = a + 1; b < pieces.size(); ++b) {
        if (arm.selfPairChecked(pieces[a].link, pieces[b].link)) self_pairs.emplace_back(a, b);
      }
      // The held object against the links, as ours (docs/collision.md): as link 6, not against
      // the flange end that holds it.
      if (!pieces[a].flange_end && arm.selfPairChecked(kDof, pieces[a].link)) {
        held_pairs.push_back(a);
      }
    }
  }

  bool collides(const JointVector& q) {
    computeLinkFrames(robot, q, frames);
    model.points(frames, points);
    const auto& pieces = model.pieces();
    for (size_t k = 0; k < pieces.size(); ++k) {
      const Vector3 a = points[static_cast<size_t>(pieces[k].from)];
      const Vector3 b = points[static_cast<size_t>(pieces[k].to)];
      const Vector3 z = (b - a) / pieces[k].length;
      const Vector3 x =
          (std::abs(z.x()) < 0.9 ? Vector3::UnitX() : Vector3::UnitY()).cross(z).normalized();
      fcl::Transform3d T = fcl::Transform3d::Identity();
      T.linear().col(0) = x;
      T.linear().col(1) = z.cross(x);
      T.linear().col(2) = z;
      T.translation() = (a + b) / 2;
      links[k]->setTransform(T);
      links[k]->computeAABB();
    }
    Pose X_WC = frames.tcp();
    X_WC.translation() = frames.tcp() * Vector3(0, 0, 0.010);
    held->setTransform(toFcl(X_WC));
    held->computeAABB();
    struct Data {
      bool hit = false;
    } data;
    auto callback = [](fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* raw) {
      auto* d = static_cast<Data*>(raw);
      fcl::CollisionRequestd request;
      fcl::CollisionResultd result;
      fcl::collide(o1, o2, request, result);
      d->hit = d->hit || result.isCollision();
      return d->hit;
    };
    for (size_t k = 0; k < links.size() && !data.hit; ++k) {
      if (pieces[k].base_mount) continue;
      manager.collide(links[k].get(), &data, callback);
    }
    if (!data.hit) manager.collide(held.get(), &data, callback);
    for (const size_t a : held_pairs) {
      if (data.hit) break;
      fcl::CollisionRequestd request;
      fcl::CollisionResultd result;
      fcl::collide(held.get(), links[a].get(), request, result);
      data.hit = result.isCollision();
    }
    for (const auto& [a, b] : self_pairs) {
      if (data.hit) break;
      fcl::CollisionRequestd request;
      fcl::CollisionResultd result;
      fcl::collide(links[a].get(), links[b].get(), request, result);
      data.hit = result.isCollision();
    }
    return data.hit;
  }

  ArmCollisionModel model;
  const RobotModel& robot;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> links, cell;
  std::unique_ptr<fcl::CollisionObjectd> held;
  fcl::DynamicAABBTreeCollisionManagerd manager;
  std::vector<std::pair<size_t, size_t>> self_pairs;
  std::vector<size_t> held_pairs;
  LinkFrames frames;
  ArmCollisionModel::Points points;
};

void BM_FclCollisionCheckOneConfiguration(benchmark::State& state) {
  const TaskFile& task = postCell();
  FclScene scene(task);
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
