// 1-D profiles: against the Robotics Toolbox formulas, and seeded property tests.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "pickplace/motion/profiles.hpp"
#include "test_helpers.hpp"

namespace pickplace {
namespace {

// --- Robotics Toolbox formulas, written out independently of the library ----------------------

// jtraj (quintic with zero boundary accelerations) at time t of a move of duration T.
ProfileState rtbJtraj(double q0, double q1, double T, double qd0, double qd1, double t) {
  const double A = 6 * (q1 - q0) - 3 * (qd1 + qd0) * T;
  const double B = -15 * (q1 - q0) + (8 * qd0 + 7 * qd1) * T;
  const double C = 10 * (q1 - q0) - (6 * qd0 + 4 * qd1) * T;
  const double E = qd0 * T, F = q0;
  const double s = t / T;
  ProfileState r;
  r.position = A * std::pow(s, 5) + B * std::pow(s, 4) + C * std::pow(s, 3) + E * s + F;
  r.velocity = (5 * A * std::pow(s, 4) + 4 * B * std::pow(s, 3) + 3 * C * s * s + E) / T;
  r.acceleration = (20 * A * std::pow(s, 3) + 12 * B * s * s + 6 * C * s) / (T * T);
  return r;
}

// trapezoidal(q0, qf, t, V): blend tb = (q0 - qf + V tf) / V, acceleration a = V / tb.
ProfileState rtbTrapezoidal(double q0, double qf, double tf, double V, double t) {
  const double tb = (q0 - qf + V * tf) / V, a = V / tb;
  ProfileState r;
  if (t <= tb) {
    r = {q0 + a / 2 * t * t, a * t, a, 0};
  } else if (t <= tf - tb) {
    r = {(qf + q0 - V * tf) / 2 + V * t, V, 0, 0};
  } else {
    r = {qf - a / 2 * tf * tf + a * tf * t - a / 2 * t * t, a * tf - a * t, -a, 0};
  }
  return r;
}

TEST(Profiles, QuinticMatchesToolboxJtraj) {
  for (const auto& [v0, v1] : {std::pair{0.0, 0.0}, std::pair{0.3, -0.2}, std::pair{-1.0, 0.5}}) {
    const double q0 = 0.3, q1 = -1.2, T = 2.0;
    auto p = QuinticProfile::create(q0, q1, T, v0, v1);
    ASSERT_TRUE(p);
    for (int k = 0; k <= 50; ++k) {  // the toolbox's grid: linspace(0, T, 51)
      const double t = T * k / 50.0;
      const ProfileState a = p->at(t), b = rtbJtraj(q0, q1, T, v0, v1, t);
      EXPECT_NEAR(a.position, b.position, 1e-12) << "t=" << t;
      EXPECT_NEAR(a.velocity, b.velocity, 1e-12) << "t=" << t;
      EXPECT_NEAR(a.acceleration, b.acceleration, 1e-11) << "t=" << t;
    }
    EXPECT_EQ(p->at(0).position, q0);
    EXPECT_EQ(p->at(T).position, q1);
    EXPECT_NEAR(p->at(0).velocity, v0, 1e-15);
    EXPECT_NEAR(p->at(T).velocity, v1, 1e-12);
  }
}

TEST(Profiles, LspbWithBlendMatchesToolboxTrapezoidal) {
  const double q0 = 0.1, q1 = 1.7, T = 3.0;
  for (double frac : {0.1, 0.2, 0.35, 0.5}) {
    const double tb = frac * T;
    auto p = LspbProfile::withBlend(q0, q1, T, tb);
    ASSERT_TRUE(p) << p.error().message;
    const double V = (q1 - q0) / (T - tb);  // the velocity that gives this blend
    for (int k = 0; k <= 60; ++k) {
      const double t = T * k / 60.0;
      const ProfileState a = p->at(t), b = rtbTrapezoidal(q0, q1, T, V, t);
      EXPECT_NEAR(a.position, b.position, 1e-12) << "t=" << t << " tb=" << tb;
      EXPECT_NEAR(a.velocity, b.velocity, 1e-12) << "t=" << t << " tb=" << tb;
    }
  }
}

TEST(Profiles, LspbRefusesBlendsThatCannotWork) {
  auto overlap = LspbProfile::withBlend(0, 1, 1.0, 0.6);
  ASSERT_FALSE(overlap);
  EXPECT_NE(overlap.error().message.find("more than half the duration"), std::string::npos);
  EXPECT_FALSE(LspbProfile::withBlend(0, 1, 1.0, 0.0));
  EXPECT_FALSE(LspbProfile::withBlend(0, 1, 1.0, -0.1));
  EXPECT_FALSE(LspbProfile::withBlend(0, 1, -1.0, 0.2));
  EXPECT_FALSE(LspbProfile::withBlend(0, std::nan(""), 1.0, 0.2));
  EXPECT_TRUE(LspbProfile::withBlend(0, 1, 1.0, 0.5));  // triangular
}

TEST(Profiles, CubicMatchesClosedForm) {
  const double q0 = -0.4, q1 = 0.9, T = 1.5, v0 = 0.2, v1 = -0.3;
  auto p = CubicProfile::create(q0, q1, T, v0, v1);
  ASSERT_TRUE(p);
  // q(t) = q0 + v0 t + (3 (q1 - q0) / T^2 - (2 v0 + v1) / T) t^2
  //          + (-2 (q1 - q0) / T^3 + (v0 + v1) / T^2) t^3
  const double a2 = 3 * (q1 - q0) / (T * T) - (2 * v0 + v1) / T;
  const double a3 = -2 * (q1 - q0) / (T * T * T) + (v0 + v1) / (T * T);
  for (int k = 0; k <= 30; ++k) {
    const double t = T * k / 30.0;
    const ProfileState s = p->at(t);
    EXPECT_NEAR(s.position, q0 + v0 * t + a2 * t * t + a3 * t * t * t, 1e-13);
    EXPECT_NEAR(s.velocity, v0 + 2 * a2 * t + 3 * a3 * t * t, 1e-13);
    EXPECT_NEAR(s.acceleration, 2 * a2 + 6 * a3 * t, 1e-12);
    EXPECT_NEAR(s.jerk, 6 * a3, 1e-12);
  }
  EXPECT_EQ(p->at(T).position, q1);
  EXPECT_NEAR(p->at(T).velocity, v1, 1e-13);
}

TEST(Profiles, HoldOutsideTheDuration) {
  auto s = SCurveProfile::minimumTime(1, -2, {1, 2, 10});
  ASSERT_TRUE(s);
  for (const Profile& p : {Profile(*s), Profile(*LspbProfile::minimumTime(1, -2, {1, 2, 10})),
                           Profile(*CubicProfile::create(1, -2, 3.0, 0.5, 0.5)),
                           Profile(*QuinticProfile::create(1, -2, 3.0))}) {
    const ProfileState before = p.at(-1), after = p.at(p.duration() + 1);
    EXPECT_EQ(before.position, 1);
    EXPECT_EQ(after.position, -2);
    EXPECT_EQ(before.velocity, 0);
    EXPECT_EQ(after.velocity, 0);
    EXPECT_EQ(after.acceleration, 0);
  }
}

TEST(Profiles, ScurveKnownCase) {
  // Biagiotti & Melchiorri, example 3.9 adapted to rest to rest: h = 10, v = 5, a = 10, j = 30.
  auto s = SCurveProfile::minimumTime(0, 10, {5, 10, 30});
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->jerkTime(), 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(s->accelerationTime(), 1.0 / 3.0 + 0.5, 1e-12);
  EXPECT_NEAR(s->peakVelocity(), 5, 1e-12);
  EXPECT_NEAR(s->duration(), 10.0 / 5.0 + 1.0 / 3.0 + 0.5, 1e-12);
  EXPECT_EQ(s->at(s->duration()).position, 10);
}

TEST(Profiles, ScurveWithDurationStretchesAndRefusesShorter) {
  const ProfileLimits l{2, 4, 20};
  auto fast = SCurveProfile::minimumTime(0, 3, l);
  ASSERT_TRUE(fast);
  EXPECT_FALSE(SCurveProfile::withDuration(0, 3, 0.9 * fast->duration(), l));
  auto slow = SCurveProfile::withDuration(0, 3, 2 * fast->duration(), l);
  ASSERT_TRUE(slow);
  EXPECT_DOUBLE_EQ(slow->duration(), 2 * fast->duration());
  EXPECT_NEAR(slow->peakVelocity(), fast->peakVelocity() / 2, 1e-12);
  EXPECT_NEAR(slow->at(slow->duration() / 2).position, 1.5, 1e-12);
  EXPECT_EQ(slow->at(slow->duration()).position, 3);
}

TEST(Profiles, ParseNames) {
  EXPECT_EQ(*parseProfileType("scurve"), ProfileType::SCurve);
  EXPECT_EQ(*parseProfileType("trapezoid"), ProfileType::Lspb);
  EXPECT_FALSE(parseProfileType("linear"));
}

// --- property tests ------------------------------------------------------------------------------

struct RandomMove {
  double p0, p1;
  ProfileLimits limits;
};

RandomMove randomMove(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> pos(-4, 4), logu(-2, 1.5);
  RandomMove m;
  m.p0 = pos(rng);
  m.p1 = pos(rng);
  if (rng() % 50 == 0) m.p1 = m.p0 + 1e-9 * pos(rng);  // tiny moves
  m.limits.max_velocity = std::pow(10.0, logu(rng));
  m.limits.max_acceleration = std::pow(10.0, logu(rng) + 0.5);
  m.limits.max_jerk = std::pow(10.0, logu(rng) + 1.5);
  return m;
}

// Checks a profile along a fine grid: exact ends, limits, continuity (increments bounded by the
// next derivative's peak), derivative consistency.
void checkProfile(const Profile& p, const RandomMove& m, bool jerk_limited, bool accel_continuous,
                  const std::string& what) {
  const double T = p.duration();
  ASSERT_TRUE(std::isfinite(T) && T >= 0) << what;
  EXPECT_NEAR(p.at(0).position, m.p0, 1e-9) << what;
  EXPECT_NEAR(p.at(T).position, m.p1, 1e-9) << what;
  EXPECT_NEAR(p.at(0).velocity, 0, 1e-9 * m.limits.max_velocity) << what;
  EXPECT_NEAR(p.at(T).velocity, 0, 1e-9 * m.limits.max_velocity) << what;
  const ProfilePeaks pk = p.peaks();
  const double tol = 1 + 1e-9;
  EXPECT_LE(pk.velocity, m.limits.max_velocity * tol) << what;
  EXPECT_LE(pk.acceleration, m.limits.max_acceleration * tol) << what;
  if (jerk_limited) {
    EXPECT_LE(pk.jerk, m.limits.max_jerk * tol) << what;
  }
  if (T == 0) return;
  const int n = 400;
  const double dt = T / n;
  ProfileState prev = p.at(0);
  for (int k = 1; k <= n; ++k) {
    const double t = k * dt;
    const ProfileState s = p.at(t);
    ASSERT_TRUE(std::isfinite(s.position) && std::isfinite(s.velocity)) << what;
    EXPECT_LE(std::abs(s.velocity), m.limits.max_velocity * tol) << what << " t=" << t;
    EXPECT_LE(std::abs(s.acceleration), m.limits.max_acceleration * tol) << what << " t=" << t;
    if (jerk_limited) {
      EXPECT_LE(std::abs(s.jerk), m.limits.max_jerk * tol) << what;
    }
    // Continuity: |dp| <= vmax dt, |dv| <= amax dt, |da| <= jmax dt.
    const double scale = 1 + 1e-7;
    EXPECT_LE(std::abs(s.position - prev.position), pk.velocity * dt * scale + 1e-12) << what;
    EXPECT_LE(std::abs(s.velocity - prev.velocity), pk.acceleration * dt * scale + 1e-12)
        << what << " t=" << t;
    if (accel_continuous) {
      EXPECT_LE(std::abs(s.acceleration - prev.acceleration), pk.jerk * dt * scale + 1e-9)
          << what << " t=" << t;
    }
    // The position change agrees with the mean of the velocities (trapezoid rule, O(dt^3)).
    EXPECT_NEAR(s.position - prev.position, 0.5 * (s.velocity + prev.velocity) * dt,
                pk.acceleration * dt * dt + 1e-12)
        << what;
    prev = s;
  }
}

TEST(ProfileProperties, LspbMinimumTimeIsTheAnalyticOptimum) {
  std::mt19937_64 rng(41);
  const int n = test::caseCount(10000);
  for (int c = 0; c < n; ++c) {
    const RandomMove m = randomMove(rng);
    auto p = LspbProfile::minimumTime(m.p0, m.p1, m.limits);
    ASSERT_TRUE(p);
    const double h = std::abs(m.p1 - m.p0), v = m.limits.max_velocity,
                 a = m.limits.max_acceleration;
    const double optimum = h >= v * v / a ? h / v + v / a : 2 * std::sqrt(h / a);
    EXPECT_NEAR(p->duration(), optimum, 1e-12 * (1 + optimum));
    checkProfile(*p, m, false, false, "lspb case " + std::to_string(c));
    // Stretched to a longer duration: still exact and within the limits.
    if (p->duration() > 0) {
      const LspbProfile slow = p->timeScaled(p->duration() * 1.7);
      checkProfile(slow, m, false, false, "lspb stretched case " + std::to_string(c));
    }
  }
}

TEST(ProfileProperties, ScurveWithinLimitsAndNeverFasterThanTheTrapezoid) {
  std::mt19937_64 rng(42);
  const int n = test::caseCount(10000);
  for (int c = 0; c < n; ++c) {
    const RandomMove m = randomMove(rng);
    auto s = SCurveProfile::minimumTime(m.p0, m.p1, m.limits);
    auto l = LspbProfile::minimumTime(m.p0, m.p1, m.limits);
    ASSERT_TRUE(s && l);
    EXPECT_GE(s->duration(), l->duration() * (1 - 1e-12));
    checkProfile(*s, m, true, true, "scurve case " + std::to_string(c));
    // Time optimality: the jerk limit is always used; velocity or acceleration limit (or the
    // distance) bounds the rest.
    if (s->duration() > 0) {
      EXPECT_NEAR(s->jerk(), m.limits.max_jerk, 1e-9 * m.limits.max_jerk);
    }
    auto stretched = SCurveProfile::withDuration(m.p0, m.p1, s->duration() * 1.3 + 0.01, m.limits);
    ASSERT_TRUE(stretched);
    checkProfile(*stretched, m, true, true, "scurve stretched case " + std::to_string(c));
  }
}

TEST(ProfileProperties, MinimumTimeGrowsWithDistance) {
  std::mt19937_64 rng(43);
  const int n = test::caseCount(10000);
  for (int c = 0; c < n; ++c) {
    RandomMove m = randomMove(rng);
    const double h = std::abs(m.p1 - m.p0);
    const double longer = h * 1.01 + 1e-6;
    const double t1 = SCurveProfile::minimumTime(0, h, m.limits)->duration();
    const double t2 = SCurveProfile::minimumTime(0, longer, m.limits)->duration();
    EXPECT_GT(t2, t1);
    EXPECT_GT(LspbProfile::minimumTime(0, longer, m.limits)->duration(),
              LspbProfile::minimumTime(0, h, m.limits)->duration());
  }
}

TEST(ProfileProperties, PolynomialsMinimumTime) {
  std::mt19937_64 rng(44);
  std::uniform_real_distribution<double> frac(-0.9, 0.9);
  const int n = test::caseCount(10000);
  for (int c = 0; c < n; ++c) {
    const RandomMove m = randomMove(rng);
    auto cu = CubicProfile::minimumTime(m.p0, m.p1, m.limits);
    auto qu = QuinticProfile::minimumTime(m.p0, m.p1, m.limits);
    ASSERT_TRUE(cu && qu);
    checkProfile(*cu, m, false, false, "cubic case " + std::to_string(c));
    checkProfile(*qu, m, true, true, "quintic case " + std::to_string(c));
    // The optimum: one limit is active (within the tolerance), unless nothing moves.
    if (cu->duration() > 0) {
      const ProfilePeaks pk = cu->peaks();
      EXPECT_NEAR(std::max(pk.velocity / m.limits.max_velocity,
                           pk.acceleration / m.limits.max_acceleration),
                  1.0, 1e-9);
    }
    if (qu->duration() > 0) {
      const ProfilePeaks pk = qu->peaks();
      EXPECT_NEAR(
          std::max({pk.velocity / m.limits.max_velocity,
                    pk.acceleration / m.limits.max_acceleration, pk.jerk / m.limits.max_jerk}),
          1.0, 1e-9);
    }
    // With boundary velocities (only a subset: the search is slower).
    if (c % 10 == 0) {
      const double v0 = frac(rng) * m.limits.max_velocity, v1 = frac(rng) * m.limits.max_velocity;
      auto cv = CubicProfile::minimumTime(m.p0, m.p1, m.limits, v0, v1);
      ASSERT_TRUE(cv) << cv.error().message;
      const ProfilePeaks pk = cv->peaks();
      EXPECT_LE(pk.velocity, m.limits.max_velocity * (1 + 1e-9));
      EXPECT_LE(pk.acceleration, m.limits.max_acceleration * (1 + 1e-9));
      EXPECT_NEAR(cv->at(0).velocity, v0, 1e-12);
      EXPECT_NEAR(cv->at(cv->duration()).velocity, v1, 1e-9 * (1 + std::abs(v1)));
      EXPECT_NEAR(cv->at(cv->duration()).position, m.p1, 1e-12);
      // Slightly shorter is infeasible: it is the smallest feasible duration.
      auto shorter = CubicProfile::create(m.p0, m.p1, cv->duration() * (1 - 1e-6), v0, v1);
      const ProfilePeaks ps = shorter->peaks();
      EXPECT_TRUE(ps.velocity > m.limits.max_velocity ||
                  ps.acceleration > m.limits.max_acceleration);
    }
  }
}

}  // namespace
}  // namespace pickplace
