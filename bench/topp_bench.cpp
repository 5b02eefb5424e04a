// Time-optimal path parameterisation (issue 13) on the 100 mm vertical line of seed6r (TCP x
// 170 mm, tool down, z 55 -> -45 mm, 6.25 m/s so that only the joints bind):
//  - BM_ToppLine/N: parameterizePath alone on N grid points of the line's joint path (IK,
//    dq/ds by the Jacobian and d2q/ds2 by differences prepared outside the loop). TOPP-RA (C++)
//    was measured on this line in issue 13: 121-190 us at 100 grid points, 1.2-1.9 ms at 1000
//    (and 0.5616 s of motion at 1000); counter duration_s is ours.
//  - BM_LinJointLimited: the whole line planned at 1e6 m/s^2 of TCP acceleration, re-timed by
//    TOPP-RA on its path grid; beside it BM_LinTcpLimited: the same line at the CLI's default
//    1 m/s^2, where the TCP acceleration binds over most of the line (its nominal LSPB, slowed
//    for the joints between 28 and 53 mm), and duration_s of each.
#include <benchmark/benchmark.h>

#include <Eigen/LU>
#include <algorithm>

#include "pickplace/core/rotation.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/formats/robot_file.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"
#include "pickplace/kinematics/ik.hpp"
#include "pickplace/motion/cartesian_move.hpp"
#include "pickplace/motion/path_parameterization.hpp"

namespace {

using namespace pickplace;

const RobotModel& seed() {
  static const RobotModel model = loadRobot("seed6r").value();
  return model;
}

Pose lineFrom() {
  return poseFromXyzRpy(Vector3(0.17, 0, 0.055), Rpy{kPi, 0, 0});
}
Pose lineTo() {
  return poseFromXyzRpy(Vector3(0.17, 0, -0.045), Rpy{kPi, 0, 0});
}

/// The line's joint path at n grid points of its length s [m]: IK nearest to the point before,
/// dq/ds from the Jacobian (the twist per metre is (0, 0, -1, 0, 0, 0)), d2q/ds2 by central
/// differences of dq/ds.
GridPath lineGrid(int n) {
  const RobotModel& model = seed();
  const IkSolver ik(model);
  const Vector3 p0 = lineFrom().translation(), p1 = lineTo().translation();
  const double length = (p1 - p0).norm();
  Eigen::Matrix<double, 6, 1> twist;
  twist << (p1 - p0) / length, 0, 0, 0;
  GridPath g;
  JointVector q = ik.solveNearest(lineFrom(), model.home())->q;
  for (int i = 0; i < n; ++i) {
    const double s = length * i / (n - 1);
    Pose X = lineFrom();
    X.translation() = p0 + (p1 - p0) * (s / length);
    q = ik.solveNearest(X, q)->q;
    g.s.push_back(s);
    g.q.push_back(q);
    g.dq.push_back(
        Eigen::PartialPivLU<Eigen::Matrix<double, 6, 6>>(jacobian(model, q)).solve(twist));
  }
  for (int i = 0; i < n; ++i) {
    const int a = std::clamp(i - 1, 0, n - 3), b = a + 2;
    g.ddq.push_back((g.dq[static_cast<size_t>(b)] - g.dq[static_cast<size_t>(a)]) /
                    (g.s[static_cast<size_t>(b)] - g.s[static_cast<size_t>(a)]));
  }
  return g;
}

void BM_ToppLine(benchmark::State& state) {
  const GridPath grid = lineGrid(static_cast<int>(state.range(0)));
  PathLimits limits;
  limits.max_velocity = seed().maxVelocities();
  limits.max_acceleration = seed().maxAccelerations();
  double duration = 0;
  for (auto _ : state) {
    auto timing = parameterizePath(grid, limits);
    duration = timing->duration();
    benchmark::DoNotOptimize(duration);
  }
  state.counters["duration_s"] = duration;
}
BENCHMARK(BM_ToppLine)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);

void planLine(benchmark::State& state, double acceleration) {
  const RobotModel& model = seed();
  const IkSolver ik(model);
  CartesianMoveRequest r;
  r.from = lineFrom();
  r.to = lineTo();
  r.start = ik.solveNearest(r.from, model.home())->q;
  r.limits.speed = 6.25;
  r.limits.acceleration = acceleration;
  double duration = 0;
  for (auto _ : state) {
    const CartesianMove m = planCartesianMove(model, ik, r).value();
    duration = m.duration();
    benchmark::DoNotOptimize(duration);
  }
  state.counters["duration_s"] = duration;
}
void BM_LinJointLimited(benchmark::State& s) {
  planLine(s, 1e6);
}
void BM_LinTcpLimited(benchmark::State& s) {
  planLine(s, 1.0);
}
BENCHMARK(BM_LinJointLimited)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LinTcpLimited)->Unit(benchmark::kMicrosecond);

}  // namespace
