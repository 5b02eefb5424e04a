// Six-joint moves between any two states (motion/state_move.hpp) and the PTP profiles with
// boundary states and phase synchronisation (motion/joint_move.hpp).
#include <gtest/gtest.h>

#include <random>

#include "allocation_counter.hpp"
#include "pickplace/motion/joint_move.hpp"
#include "pickplace/motion/state_move.hpp"
#include "test_helpers.hpp"

namespace pickplace {
namespace {

ProfileLimits jointLimits(const RobotModel& model, int i) {
  const JointLimits& l = model.limits(i);
  return {l.max_velocity, l.max_acceleration, l.max_jerk};
}

/// A state within the limits that need not pass the velocity limit (that is refused), up to
/// 0.14 rad from the +-pi limits of joints 1 to 5 (so some moves cannot stop in time).
JointState randomState(const RobotModel& model, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  JointState s;
  s.q = test::randomConfiguration(model, rng, 3.0);
  for (int i = 0; i < kDof; ++i) {
    const JointLimits& l = model.limits(i);
    s.qd[i] = 0.7 * l.max_velocity * u(rng);
    s.qdd[i] = 0.7 * l.max_acceleration * u(rng);
  }
  return s;
}

TEST(StateMove, RandomStatesFinishTogetherAtTheSmallestCommonDuration) {
  const RobotModel model = test::robot("seed6r");
  std::mt19937_64 rng(23);
  const int n = test::caseCount(20000);
  int planned = 0, position_refused = 0;
  for (int c = 0; c < n; ++c) {
    StateMoveRequest r;
    r.from = randomState(model, rng);
    r.to = randomState(model, rng);
    if (c % 3 == 0) r.to.qd.setZero(), r.to.qdd.setZero();
    auto move = planStateMove(model, r);
    if (!move) {
      ASSERT_EQ(move.error().kind, ErrorKind::Limit) << move.error().message;
      const std::string& m = move.error().message;
      if (m.find("on the way") != std::string::npos) ++position_refused;
      ASSERT_NE(m.find("joint "), std::string::npos) << m;
      continue;
    }
    ++planned;
    const double T = move->duration;
    double slowest = 0;
    for (int i = 0; i < kDof; ++i) {
      const auto k = static_cast<size_t>(i);
      const KinematicState a{r.from.q[i], r.from.qd[i], r.from.qdd[i]};
      const KinematicState b{r.to.q[i], r.to.qd[i], r.to.qdd[i]};
      const JerkProfile own = *JerkProfile::minimumTime(a, b, jointLimits(model, i));
      slowest = std::max(slowest, own.duration());
      ASSERT_EQ(move->joints[k].duration(), T);
      const auto [lo, hi] = move->joints[k].positionRange();
      ASSERT_GE(lo, model.limits(i).min - 1e-12);
      ASSERT_LE(hi, model.limits(i).max + 1e-12);
      const ProfilePeaks pk = move->joints[k].peaks();
      ASSERT_LE(pk.velocity, model.limits(i).max_velocity * (1 + 1e-9));
      ASSERT_LE(pk.acceleration, model.limits(i).max_acceleration * (1 + 1e-9));
      ASSERT_LE(pk.jerk, model.limits(i).max_jerk * (1 + 1e-9));
    }
    ASSERT_GE(T, slowest);
    const JointState end = move->at(std::nextafter(T, 0.0));
    for (int i = 0; i < kDof; ++i) {
      ASSERT_NEAR(end.q[i], r.to.q[i], 1e-9);
      ASSERT_NEAR(end.qd[i], r.to.qd[i], 1e-9);
      ASSERT_NEAR(end.qdd[i], r.to.qdd[i], 1e-9);
    }
    if (T > slowest) {
      // Blocked for some joint at the slowest minimum: no duration in between works for all.
      for (int g = 0; g < 50; ++g) {
        const double t = slowest + (T - slowest) * g / 50;
        bool all = true;
        for (int i = 0; i < kDof && all; ++i) {
          all = bool(JerkProfile::withDuration({r.from.q[i], r.from.qd[i], r.from.qdd[i]},
                                               {r.to.q[i], r.to.qd[i], r.to.qdd[i]}, t,
                                               jointLimits(model, i)));
        }
        ASSERT_FALSE(all) << "case " << c << ": " << t << " s works, planned " << T;
      }
    }
  }
  EXPECT_GT(planned, n / 2);
  EXPECT_GT(position_refused, 0);  // moves that would leave the joint range happen
  // Blocked durations that push the common duration out are rare here (the slowest joint is
  // usually far slower than the others' blocked intervals): the next test builds one.
}

TEST(StateMove, ABlockedDurationOfOneJointPushesTheCommonDurationToItsNextInterval) {
  // Joint 1 moving, with a blocked interval just after its minimum time; joint 2 at rest to
  // rest over a distance whose double S takes a duration inside that interval: the move takes
  // the next duration joint 1 can take, and no duration before it works for both.
  const RobotModel model = test::robot("seed6r");
  const ProfileLimits l0 = jointLimits(model, 0), l1 = jointLimits(model, 1);
  std::mt19937_64 rng(43);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int attempt = 0; attempt < 100000; ++attempt) {
    const KinematicState a{u(rng), 0.9 * l0.max_velocity * u(rng),
                           0.9 * l0.max_acceleration * u(rng)};
    const KinematicState b{u(rng), 0.9 * l0.max_velocity * u(rng), 0};
    FeasibleDurations starts;
    auto own = JerkProfile::minimumTime(a, b, l0, &starts);
    if (!own || starts.count < 2) continue;
    const double blocked = own->duration() * 1.02;
    if (blocked >= starts.start[1] || JerkProfile::withDuration(a, b, blocked, l0)) continue;
    // Joint 2's distance for a double S of exactly `blocked` (bisection on the distance).
    double lo = 0, hi = 3;
    if (SCurveProfile::minimumTime(0, hi, l1)->duration() < blocked) continue;
    for (int it = 0; it < 200; ++it) {
      const double mid = (lo + hi) / 2;
      (SCurveProfile::minimumTime(0, mid, l1)->duration() < blocked ? lo : hi) = mid;
    }
    StateMoveRequest r;
    r.from.q[0] = a.position, r.from.qd[0] = a.velocity, r.from.qdd[0] = a.acceleration;
    r.to.q[0] = b.position, r.to.qd[0] = b.velocity;
    r.to.q[1] = hi;
    auto move = planStateMove(model, r);
    if (!move) continue;  // e.g. joint 1 would leave its range
    const double joint2 = SCurveProfile::minimumTime(0, hi, l1)->duration();
    ASSERT_GE(joint2, blocked);
    EXPECT_GT(move->duration, joint2);
    EXPECT_EQ(move->leading_joint, 0);
    bool found = false;
    for (int c = 1; c < starts.count; ++c)
      found = found || starts.start[static_cast<size_t>(c)] == move->duration;
    EXPECT_TRUE(found) << "the common duration is a start of one of joint 1's intervals";
    for (int g = 0; g < 20; ++g) {  // nothing in between works for joint 1
      const double t = joint2 + (move->duration - joint2) * g / 20;
      EXPECT_FALSE(JerkProfile::withDuration(a, b, t, l0)) << t;
    }
    const JointState end = move->at(std::nextafter(move->duration, 0.0));
    EXPECT_NEAR(end.q[0], b.position, 1e-9);
    EXPECT_NEAR(end.qd[0], b.velocity, 1e-9);
    EXPECT_NEAR(end.q[1], hi, 1e-9);
    return;
  }
  FAIL() << "no blocked interval found";
}

// The planner times the joints that cannot be the slowest without their own minimum
// (JerkProfile::durationBound) and the slowest one's bang-bang family only where it can
// decide: a slowest joint whose minimum is a bang-bang profile (a short move against a
// start's acceleration, the others still) must still set the common duration.
TEST(StateMove, ASlowestJointWhoseMinimumIsBangBangSetsTheCommonDuration) {
  const RobotModel model = test::robot("seed6r");
  std::mt19937_64 rng(47);
  std::uniform_real_distribution<double> u(-1, 1);
  const ProfileLimits l0 = jointLimits(model, 0);
  int found = 0;
  for (int c = 0; c < 20000 && found < 50; ++c) {
    const KinematicState a{0.3 * u(rng), 0.7 * l0.max_velocity * u(rng),
                           0.9 * l0.max_acceleration * u(rng)};
    const KinematicState b{a.position + 0.05 * u(rng), 0.7 * l0.max_velocity * u(rng),
                           0.9 * l0.max_acceleration * u(rng)};
    auto shape = JerkProfile::minimumTime(a, b, l0, nullptr, nullptr, /*tail=*/false);
    if (!shape || !JerkProfile::fasterTail(a, b, l0, *shape)) continue;
    StateMoveRequest r;
    r.from.q.setConstant(0.1), r.to.q.setConstant(0.1);
    r.from.q[0] = a.position, r.from.qd[0] = a.velocity, r.from.qdd[0] = a.acceleration;
    r.to.q[0] = b.position, r.to.qd[0] = b.velocity, r.to.qdd[0] = b.acceleration;
    const auto move = planStateMove(model, r);
    if (!move) continue;  // leaves the joint range on the way
    ++found;
    ASSERT_EQ(move->duration, shape->duration()) << "case " << c;
    ASSERT_EQ(move->leading_joint, 0) << "case " << c;
    const auto ref = planStateMoveByScan(model, r);
    ASSERT_TRUE(ref) << "case " << c;
    ASSERT_NEAR(move->duration, ref->duration, 1e-9 * ref->duration) << "case " << c;
  }
  EXPECT_EQ(found, 50);
}

TEST(StateMove, RestToRestIsTheSlowestDoubleS) {
  const RobotModel model = test::robot("seed6r");
  StateMoveRequest r;
  r.to.q << 1, -0.5, 0.5, 0.66, -0.9, 1.5;
  auto move = planStateMove(model, r);
  ASSERT_TRUE(move);
  double slowest = 0;
  int lead = -1;
  for (int i = 0; i < kDof; ++i) {
    const double t = SCurveProfile::minimumTime(0, r.to.q[i], jointLimits(model, i))->duration();
    if (t > slowest) slowest = t, lead = i;  // the first of equally slow joints
  }
  EXPECT_EQ(move->duration, slowest);
  EXPECT_EQ(move->leading_joint, lead);
}

TEST(StateMove, PlanningAndEvaluationDoNotAllocate) {
  const RobotModel model = test::robot("seed6r");
  StateMoveRequest r;
  r.from.qd << 0.5, -0.3, 0.2, 1, 0, -1;
  r.from.qdd << 1, 0, -2, 0, 3, 0;
  r.to.q << 1, -0.5, 0.5, 0.66, -0.9, 1.5;
  r.to.qd << 0, 0.2, 0, 0, 0.5, 0;
  JointState s;
  double sum = 0;
  long count = 0;
  {
    test::ScopedAllocationCount allocations;
    auto move = planStateMove(model, r);
    ASSERT_TRUE(move);
    for (int k = 0; k <= 100; ++k) {
      move->at(move->duration * k / 100, s);
      sum += s.q.sum();
    }
    count = allocations.count();
  }
  EXPECT_EQ(count, 0);
  EXPECT_TRUE(std::isfinite(sum));
}

TEST(StateMove, AStartTowardsAJointLimitThatCannotStopIsRefused) {
  const RobotModel model = test::robot("seed6r");
  StateMoveRequest r;
  r.from.q[0] = 3.0;
  r.from.qd[0] = 2.0;  // towards +pi, stopping takes more than 0.14 rad
  r.to.q[0] = 3.0;
  auto move = planStateMove(model, r);
  ASSERT_FALSE(move);
  EXPECT_EQ(move.error().kind, ErrorKind::Limit);
  EXPECT_NE(move.error().message.find("joint 1 (j1) would reach 3."), std::string::npos)
      << move.error().message;
  EXPECT_NE(move.error().message.find("over its upper limit 180.00 deg"), std::string::npos);
}

// --- PTP with boundary states ---------------------------------------------------------------

TEST(PtpBoundary, TheIssuesQuinticOverThePiLimitIsRefused) {
  // Joint 1 from 2.9 to 3.0 rad with 1.5 rad/s at the start peaks at 3.18 rad (limit pi).
  const RobotModel model = test::robot("seed6r");
  JointMoveRequest r;
  r.from[0] = 2.9;
  r.to[0] = 3.0;
  r.from_velocity[0] = 1.5;
  for (ProfileType type : {ProfileType::Quintic, ProfileType::Cubic, ProfileType::SCurve}) {
    r.profile = type;
    for (bool fixed : {false, true}) {
      // The minimum-time cubic brakes hard enough to stay below pi (3.117 rad): checked, kept.
      if (type == ProfileType::Cubic && !fixed) continue;
      if (fixed)
        r.duration = 3.0;
      else
        r.duration.reset();
      auto move = planJointMove(model, r);
      ASSERT_FALSE(move) << profileTypeName(type) << (fixed ? " fixed" : "");
      EXPECT_EQ(move.error().kind, ErrorKind::Limit);
      EXPECT_NE(move.error().message.find("joint 1 (j1)"), std::string::npos)
          << move.error().message;
      EXPECT_NE(move.error().message.find("over its upper limit 180.00 deg"), std::string::npos)
          << move.error().message;
    }
  }
  r.profile = ProfileType::Cubic;
  r.duration.reset();
  auto cubic = planJointMove(model, r);
  ASSERT_TRUE(cubic) << cubic.error().message;
  EXPECT_LE(cubic->joints[0].positionRange().second, model.limits(0).max);
  EXPECT_GT(cubic->joints[0].positionRange().second, 3.1);  // it does overshoot 3.0
  r.profile = ProfileType::Quintic;
  auto quintic = planJointMove(model, r);
  EXPECT_NE(quintic.error().message.find("peaks at 3.18"), std::string::npos)
      << quintic.error().message;
  // Away from the limit the same boundary velocity is fine.
  r.from[0] = 1.9, r.to[0] = 2.0;
  EXPECT_TRUE(planJointMove(model, r));
}

TEST(PtpBoundary, ScurveWithBoundaryStatesMatchesTheStateMove) {
  const RobotModel model = test::robot("seed6r");
  JointMoveRequest r;
  r.profile = ProfileType::SCurve;
  r.to << 1, -0.5, 0.5, 0.66, -0.9, 1.5;
  r.from_velocity << 0.5, 0, 0, 0, 0, -0.2;
  r.to_velocity << 0.3, -0.1, 0, 0, 0.4, 0;
  r.from_acceleration << 1, 0, 0, -1, 0, 0;
  r.to_acceleration << 0, 0, 0.5, 0, 0, 0;
  auto move = planJointMove(model, r);
  ASSERT_TRUE(move) << move.error().message;
  StateMoveRequest s;
  s.from.q = r.from, s.from.qd = r.from_velocity, s.from.qdd = r.from_acceleration;
  s.to.q = r.to, s.to.qd = r.to_velocity, s.to.qdd = r.to_acceleration;
  auto state = planStateMove(model, s);
  ASSERT_TRUE(state);
  EXPECT_EQ(move->duration, state->duration);
  EXPECT_EQ(move->profile, ProfileType::SCurve);
  EXPECT_EQ(move->joints[0].type(), ProfileType::SCurve);
  const JointState a = move->at(0);
  EXPECT_EQ(a.qd, r.from_velocity);
  EXPECT_EQ(a.qdd, r.from_acceleration);
  EXPECT_TRUE(checkJointLimits(model, *move).empty());
  // A fixed duration longer than the minimum is met exactly; shorter is refused.
  r.duration = move->duration * 1.5;
  auto slow = planJointMove(model, r);
  ASSERT_TRUE(slow) << slow.error().message;
  EXPECT_EQ(slow->duration, *r.duration);
  EXPECT_NEAR(slow->at(std::nextafter(*r.duration, 0.0)).qd[4], 0.4, 1e-9);
  r.duration = move->duration * 0.5;
  EXPECT_FALSE(planJointMove(model, r));
  // Boundary accelerations with a cubic are refused.
  r.duration.reset();
  r.profile = ProfileType::Cubic;
  auto cubic = planJointMove(model, r);
  ASSERT_FALSE(cubic);
  EXPECT_NE(cubic.error().message.find("boundary accelerations"), std::string::npos);
  // The quintic takes them.
  r.profile = ProfileType::Quintic;
  auto quintic = planJointMove(model, r);
  ASSERT_TRUE(quintic) << quintic.error().message;
  EXPECT_NEAR(quintic->at(0).qdd[0], 1, 1e-12);
  EXPECT_NEAR(quintic->at(quintic->duration).qdd[2], 0.5, 1e-9);
}

// --- Phase synchronisation ------------------------------------------------------------------

/// Largest distance of a sampled move from the straight line between its ends [rad].
double lineDeviation(const JointMove& move) {
  const JointVector a = move.start(), d = move.end() - a;
  double worst = 0;
  for (int k = 0; k <= 200; ++k) {
    const JointVector q = move.at(move.duration * k / 200).q - a;
    const double s = q.dot(d) / d.squaredNorm();
    worst = std::max(worst, (q - s * d).cwiseAbs().maxCoeff());
  }
  return worst;
}

TEST(PtpPhase, EveryJointStaysOnTheLineAtTheFastestSharedShape) {
  const RobotModel model = test::robot("seed6r");
  std::mt19937_64 rng(29);
  const int n = test::caseCount(2000);
  for (int c = 0; c < n; ++c) {
    JointMoveRequest r;
    r.from = test::randomConfiguration(model, rng);
    r.to = test::randomConfiguration(model, rng);
    r.profile = c % 2 == 0 ? ProfileType::Lspb : ProfileType::SCurve;
    r.speed = c % 3 == 0 ? 0.5 : 1.0;
    auto phase = planJointMove(model, r);
    ASSERT_TRUE(phase) << phase.error().message;
    ASSERT_LE(lineDeviation(*phase), 1e-12 * (1 + (r.to - r.from).norm())) << "case " << c;
    r.synchronization = PtpSynchronization::Time;
    auto time = planJointMove(model, r);
    ASSERT_TRUE(time);
    ASSERT_GE(phase->duration, time->duration * (1 - 1e-12));
    // Within every joint's limits, and one joint at a limit (else it could be faster).
    double tightest = 0;
    for (int i = 0; i < kDof; ++i) {
      const ProfilePeaks pk = phase->joints[static_cast<size_t>(i)].peaks();
      const ProfileLimits l = jointLimits(model, i);
      const double s = r.speed;
      double u = std::max(pk.velocity / (l.max_velocity * s),
                          pk.acceleration / (l.max_acceleration * s * s));
      if (r.profile == ProfileType::SCurve) u = std::max(u, pk.jerk / (l.max_jerk * s * s * s));
      ASSERT_LE(u, 1 + 1e-9) << "case " << c << " joint " << i + 1;
      tightest = std::max(tightest, u);
    }
    ASSERT_NEAR(tightest, 1, 1e-9);
    EXPECT_TRUE(phase->at(phase->duration).q == r.to);
  }
}

TEST(PtpPhase, TimeSynchronisationLeavesTheLine) {
  // The issue's observation: with time synchronisation joint 6 leaves the line.
  const RobotModel model = test::robot("seed6r");
  JointMoveRequest r;
  r.to << 1, -0.5, 0.5, 0.66, -0.9, 1.5;
  r.synchronization = PtpSynchronization::Time;
  for (ProfileType type : {ProfileType::Lspb, ProfileType::SCurve}) {
    r.profile = type;
    EXPECT_GT(lineDeviation(*planJointMove(model, r)), 1e-3) << profileTypeName(type);
  }
}

}  // namespace
}  // namespace pickplace
