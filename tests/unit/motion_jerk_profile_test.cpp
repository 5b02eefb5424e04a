// Jerk-limited profiles between any two states (motion/jerk_profile.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>
#include <string>

#include "pickplace/motion/jerk_profile.hpp"
#include "pickplace/motion/profiles.hpp"

namespace pickplace {
namespace {

/// 1e5 cases in CI, 1e7 with PICKPLACE_DEEP=1.
int generalCaseCount() {
  const char* deep = std::getenv("PICKPLACE_DEEP");
  return (deep != nullptr && std::string(deep) == "1") ? 10'000'000 : 100'000;
}

struct Case {
  KinematicState start, target;
  ProfileLimits limits;
};

/// Limits over two decades, boundary states anywhere within them (a fifth of the targets at
/// rest, a quarter of the starts without acceleration), positions within +-2.
Case randomCase(std::mt19937_64& rng, int c) {
  std::uniform_real_distribution<double> u(-1, 1), m(0, 1);
  Case k;
  k.limits = {0.2 + 3 * m(rng), 0.5 + 10 * m(rng), 1 + 100 * m(rng)};
  k.start = {2 * u(rng), k.limits.max_velocity * u(rng), k.limits.max_acceleration * u(rng)};
  k.target = {2 * u(rng), k.limits.max_velocity * u(rng), k.limits.max_acceleration * u(rng)};
  if (c % 4 == 0) k.start.acceleration = 0;
  if (c % 5 == 0) k.target.velocity = k.target.acceleration = 0;
  if (c % 7 == 0) k.start.velocity = k.start.acceleration = 0;
  return k;
}

/// The end state (before the exact snap at the duration), the limits at every sample and at
/// every phase boundary from both sides, the position within positionRange(), and continuity.
void expectValid(const JerkProfile& p, const Case& k, const std::string& what) {
  const double T = p.duration();
  const ProfileState end = p.at(std::nextafter(T, 0.0));
  ASSERT_NEAR(end.position, k.target.position, 1e-9) << what;
  ASSERT_NEAR(end.velocity, k.target.velocity, 1e-9) << what;
  ASSERT_NEAR(end.acceleration, k.target.acceleration, 1e-9) << what;
  const ProfileState begin = p.at(0);
  ASSERT_EQ(begin.position, k.start.position);
  ASSERT_EQ(p.at(T).position, k.target.position);
  const double tol = 1 + 1e-9;
  const auto [lo, hi] = p.positionRange();
  auto check = [&](double t) {
    const ProfileState s = p.at(t);
    ASSERT_LE(std::abs(s.velocity), k.limits.max_velocity * tol) << what << " t " << t;
    ASSERT_LE(std::abs(s.acceleration), k.limits.max_acceleration * tol) << what << " t " << t;
    ASSERT_LE(std::abs(s.jerk), k.limits.max_jerk * tol) << what << " t " << t;
    ASSERT_GE(s.position, lo - 1e-12) << what << " t " << t;
    ASSERT_LE(s.position, hi + 1e-12) << what << " t " << t;
  };
  constexpr int kSamples = 32;
  for (int i = 0; i <= kSamples; ++i) check(T * i / kSamples);
  double t = 0;
  for (int ph = 0; ph + 1 < p.phaseCount(); ++ph) {
    t += p.phaseDuration(ph);
    const double eps = 1e-9 * std::max(T, 1.0);
    check(t - eps);
    check(t + eps);
    const ProfileState a = p.at(t - eps), b = p.at(t + eps);
    ASSERT_NEAR(a.position, b.position, 2.5 * eps * k.limits.max_velocity) << what;
    ASSERT_NEAR(a.velocity, b.velocity, 2.5 * eps * k.limits.max_acceleration) << what;
    ASSERT_NEAR(a.acceleration, b.acceleration, 2.5 * eps * k.limits.max_jerk) << what;
  }
  const ProfilePeaks pk = p.peaks();
  ASSERT_LE(pk.velocity, k.limits.max_velocity * tol) << what;
  ASSERT_LE(pk.acceleration, k.limits.max_acceleration * tol) << what;
  ASSERT_LE(pk.jerk, k.limits.max_jerk * tol) << what;
}

TEST(JerkProfile, RandomGeneralStatesReachTheTargetWithinTheLimits) {
  std::mt19937_64 rng(13);
  const int n = generalCaseCount();
  int planned = 0, refused = 0, stretched = 0, blocked = 0;
  for (int c = 0; c < n; ++c) {
    const Case k = randomCase(rng, c);
    auto p = JerkProfile::minimumTime(k.start, k.target, k.limits);
    if (!p) {
      // Only a boundary state that must pass the velocity limit is refused.
      ASSERT_EQ(p.error().kind, ErrorKind::Limit) << p.error().message;
      ASSERT_NE(p.error().message.find("velocity limit"), std::string::npos);
      ++refused;
      continue;
    }
    ++planned;
    expectValid(*p, k, "case " + std::to_string(c));
    // A longer duration is reached exactly, or refused as blocked.
    const double T = p->duration() * (c % 3 == 0 ? 1.01 : 2.5);
    auto q = JerkProfile::withDuration(k.start, k.target, T, k.limits);
    if (q) {
      ++stretched;
      ASSERT_EQ(q->duration(), T);
      expectValid(*q, k, "case " + std::to_string(c) + " stretched");
    } else {
      ASSERT_EQ(q.error().kind, ErrorKind::Limit);
      ASSERT_NE(q.error().message.find("blocked"), std::string::npos) << q.error().message;
      ++blocked;
    }
  }
  // The distribution exercises every outcome.
  EXPECT_GT(planned, n * 8 / 10);
  EXPECT_GT(refused, 0);
  EXPECT_GT(stretched, planned * 9 / 10);
  EXPECT_GT(blocked, 0);
}

TEST(JerkProfile, NoShorterDurationAndEveryIntervalStartIsFeasible) {
  // A search over durations (400 below the minimum, and each feasible interval's start) with
  // the fixed-duration solver, on a subset of the random problems.
  std::mt19937_64 rng(17);
  const int n = generalCaseCount() / 500;
  for (int c = 0; c < n; ++c) {
    const Case k = randomCase(rng, c);
    FeasibleDurations starts;
    auto p = JerkProfile::minimumTime(k.start, k.target, k.limits, &starts);
    if (!p) continue;
    const double T = p->duration();
    ASSERT_GE(starts.count, 1);
    ASSERT_EQ(starts.start[0], T);
    for (int i = 1; i < 400; ++i) {
      auto shorter = JerkProfile::withDuration(k.start, k.target, T * i / 400, k.limits);
      ASSERT_FALSE(shorter) << "case " << c << ": " << T * i / 400 << " s < minimum " << T;
    }
    for (int s = 0; s < starts.count; ++s) {
      const double t = starts.start[static_cast<size_t>(s)];
      ASSERT_TRUE(JerkProfile::withDuration(k.start, k.target, t, k.limits)) << "case " << c;
      if (s > 0) {
        ASSERT_GT(t, starts.start[static_cast<size_t>(s - 1)]);
      }
    }
    // From the last start on, every duration is feasible.
    const double last = starts.start[static_cast<size_t>(starts.count - 1)];
    for (double f : {1.001, 1.1, 1.5, 3.0}) {
      auto q = JerkProfile::withDuration(k.start, k.target, last * f, k.limits);
      ASSERT_TRUE(q) << "case " << c << " at " << last * f << ": " << q.error().message;
    }
  }
}

/// The same profile, bit for bit: every phase's duration and jerk.
void expectIdentical(const Result<JerkProfile>& a, const Result<JerkProfile>& b,
                     const std::string& what) {
  ASSERT_EQ(bool(a), bool(b)) << what;
  if (!a) {
    EXPECT_EQ(a.error().message, b.error().message) << what;
    return;
  }
  ASSERT_EQ(a->duration(), b->duration()) << what;
  ASSERT_EQ(a->phaseCount(), b->phaseCount()) << what;
  for (int k = 0; k < a->phaseCount(); ++k) {
    ASSERT_EQ(a->phaseDuration(k), b->phaseDuration(k)) << what << " phase " << k;
    ASSERT_EQ(a->phaseJerk(k), b->phaseJerk(k)) << what << " phase " << k;
  }
  ASSERT_EQ(a->peakVelocity(), b->peakVelocity()) << what;
}

TEST(JerkProfile, WithDurationFromTheMinimumTimesScanIsTheSameProfile) {
  // minimumTime's scan (JerkScan) spares withDuration the shapes on its grid: the same
  // profiles, bit for bit, at the minimum time, inside blocked intervals and beyond; a scan of
  // another problem is ignored.
  std::mt19937_64 rng(29);
  const int n = generalCaseCount() / 10;
  JerkScan other;
  int stretched = 0;
  for (int c = 0; c < n; ++c) {
    const Case k = randomCase(rng, c);
    JerkScan scan;
    FeasibleDurations starts;
    auto p = JerkProfile::minimumTime(k.start, k.target, k.limits, &starts, &scan);
    if (!p) continue;
    const bool rest = k.start.velocity == 0 && k.start.acceleration == 0 &&
                      k.target.velocity == 0 && k.target.acceleration == 0;
    ASSERT_EQ(scan.count > 0, !rest) << "case " << c;  // rest to rest: the closed form
    const double T = p->duration();
    for (double t : {T, T * 1.0001, T * 1.01, T * 1.3, T * 2.5,
                     starts.start[static_cast<size_t>(starts.count - 1)]}) {
      const std::string what = "case " + std::to_string(c) + " at " + std::to_string(t);
      const auto plain = JerkProfile::withDuration(k.start, k.target, t, k.limits);
      expectIdentical(plain, JerkProfile::withDuration(k.start, k.target, t, k.limits, &scan),
                      what);
      expectIdentical(plain, JerkProfile::withDuration(k.start, k.target, t, k.limits, &other),
                      what + " (another problem's scan)");
      stretched += plain ? 1 : 0;
    }
    if (scan.count > 0) other = scan;
  }
  EXPECT_GT(stretched, n);
}

TEST(JerkProfile, RestToRestEqualsTheDoubleS) {
  std::mt19937_64 rng(19);
  std::uniform_real_distribution<double> u(-3, 3), m(0, 1);
  const int n = generalCaseCount() / 10;
  for (int c = 0; c < n; ++c) {
    const ProfileLimits l{0.2 + 3 * m(rng), 0.5 + 10 * m(rng), 1 + 100 * m(rng)};
    const KinematicState a{u(rng), 0, 0}, b{u(rng), 0, 0};
    const auto s = SCurveProfile::minimumTime(a.position, b.position, l);
    const auto j = JerkProfile::minimumTime(a, b, l);
    ASSERT_TRUE(s && j);
    ASSERT_EQ(j->duration(), s->duration());  // the closed form, bit for bit
    for (double f : {0.1, 0.35, 0.5, 0.8})
      ASSERT_NEAR(j->at(f * s->duration()).position, s->at(f * s->duration()).position, 1e-12);
    // The general search agrees: the minimum is feasible, anything shorter is not, and a
    // start moving at a denormal speed (the general path) takes the same time.
    ASSERT_TRUE(JerkProfile::withDuration(a, b, s->duration(), l));
    ASSERT_FALSE(JerkProfile::withDuration(a, b, s->duration() * (1 - 1e-7), l));
    const auto g = JerkProfile::minimumTime({a.position, 1e-300, 0}, b, l);
    ASSERT_TRUE(g);
    ASSERT_NEAR(g->duration(), s->duration(), 1e-11 * s->duration()) << "case " << c;
  }
}

/// Integrates jerk j for t (< 0: backwards) from (p, v, a), tracking the largest |v| (also
/// where a crosses 0).
void ramp(KinematicState& s, double j, double t, double& vmax) {
  if (j != 0) {
    const double tz = -s.acceleration / j;
    if ((tz > 0 && tz < t) || (tz < 0 && tz > t))
      vmax = std::max(vmax, std::abs(s.velocity + s.acceleration * tz / 2));
  }
  s.position += t * (s.velocity + t * (s.acceleration / 2 + t * j / 6));
  s.velocity += t * (s.acceleration + t * j / 2);
  s.acceleration += t * j;
  vmax = std::max(vmax, std::abs(s.velocity));
}

TEST(JerkProfile, BangBangProfilesTakeTheirAnalyticMinimumTime) {
  // Jerk sigma J, -sigma J, sigma J for t1, t2, t3 from rest to a random moving state (or,
  // backwards, from a random moving state to rest), the velocity and acceleration limits out
  // of reach. The triple integrator is a normal linear system: from an equilibrium its
  // reachable sets grow strictly, so an extremal of the maximum principle is the unique
  // time-optimal control (Hermes & LaSalle), and any two switches are the roots of a quadratic
  // switching function: t1 + t2 + t3 is the analytic minimum. (From a moving state to a moving
  // state an extremal need not be optimal.) Includes the shapes whose acceleration keeps one
  // sign, which the peak-velocity shape alone misses.
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> u(-1, 1), m(0, 1);
  const int n = generalCaseCount() / 5;
  for (int c = 0; c < n; ++c) {
    const double J = 1 + 100 * m(rng), sigma = c % 2 == 0 ? 1.0 : -1.0;
    // Arcs of 0 or at least 10 ms. Where an arc (nearly) vanishes the duration varies as the
    // square root of the distance equation's residual (resolved to about 1e-16 of the move):
    // hence 1e-7 of the duration, far below the misses this test is for (percents).
    const double t[3] = {c % 5 == 0 ? 0.0 : 0.01 + 0.49 * m(rng), 0.01 + 0.49 * m(rng),
                         c % 7 == 0 ? 0.0 : 0.01 + 0.49 * m(rng)};
    const bool backwards = c % 3 == 0;
    const KinematicState rest{2 * u(rng), 0, 0};
    KinematicState s = rest;
    double vmax = 0, amax = 0;
    for (int k = 0; k < 3; ++k) {  // backwards: the arcs in reverse order, time reversed
      const int arc = backwards ? 2 - k : k;
      ramp(s, (arc == 1 ? -sigma : sigma) * J, backwards ? -t[arc] : t[arc], vmax);
      amax = std::max(amax, std::abs(s.acceleration));
    }
    const KinematicState start = backwards ? s : rest, target = backwards ? rest : s;
    // Limits strictly above every value the profile and the start's and target's forced
    // velocities (acceleration brought to zero at full jerk) reach.
    const double settle =
        start.velocity + start.acceleration * std::abs(start.acceleration) / (2 * J);
    const double arrive =
        target.velocity - target.acceleration * std::abs(target.acceleration) / (2 * J);
    const ProfileLimits l{1.1 * std::max({vmax, std::abs(settle), std::abs(arrive)}) + 0.1,
                          1.1 * amax + 0.1, J};
    const double T = t[0] + t[1] + t[2];
    auto p = JerkProfile::minimumTime(start, target, l);
    ASSERT_TRUE(p) << "case " << c << ": " << p.error().message;
    ASSERT_NEAR(p->duration(), T, 1e-7 * (1 + T))
        << "case " << c << " sigma " << sigma << " t " << t[0] << " " << t[1] << " " << t[2];
    expectValid(*p, {start, target, l}, "case " + std::to_string(c));
  }
}

TEST(JerkProfile, AnalyticOptima) {
  const ProfileLimits l{2, 5, 40};
  // Cruising at the velocity limit to a target that cruises too: pure cruise.
  auto cruise = JerkProfile::minimumTime({0, 2, 0}, {3, 2, 0}, l);
  ASSERT_TRUE(cruise);
  EXPECT_NEAR(cruise->duration(), 1.5, 1e-12);
  // One jerk phase: from rest with jerk J for tau arrives at (J tau^3/6, J tau^2/2, J tau).
  const double tau = 0.1, J = 40;
  auto ramp =
      JerkProfile::minimumTime({0, 0, 0}, {J * tau * tau * tau / 6, J * tau * tau / 2, J * tau}, l);
  ASSERT_TRUE(ramp);
  EXPECT_NEAR(ramp->duration(), tau, 1e-12);
  // The shortest stop from v0 (v0 <= A^2 / J): 2 sqrt(v0 / J), covering v0 sqrt(v0 / J).
  const double v0 = 0.5;
  auto stop = JerkProfile::minimumTime({1, v0, 0}, {1 + v0 * std::sqrt(v0 / J), 0, 0}, l);
  ASSERT_TRUE(stop);
  EXPECT_NEAR(stop->duration(), 2 * std::sqrt(v0 / J), 1e-12);
  // A target behind a fast start: stop, come back.
  auto back = JerkProfile::minimumTime({0, 2, 0}, {0, 0, 0}, l);
  ASSERT_TRUE(back);
  EXPECT_LT(back->peakVelocity(), 0);
  EXPECT_GT(back->positionRange().second, 0.5);  // it overshoots first
}

TEST(JerkProfile, StatesThatCannotKeepTheLimitsAreRefused) {
  const ProfileLimits l{1, 2, 4};
  auto over_v = JerkProfile::minimumTime({0, 1.5, 0}, {1, 0, 0}, l);
  ASSERT_FALSE(over_v);
  EXPECT_NE(over_v.error().message.find("start velocity 1.5"), std::string::npos);
  auto over_a = JerkProfile::minimumTime({0, 0, 0}, {1, 0, -3}, l);
  ASSERT_FALSE(over_a);
  EXPECT_NE(over_a.error().message.find("target acceleration -3"), std::string::npos);
  // v 0.9 still accelerating at 2: the velocity reaches 0.9 + 2^2 / 8 = 1.4 > 1.
  auto overshoot = JerkProfile::minimumTime({0, 0.9, 2}, {1, 0, 0}, l);
  ASSERT_FALSE(overshoot);
  EXPECT_EQ(overshoot.error().kind, ErrorKind::Limit);
  EXPECT_NE(overshoot.error().message.find("reaches 1.4"), std::string::npos);
  EXPECT_FALSE(JerkProfile::minimumTime({0, 0, 0}, {1, 0, 0}, {1, 2, 0}));
  EXPECT_FALSE(JerkProfile::minimumTime({std::nan(""), 0, 0}, {1, 0, 0}, l));
  auto shorter = JerkProfile::withDuration({0, 0.5, 0}, {1, 0, 0}, 0.1, l);
  ASSERT_FALSE(shorter);
  EXPECT_NE(shorter.error().message.find("shorter than the minimum"), std::string::npos);
}

TEST(JerkProfile, RootAtTheKinkOfASingleRampChange) {
  // Case 4314884 of the deep random run: the arrival change (vp, 0) -> (v1, a1) is a single
  // ramp at the root within an ulp of vp, where its distance varies as the square root of
  // vp's distance from the kink: the bracket closed on that kink and the end missed the
  // target by 1.5e-9. Now the kink's root is polished in the overshoot of the ramp, and the
  // regular root just after it (7e-10 s later) is found too.
  const Case k{{-0x1.f5611c48f3bdap-1, 0, 0},
               {0x1.3b1f3f988885p-3, 0x1.17a06c309090dp+1, -0x1.bb82832d18e9cp-1},
               {0x1.5de9cc940e66fp+1, 0x1.2d18f72da5468p+1, 0x1.4544ed955120ep+5}};
  auto p = JerkProfile::minimumTime(k.start, k.target, k.limits);
  ASSERT_TRUE(p);
  expectValid(*p, k, "kink");
  EXPECT_NEAR(p->at(std::nextafter(p->duration(), 0.0)).position, k.target.position, 1e-13);
  for (double f : {1.01, 2.5}) {
    auto q = JerkProfile::withDuration(k.start, k.target, p->duration() * f, k.limits);
    ASSERT_TRUE(q);
    expectValid(*q, k, "kink stretched");
  }
}

TEST(JerkProfile, ATinyMoveIsTimedToItsOwnScale) {
  // Case 82221 of the deep rest-to-rest run: a move of 1.1 um, from a start moving at 1e-300
  // (the general path). Its roots were resolved to 1e-15 u, not to 1e-15 of the move, so the
  // time was 1.2e-12 s (1.2e-10 of itself) short of the double S.
  const ProfileLimits l{0x1.f0c2b68b8489dp-2, 0x1.f83dc018fdb24p+2, 0x1.074a58999bdefp+6};
  const KinematicState a{-0x1.df9d60ded57a4p-1, 0, 0}, b{-0x1.df9da91f1424p-1, 0, 0};
  const auto s = SCurveProfile::minimumTime(a.position, b.position, l);
  ASSERT_TRUE(s);
  const auto g = JerkProfile::minimumTime({a.position, 1e-300, 0}, b, l);
  ASSERT_TRUE(g);
  EXPECT_NEAR(g->duration(), s->duration(), 1e-11 * s->duration());
  expectValid(*g, {{a.position, 1e-300, 0}, b, l}, "tiny");
}

}  // namespace
}  // namespace pickplace
