// Jerk-limited moves from any state (motion/state_move.hpp), beside our rest-to-rest S-curve
// PTP on the same robot: planning one six-joint move, and evaluating it at one instant.
// 1000 seeded random problems on seed6r, cycled, so no problem is planned twice in a row.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "pickplace/formats/robot_file.hpp"
#include "pickplace/motion/joint_move.hpp"
#include "pickplace/motion/state_move.hpp"

namespace {

using namespace pickplace;

const RobotModel& robot() {
  static const RobotModel model = loadRobot("seed6r").value();
  return model;
}

enum class Kind { MovingToMoving, MovingToRest, RestToRest };

/// Positions within +-2.5 rad, velocities and accelerations up to 0.7 of the limits (the
/// requests planStateMove accepts: about 1 in 30 would leave the joint range and is dropped).
std::vector<StateMoveRequest> problems(Kind kind) {
  const RobotModel& model = robot();
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<StateMoveRequest> out;
  while (out.size() < 1000) {
    StateMoveRequest r;
    for (int i = 0; i < kDof; ++i) {
      const JointLimits& l = model.limits(i);
      r.from.q[i] = 2.5 * u(rng);
      r.to.q[i] = 2.5 * u(rng);
      if (kind != Kind::RestToRest) {
        r.from.qd[i] = 0.7 * l.max_velocity * u(rng);
        r.from.qdd[i] = 0.7 * l.max_acceleration * u(rng);
      }
      if (kind == Kind::MovingToMoving) {
        r.to.qd[i] = 0.7 * l.max_velocity * u(rng);
        r.to.qdd[i] = 0.7 * l.max_acceleration * u(rng);
      }
    }
    if (planStateMove(model, r)) out.push_back(r);
  }
  return out;
}

/// by_scan: the same plans by the sampled scan that the closed form replaced (the reference,
/// planStateMoveByScan): the before and after side by side in one run.
void planStateMoves(benchmark::State& state, Kind kind, bool by_scan = false) {
  const RobotModel& model = robot();
  const std::vector<StateMoveRequest> all = problems(kind);
  size_t k = 0;
  for (auto _ : state) {
    auto move = by_scan ? planStateMoveByScan(model, all[k]) : planStateMove(model, all[k]);
    benchmark::DoNotOptimize(move);
    k = (k + 1) % all.size();
  }
}
void BM_StateMovePlan_MovingToMoving(benchmark::State& s) {
  planStateMoves(s, Kind::MovingToMoving);
}
void BM_StateMovePlan_MovingToRest(benchmark::State& s) {
  planStateMoves(s, Kind::MovingToRest);
}
void BM_StateMovePlan_RestToRest(benchmark::State& s) {
  planStateMoves(s, Kind::RestToRest);
}
BENCHMARK(BM_StateMovePlan_MovingToMoving);
BENCHMARK(BM_StateMovePlan_MovingToRest);
BENCHMARK(BM_StateMovePlan_RestToRest);
void BM_StateMovePlanByScan_MovingToMoving(benchmark::State& s) {
  planStateMoves(s, Kind::MovingToMoving, true);
}
void BM_StateMovePlanByScan_MovingToRest(benchmark::State& s) {
  planStateMoves(s, Kind::MovingToRest, true);
}
void BM_StateMovePlanByScan_RestToRest(benchmark::State& s) {
  planStateMoves(s, Kind::RestToRest, true);
}
BENCHMARK(BM_StateMovePlanByScan_MovingToMoving);
BENCHMARK(BM_StateMovePlanByScan_MovingToRest);
BENCHMARK(BM_StateMovePlanByScan_RestToRest);

/// The peer: our rest-to-rest S-curve PTP (closed form per joint, time or phase synchronised).
void planRestToRestPtp(benchmark::State& state, PtpSynchronization sync) {
  const RobotModel& model = robot();
  const std::vector<StateMoveRequest> all = problems(Kind::RestToRest);
  size_t k = 0;
  JointMoveRequest r;
  r.profile = ProfileType::SCurve;
  r.synchronization = sync;
  for (auto _ : state) {
    r.from = all[k].from.q;
    r.to = all[k].to.q;
    auto move = planJointMove(model, r);
    benchmark::DoNotOptimize(move);
    k = (k + 1) % all.size();
  }
}
void BM_ScurvePtpPlan_RestToRest_TimeSync(benchmark::State& s) {
  planRestToRestPtp(s, PtpSynchronization::Time);
}
void BM_ScurvePtpPlan_RestToRest_PhaseSync(benchmark::State& s) {
  planRestToRestPtp(s, PtpSynchronization::Phase);
}
BENCHMARK(BM_ScurvePtpPlan_RestToRest_TimeSync);
BENCHMARK(BM_ScurvePtpPlan_RestToRest_PhaseSync);

/// One instant of a planned six-joint move: position, velocity, acceleration, jerk.
void BM_StateMoveEvaluate(benchmark::State& state) {
  const RobotModel& model = robot();
  const StateMove move = planStateMove(model, problems(Kind::MovingToMoving)[0]).value();
  std::mt19937_64 rng(37);
  std::uniform_real_distribution<double> u(0, move.duration);
  std::vector<double> times(1024);
  for (double& t : times) t = u(rng);
  JointState s;
  size_t k = 0;
  for (auto _ : state) {
    move.at(times[k], s);
    benchmark::DoNotOptimize(s);
    k = (k + 1) & 1023;
  }
}
BENCHMARK(BM_StateMoveEvaluate);

void BM_ScurvePtpEvaluate(benchmark::State& state) {
  const RobotModel& model = robot();
  JointMoveRequest r;
  r.profile = ProfileType::SCurve;
  r.to << 1, -0.5, 0.5, 0.66, -0.9, 1.5;
  const JointMove move = planJointMove(model, r).value();
  std::mt19937_64 rng(37);
  std::uniform_real_distribution<double> u(0, move.duration);
  std::vector<double> times(1024);
  for (double& t : times) t = u(rng);
  size_t k = 0;
  for (auto _ : state) {
    JointState s = move.at(times[k]);
    benchmark::DoNotOptimize(s);
    k = (k + 1) & 1023;
  }
}
BENCHMARK(BM_ScurvePtpEvaluate);

}  // namespace
