// JerkProfile's closed-form solver against the sampled scan it replaced (minimumTimeByScan,
// withDurationByScan, planStateMoveByScan): the same feasibility, the same minimum times, the
// end state reached and the limits held, on seeded random problems.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "pickplace/motion/jerk_profile.hpp"
#include "pickplace/motion/state_move.hpp"
#include "test_helpers.hpp"

namespace pickplace {
namespace {

struct Problem {
  KinematicState start, target;
  ProfileLimits limits;
};

/// Limits over two decades; boundary states anywhere within them, with the special values
/// where the shape changes form mixed in: zero accelerations, states at rest, velocities at
/// the limit's edge (scaled so that they need not pass it), short moves.
Problem randomProblem(std::mt19937_64& rng, int c) {
  std::uniform_real_distribution<double> u(-1, 1), m(0, 1);
  Problem k;
  k.limits = {0.2 + 3 * m(rng), 0.5 + 10 * m(rng), 1 + 100 * m(rng)};
  const double V = k.limits.max_velocity, A = k.limits.max_acceleration;
  k.start = {2 * u(rng), V * u(rng), A * u(rng)};
  k.target = {2 * u(rng), V * u(rng), A * u(rng)};
  if (c % 4 == 0) k.start.acceleration = 0;
  if (c % 6 == 1) k.target.acceleration = 0;
  if (c % 5 == 0) k.target.velocity = k.target.acceleration = 0;
  if (c % 7 == 0) k.start.velocity = k.start.acceleration = 0;
  if (c % 11 == 0) k.target.position = k.start.position + 1e-3 * u(rng);
  if (c % 13 == 0) k.start.velocity = 0.999 * V * (u(rng) > 0 ? 1 : -1);
  return k;
}

/// The end state (before the exact snap at the duration) and the limits at 33 samples.
void expectReachesWithinLimits(const JerkProfile& p, const Problem& k, const std::string& what) {
  const ProfileState end = p.at(std::nextafter(p.duration(), 0.0));
  ASSERT_NEAR(end.position, k.target.position, 1e-9) << what;
  ASSERT_NEAR(end.velocity, k.target.velocity, 1e-9) << what;
  ASSERT_NEAR(end.acceleration, k.target.acceleration, 1e-9) << what;
  const double tol = 1 + 1e-9;
  for (int i = 0; i <= 32; ++i) {
    const ProfileState s = p.at(p.duration() * i / 32);
    ASSERT_LE(std::abs(s.velocity), k.limits.max_velocity * tol) << what;
    ASSERT_LE(std::abs(s.acceleration), k.limits.max_acceleration * tol) << what;
    ASSERT_LE(std::abs(s.jerk), k.limits.max_jerk * tol) << what;
  }
  const ProfilePeaks pk = p.peaks();
  ASSERT_LE(pk.velocity, k.limits.max_velocity * tol) << what;
  ASSERT_LE(pk.acceleration, k.limits.max_acceleration * tol) << what;
}

std::string describe(const Problem& k) {
  char buf[512];
  std::snprintf(buf, sizeof buf, "{{%a, %a, %a}, {%a, %a, %a}, {%a, %a, %a}}", k.start.position,
                k.start.velocity, k.start.acceleration, k.target.position, k.target.velocity,
                k.target.acceleration, k.limits.max_velocity, k.limits.max_acceleration,
                k.limits.max_jerk);
  return buf;
}

TEST(JerkClosedForm, OneAxisEqualsTheScan) {
  std::mt19937_64 rng(31);
  const int n = test::caseCount(1'000'000);  // 1e5 in CI, 1e6 with PICKPLACE_DEEP=1
  double largest = 0;
  int planned = 0, stretched = 0, blocked = 0, scan_missed = 0;
  for (int c = 0; c < n; ++c) {
    const Problem k = randomProblem(rng, c);
    const std::string what = "case " + std::to_string(c) + " " + describe(k);
    const auto ref = JerkProfile::minimumTimeByScan(k.start, k.target, k.limits);
    const auto got = JerkProfile::minimumTime(k.start, k.target, k.limits);
    ASSERT_EQ(bool(ref), bool(got)) << what;
    if (!ref) {
      ASSERT_EQ(ref.error().message, got.error().message) << what;
      continue;
    }
    ++planned;
    const double diff = std::abs(got->duration() - ref->duration()) / ref->duration();
    largest = std::max(largest, diff);
    ASSERT_LE(diff, 1e-9) << what << ": " << got->duration() << " s, the scan " << ref->duration()
                          << " s";
    expectReachesWithinLimits(*got, k, what);
    for (double f : {1.01, 1.3, 2.5}) {
      const double T = ref->duration() * f;
      const auto r = JerkProfile::withDurationByScan(k.start, k.target, T, k.limits);
      const auto g = JerkProfile::withDuration(k.start, k.target, T, k.limits);
      if (!r && g) {
        // A root the scan's grid misses (two roots of the stretched distance equation inside
        // one step of its grid, where it samples no dip), so it calls T blocked: the closed
        // form's profile must then be a real one, checked on its own.
        ++scan_missed;
        ASSERT_EQ(g->duration(), T);
        expectReachesWithinLimits(*g, k, what + " stretched, missed by the scan");
        continue;
      }
      ASSERT_EQ(bool(r), bool(g)) << what << " at " << f
                                  << " x: " << (r ? g.error().message : r.error().message);
      if (!g) {
        ASSERT_EQ(r.error().message, g.error().message) << what;
        ++blocked;
        continue;
      }
      ++stretched;
      ASSERT_EQ(g->duration(), T);
      expectReachesWithinLimits(*g, k, what + " stretched");
    }
  }
  std::printf(
      "one axis: %d planned, %d stretched, %d blocked, %d stretched that the scan "
      "calls blocked; largest relative difference of the minimum times %.3g\n",
      planned, stretched, blocked, scan_missed, largest);
  EXPECT_GT(planned, n * 8 / 10);
  EXPECT_GT(blocked, 0);
  EXPECT_LT(scan_missed, stretched / 1000);
}

// The two steps a synchronised move takes (the peak-velocity shape, then the bang-bang family
// where it can decide) give what one step gives: the same profile, the same feasible starts.
TEST(JerkClosedForm, MinimumTimeInTwoStepsIsMinimumTimeInOne) {
  std::mt19937_64 rng(41);
  const int n = test::caseCount(200'000);  // 2e4 in CI
  int faster_tail = 0;
  for (int c = 0; c < n; ++c) {
    const Problem k = randomProblem(rng, c);
    const std::string what = "case " + std::to_string(c) + " " + describe(k);
    FeasibleDurations once, twice;
    const auto one = JerkProfile::minimumTime(k.start, k.target, k.limits, &once);
    auto two = JerkProfile::minimumTime(k.start, k.target, k.limits, &twice, nullptr, false);
    ASSERT_EQ(bool(one), bool(two)) << what;
    if (!one) {
      ASSERT_EQ(one.error().message, two.error().message) << what;
      continue;
    }
    if (JerkProfile::fasterTail(k.start, k.target, k.limits, *two, &twice)) ++faster_tail;
    ASSERT_EQ(two->duration(), one->duration()) << what;
    ASSERT_EQ(two->phaseCount(), one->phaseCount()) << what;
    for (int p = 0; p < one->phaseCount(); ++p) {
      ASSERT_EQ(two->phaseDuration(p), one->phaseDuration(p)) << what << " phase " << p;
      ASSERT_EQ(two->phaseJerk(p), one->phaseJerk(p)) << what << " phase " << p;
    }
    ASSERT_EQ(twice.count, once.count) << what;
    for (int i = 0; i < once.count; ++i)
      ASSERT_EQ(twice.start[static_cast<size_t>(i)], once.start[static_cast<size_t>(i)]) << what;
  }
  std::printf("two steps: the bang-bang family faster in %d of %d\n", faster_tail, n);
  EXPECT_GT(faster_tail, n / 1000);  // the second step is not idle here
}

// durationBound is what lets a synchronised move skip the joints that cannot be the slowest:
// never below the minimum time (a profile outside the family, so this also checks that the
// family's minimum is no slower than it), and the same errors.
TEST(JerkClosedForm, TheDurationBoundIsNeverBelowTheMinimumTime) {
  std::mt19937_64 rng(43);
  const int n = test::caseCount(200'000);  // 2e4 in CI
  int tight = 0, planned = 0;
  for (int c = 0; c < n; ++c) {
    const Problem k = randomProblem(rng, c);
    const std::string what = "case " + std::to_string(c) + " " + describe(k);
    const auto minimum = JerkProfile::minimumTime(k.start, k.target, k.limits);
    const auto bound = JerkProfile::durationBound(k.start, k.target, k.limits);
    ASSERT_EQ(bool(minimum), bool(bound)) << what;
    if (!minimum) {
      ASSERT_EQ(minimum.error().message, bound.error().message) << what;
      continue;
    }
    ++planned;
    ASSERT_GE(*bound, minimum->duration() * (1 - 1e-12)) << what;
    if (*bound <= minimum->duration() * (1 + 1e-9)) ++tight;
  }
  std::printf("duration bound: equal to the minimum (a cruise at the limit) in %d of %d\n", tight,
              planned);
  EXPECT_GT(planned, n * 8 / 10);
  EXPECT_GT(tight, 0);
}

TEST(JerkClosedForm, SixJointsEqualTheScan) {
  const RobotModel model = test::robot("seed6r");
  std::mt19937_64 rng(37);
  std::uniform_real_distribution<double> u(-1, 1);
  const int n = test::caseCount(100'000);  // 1e4 in CI, 1e5 with PICKPLACE_DEEP=1
  double largest = 0;
  int planned = 0;
  for (int c = 0; c < n; ++c) {
    StateMoveRequest r;
    r.from.q = test::randomConfiguration(model, rng, 3.0);
    r.to.q = test::randomConfiguration(model, rng, 3.0);
    const double fraction = c % 2 == 0 ? 0.7 : 0.9;
    for (int i = 0; i < kDof; ++i) {
      const JointLimits& l = model.limits(i);
      r.from.qd[i] = fraction * l.max_velocity * u(rng);
      r.from.qdd[i] = fraction * l.max_acceleration * u(rng);
      r.to.qd[i] = fraction * l.max_velocity * u(rng);
      r.to.qdd[i] = fraction * l.max_acceleration * u(rng);
    }
    if (c % 3 == 0) r.to.qd.setZero(), r.to.qdd.setZero();
    if (c % 7 == 0) r.speed = 0.5;
    const auto ref = planStateMoveByScan(model, r);
    const auto got = planStateMove(model, r);
    const std::string what = "case " + std::to_string(c);
    ASSERT_EQ(bool(ref), bool(got))
        << what << ": " << (ref ? got.error().message : ref.error().message);
    if (!ref) {
      ASSERT_EQ(ref.error().kind, got.error().kind) << what;
      continue;
    }
    ++planned;
    const double diff = std::abs(got->duration - ref->duration) / ref->duration;
    largest = std::max(largest, diff);
    ASSERT_LE(diff, 1e-9) << what;
    const JointState end = got->at(std::nextafter(got->duration, 0.0));
    for (int i = 0; i < kDof; ++i) {
      ASSERT_NEAR(end.q[i], r.to.q[i], 1e-9) << what << " joint " << i;
      ASSERT_NEAR(end.qd[i], r.to.qd[i], 1e-9) << what << " joint " << i;
      ASSERT_NEAR(end.qdd[i], r.to.qdd[i], 1e-9) << what << " joint " << i;
      const JointLimits& l = model.limits(i);
      const ProfilePeaks pk = got->joints[static_cast<size_t>(i)].peaks();
      ASSERT_LE(pk.velocity, l.max_velocity * r.speed * (1 + 1e-9)) << what;
      ASSERT_LE(pk.acceleration, l.max_acceleration * r.speed * r.speed * (1 + 1e-9)) << what;
      ASSERT_EQ(got->joints[static_cast<size_t>(i)].duration(), got->duration) << what;
    }
  }
  std::printf("six joints: %d of %d planned; largest relative difference of the durations %.3g\n",
              planned, n, largest);
  EXPECT_GT(planned, n / 2);
}

}  // namespace
}  // namespace pickplace
