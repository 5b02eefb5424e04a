// Collision-free joint moves (docs/routing.md), side by side in one run:
//   ours:  planning::routeJointMove: RRT-Connect on the continuous segment check, shortening,
//          timing through the waypoints and the check of the timed curve;
//   peer:  MoveIt's default pipeline rebuilt: OMPL RRT-Connect with FCL as the validity
//          checker (fcl_scene.hpp: the same shapes, any contact a collision) at MoveIt's default
//          resolution (longest_valid_segment_fraction 0.005 of the space's extent), then OMPL's
//          PathSimplifier::simplifyMax... as SimpleSetup::simplifySolution does (no timing).
// on two cells: the post (a post on the arc from pick to place; the move above the place with
// the cube held) and the shelf (examples/shelf_cell.yaml's: from inside it, where the cube stood,
// out to above the place).
// Each benchmark plans one move for every seed 1..N (N = 100, PICKPLACE_DEEP=1: 1000) and
// reports: median_ms (time per move, median over the seeds), success (fraction), length_x
// (mean path length in joint space over the straight joint line), touching (paths of which
// some configuration between their states is in contact, found by a scan at 0.5 mrad along the
// path with our checker, the same judge for both; ours: along the timed curve), and for ours
// duration_s (the median route duration, timed as one path by TOPP-RA) beside segment_duration_s
// (the median of the per-segment timing, timeRouteBySegments, on the same paths; not in median_ms)
// and duration_ratio (the median of ours / per-segment, route by route).
#include <benchmark/benchmark.h>

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <string>

#include "fcl_scene.hpp"
#include "pickplace/formats/task_file.hpp"
#include "pickplace/planning/arm_validity.hpp"
#include "pickplace/planning/route.hpp"
#include "pickplace/program/planner.hpp"

namespace pickplace::bench {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

const char* kPostCell = R"(robot: seed6r
units: {length: mm, angle: deg}
tool: {xyz: [0, 0, 0], rpy: [0, 0, 0]}
home: [0, 0, 0, 0, 0, 0]
objects:
  - {name: cube, size: [20, 20, 20], at: {xyz: [170, 0, 0], rpy: [180, 0, 0]}}
obstacles:
  - {name: post, box: [30, 30, 100], at: {xyz: [120, 120, -20]}}
tasks:
  - pick: cube
    place: {xyz: [0, 170, 0], rpy: [180, 0, 0]}
    approach: 50
planning: {avoid_collisions: false}
)";

/// One move of a cell: the straight PTP `stage` of the plan without routing, and the cell as
/// that move sees it.
struct Problem {
  TaskFile task;
  JointVector from = JointVector::Zero(), to = JointVector::Zero();
  std::unique_ptr<ArmValidity> validity{};
  std::unique_ptr<FclScene> fcl{};  ///< the same cell for the peer
};

/// The move of `stage` as the planner has it without routing, with the object the plan holds
/// then (its grasp from the plan's gripper timeline) moving with the tool.
Problem problem(TaskFile task, const std::string& stage) {
  Problem p{std::move(task)};
  PlanOptions straight;  // the straight move collides: the collision pass would fail it
  straight.check_collisions = false;
  const Plan plan = *planProgram(p.task, straight);
  const PlanSamples samples(plan);
  HeldObject held;
  for (const Stage& s : plan.stages) {
    if (s.name != stage) continue;
    p.from = samples[static_cast<size_t>(s.first_sample)].q;
    p.to = samples[static_cast<size_t>(s.last_sample)].q;
    const double mid = (s.start_s + s.end_s) / 2;
    held.object = plan.gripper_timeline.heldAt(mid);
    held.X_TO = plan.gripper_timeline.graspAt(mid);
  }
  p.validity =
      std::make_unique<ArmValidity>(p.task.robot, cellOf(p.task), p.task.tool_geometry, held);
  p.fcl = std::make_unique<FclScene>(p.task.robot, cellOf(p.task), p.task.tool_geometry,
                                     held.object, held.X_TO);
  return p;
}

const Problem& postProblem() {
  static const Problem p = problem(*parseTaskYaml(kPostCell, "bench.yaml"), "above place");
  return p;
}
const Problem& shelfProblem() {
  // The shelf of examples/shelf_cell.yaml as the route timing tests have it.
  static const Problem p = problem(
      *loadTaskFile(std::string(PICKPLACE_SOURCE_DIR) + "/tests/data/cells/shelf_move.yaml"),
      "movej 'above_place'");
  return p;
}

int seedCount() {
  const char* deep = std::getenv("PICKPLACE_DEEP");
  return deep != nullptr && std::string(deep) == "1" ? 1000 : 100;
}

/// The least clearance along a polyline, scanned every 0.5 mrad.
bool touches(const ConfigurationValidity& v, const std::vector<JointVector>& path) {
  for (size_t k = 1; k < path.size(); ++k) {
    const int n = static_cast<int>((path[k] - path[k - 1]).norm() / 5e-4) + 1;
    for (int i = 0; i <= n; ++i) {
      if (v.clearance(path[k - 1] + (path[k] - path[k - 1]) * i / n, 1.0) <= 0) return true;
    }
  }
  return false;
}

double pathLength(const std::vector<JointVector>& path) {
  double sum = 0;
  for (size_t k = 1; k < path.size(); ++k) sum += (path[k] - path[k - 1]).norm();
  return sum;
}

struct Tally {
  std::vector<double> ms;
  int ok = 0, touching = 0;
  double length_x = 0;
  double queries = 0;  ///< clearance queries of the path search and shortening (ours)
  std::vector<double> duration, segment_duration, ratio;  ///< s, s, 1 (ours)
  void report(benchmark::State& state, int seeds) const {
    std::vector<double> sorted = ms;
    std::sort(sorted.begin(), sorted.end());
    state.counters["median_ms"] = sorted[sorted.size() / 2];
    state.counters["p90_ms"] = sorted[sorted.size() * 9 / 10];
    state.counters["success"] = static_cast<double>(ok) / seeds;
    state.counters["length_x"] = ok > 0 ? length_x / ok : 0;
    state.counters["touching"] = touching;
    state.counters["seeds"] = seeds;
    if (queries > 0) state.counters["queries"] = ok > 0 ? queries / ok : 0;
    if (!duration.empty()) {
      state.counters["duration_s"] = median(duration);
      state.counters["segment_duration_s"] = median(segment_duration);
      state.counters["duration_ratio"] = median(ratio);
    }
  }
  static double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  }
};

double msSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

void routeOurs(benchmark::State& state, const Problem& p) {
  const int seeds = seedCount();
  const double straight = (p.to - p.from).norm();
  for (auto _ : state) {
    Tally tally;
    for (int seed = 1; seed <= seeds; ++seed) {
      RouteRequest request;
      request.from = p.from;
      request.to = p.to;
      request.speed = 0.5;
      request.path.seed = static_cast<std::uint32_t>(seed);
      const auto start = std::chrono::steady_clock::now();
      auto route = routeJointMove(p.task.robot, *p.validity, request);
      tally.ms.push_back(msSince(start));
      if (!route) continue;
      ++tally.ok;
      tally.length_x += route->path.length() / straight;
      tally.queries += route->path.clearance_queries;
      // The timed curve as it runs, at 0.5 mrad of joint motion per step or finer (the joint
      // speeds stay within the scaled limits).
      std::vector<JointVector> curve;
      const double peak = p.task.robot.maxVelocities().maxCoeff() * request.speed;
      const int n = static_cast<int>(route->duration() * peak * std::sqrt(6.0) / 5e-4) + 1;
      for (int i = 0; i <= n; ++i) curve.push_back(route->at(route->duration() * i / n).q);
      if (touches(*p.validity, curve)) ++tally.touching;
      // The per-segment timing of the same path, outside the timed part.
      auto segments =
          timeRouteBySegments(p.task.robot, *p.validity, route->path.waypoints, request, nullptr);
      if (segments) {
        double old = 0;
        for (const JointMove& m : *segments) old += m.duration;
        tally.duration.push_back(route->duration());
        tally.segment_duration.push_back(old);
        tally.ratio.push_back(route->duration() / old);
      }
    }
    tally.report(state, seeds);
  }
}

/// `range`: RRT-Connect's longest step, rad; 0: OMPL's default (MoveIt's, the peer as the issue
/// measured it).
void routeOmplFcl(benchmark::State& state, const Problem& p, double range = 0) {
  ompl::msg::noOutputHandler();
  const int seeds = seedCount();
  const double straight = (p.to - p.from).norm();
  const RobotModel& robot = p.task.robot;
  for (auto _ : state) {
    Tally tally;
    for (int seed = 1; seed <= seeds; ++seed) {
      const auto start = std::chrono::steady_clock::now();
      auto space = std::make_shared<ob::RealVectorStateSpace>(kDof);
      ob::RealVectorBounds bounds(kDof);
      for (int i = 0; i < kDof; ++i) {
        bounds.setLow(static_cast<unsigned>(i), robot.limits(i).min);
        bounds.setHigh(static_cast<unsigned>(i), robot.limits(i).max);
      }
      space->setBounds(bounds);
      og::SimpleSetup setup(space);
      auto toJoints = [](const ob::State* s) {
        const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
        JointVector q;
        for (int i = 0; i < kDof; ++i) q[i] = v->values[i];
        return q;
      };
      setup.setStateValidityChecker(
          [&](const ob::State* s) { return !p.fcl->collides(toJoints(s)); });
      setup.getSpaceInformation()->setStateValidityCheckingResolution(0.005);
      auto planner = std::make_shared<og::RRTConnect>(setup.getSpaceInformation());
      if (range > 0) planner->setRange(range);
      setup.setPlanner(planner);
      ob::ScopedState<> a(space), b(space);
      for (int i = 0; i < kDof; ++i) {
        a[static_cast<unsigned>(i)] = p.from[i];
        b[static_cast<unsigned>(i)] = p.to[i];
      }
      setup.setStartAndGoalStates(a, b);
      // OMPL's generators are seeded from one global seed, settable once per process: the
      // per-seed variation here is the planner's own sequence.
      const ob::PlannerStatus status = setup.solve(ob::timedPlannerTerminationCondition(1.0));
      bool ok = status == ob::PlannerStatus::EXACT_SOLUTION;
      if (ok) setup.simplifySolution();
      tally.ms.push_back(msSince(start));
      if (!ok) continue;
      ++tally.ok;
      std::vector<JointVector> path;
      for (const ob::State* s : setup.getSolutionPath().getStates()) path.push_back(toJoints(s));
      tally.length_x += pathLength(path) / straight;
      if (touches(*p.validity, path)) ++tally.touching;
    }
    tally.report(state, seeds);
  }
}

void BM_RoutePost_Ours(benchmark::State& state) {
  routeOurs(state, postProblem());
}
void BM_RoutePost_OmplFcl(benchmark::State& state) {
  routeOmplFcl(state, postProblem());
}
/// The peer with our router's range (JointPathOptions::range), for a like-for-like search.
void BM_RoutePost_OmplFclOurRange(benchmark::State& state) {
  routeOmplFcl(state, postProblem(), JointPathOptions{}.range);
}
void BM_RouteShelf_Ours(benchmark::State& state) {
  routeOurs(state, shelfProblem());
}
void BM_RouteShelf_OmplFcl(benchmark::State& state) {
  routeOmplFcl(state, shelfProblem());
}
void BM_RouteShelf_OmplFclOurRange(benchmark::State& state) {
  routeOmplFcl(state, shelfProblem(), JointPathOptions{}.range);
}
BENCHMARK(BM_RoutePost_Ours)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RoutePost_OmplFcl)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RoutePost_OmplFclOurRange)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RouteShelf_Ours)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RouteShelf_OmplFcl)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RouteShelf_OmplFclOurRange)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace pickplace::bench
