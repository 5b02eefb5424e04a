// Time-optimal path parameterisation (TOPP-RA) and its 2-variable linear program.
#include "pickplace/motion/path_parameterization.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "test_helpers.hpp"

namespace pickplace {
namespace {

// --- the linear program against vertex enumeration -----------------------------------------

/// min and max x over the vertices of the polygon (every pair of boundary lines that meet, kept
/// where all half-planes hold): the brute-force reference of xRangeOf on bounded polygons.
Interval bruteForceXRange(const std::vector<HalfPlane>& planes) {
  Interval x{INFINITY, -INFINITY};
  for (size_t i = 0; i < planes.size(); ++i)
    for (size_t j = i + 1; j < planes.size(); ++j) {
      const HalfPlane &p = planes[i], &q = planes[j];
      const double det = p.a * q.b - q.a * p.b;
      if (std::abs(det) < 1e-12) continue;
      const double u = (p.c * q.b - q.c * p.b) / det, xv = (p.a * q.c - q.a * p.c) / det;
      bool inside = true;
      for (const HalfPlane& h : planes)
        inside = inside && h.a * u + h.b * xv <= h.c + 1e-9 * (1 + std::abs(h.c));
      if (inside) x.lo = std::min(x.lo, xv), x.hi = std::max(x.hi, xv);
    }
  return x;
}

TEST(PathParameterization, LinearProgramMatchesVertexEnumeration) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> coef(-1, 1), rhs(-0.5, 1.5);
  int nonempty = 0, empty = 0;
  for (int c = 0; c < test::caseCount(20000); ++c) {
    // A box keeps the polygon bounded; random half-planes, some of them parallel to another one
    // (the same normal, another offset) or to a box side.
    std::vector<HalfPlane> planes = {{1, 0, 2}, {-1, 0, 2}, {0, 1, 3}, {0, -1, 1}};
    const int n = 1 + static_cast<int>(rng() % 12);
    for (int k = 0; k < n; ++k) {
      HalfPlane h{coef(rng), coef(rng), rhs(rng)};
      if (k % 4 == 3) h = {planes.back().a, planes.back().b, rhs(rng)};     // parallel
      if (k % 5 == 4) h = {-planes.back().a, -planes.back().b, coef(rng)};  // opposite
      if (k % 7 == 6) h = {0, coef(rng), rhs(rng)};                         // x only
      planes.push_back(h);
    }
    const Interval ref = bruteForceXRange(planes);
    const Interval got = xRangeOf(planes);
    if (ref.lo > ref.hi) {
      // Empty (or thinner than the enumeration's tolerance): ours empty too, or a sliver.
      EXPECT_TRUE(got.empty() || got.hi - got.lo < 1e-7) << "case " << c;
      ++empty;
      continue;
    }
    ++nonempty;
    ASSERT_FALSE(got.empty()) << "case " << c;
    EXPECT_NEAR(got.lo, ref.lo, 1e-7) << "case " << c;
    EXPECT_NEAR(got.hi, ref.hi, 1e-7) << "case " << c;
    // At both ends of the range a u exists.
    for (double x : {got.lo, got.hi}) {
      const Interval u = uRangeAt(planes, x);
      EXPECT_LE(u.lo, u.hi + 1e-9) << "case " << c;
    }
  }
  EXPECT_GT(nonempty, 100);
  EXPECT_GT(empty, 10);
}

TEST(PathParameterization, ParallelConstraintsAreExact) {
  // A band of u between two parallel lines, u + x in [1, 1] (a point set in u for every x):
  // x in [0, 2] from the box alone.
  const std::vector<HalfPlane> band = {{1, 1, 1}, {-1, -1, -1}, {0, 1, 2}, {0, -1, 0}};
  const Interval x = xRangeOf(band);
  EXPECT_EQ(x.lo, 0);
  EXPECT_EQ(x.hi, 2);
  const Interval u = uRangeAt(band, 0.5);
  EXPECT_EQ(u.lo, 0.5);
  EXPECT_EQ(u.hi, 0.5);
  // Parallel and apart: u + x <= 0 and u + x >= 1: empty for every x.
  const std::vector<HalfPlane> apart = {{1, 1, 0}, {-1, -1, -1}};
  EXPECT_TRUE(xRangeOf(apart).empty());
  // 0 u + 0 x <= -1: empty; <= 1: no bound.
  EXPECT_TRUE(xRangeOf(std::vector<HalfPlane>{{0, 0, -1}}).empty());
  const Interval free = xRangeOf(std::vector<HalfPlane>{{0, 0, 1}});
  EXPECT_EQ(free.lo, -INFINITY);
  EXPECT_EQ(free.hi, INFINITY);
}

// --- paths -----------------------------------------------------------------------------------

GridPath straightPath(const JointVector& q0, const JointVector& q1, int n) {
  GridPath p;
  for (int i = 0; i < n; ++i) {
    const double s = double(i) / (n - 1);
    p.s.push_back(s);
    p.q.push_back(q0 + s * (q1 - q0));
    p.dq.push_back(q1 - q0);
    p.ddq.push_back(JointVector::Zero());
  }
  return p;
}

/// The minimum time of a rest-to-rest LSPB (bang-bang when it never cruises) over distance 1.
double lspbTime(double v, double a) {
  return v * v >= a ? 2 * std::sqrt(1 / a) : 1 / v + v / a;
}

TEST(PathParameterization, StraightJointLineIsTheAnalyticMinimumTime) {
  JointVector q0, q1, v, a;
  q0 << 0.1, -0.5, 0.3, 1.0, -0.2, 0.0;
  q1 << 1.3, 0.2, -0.4, 1.5, 0.6, -2.0;
  v << 2.0, 2.0, 2.5, 3.0, 3.0, 4.0;
  a << 5.0, 4.0, 6.0, 8.0, 8.0, 10.0;
  for (double scale : {1.0, 0.1, 10.0}) {  // cruising, cruising a long time, bang-bang
    PathLimits L;
    L.max_velocity = v * std::sqrt(scale);
    L.max_acceleration = a;
    const GridPath path = straightPath(q0, q1, 1001);
    auto timing = parameterizePath(path, L);
    ASSERT_TRUE(timing) << timing.error().message;
    double v_s = INFINITY, a_s = INFINITY;
    int v_joint = 0;
    for (int j = 0; j < kDof; ++j) {
      const double d = std::abs(q1[j] - q0[j]);
      if (L.max_velocity[j] / d < v_s) v_s = L.max_velocity[j] / d, v_joint = j;
      a_s = std::min(a_s, L.max_acceleration[j] / d);
    }
    const double T = lspbTime(v_s, a_s);
    EXPECT_NEAR(timing->duration(), T, 1e-3 * T) << "scale " << scale;
    EXPECT_GE(timing->duration(), T * (1 - 1e-12)) << "never faster than the optimum";
    // Cruising: the mid point is bound by the slowest joint's velocity.
    const PathBinding mid = timing->bindings()[500];
    if (v_s * v_s < a_s) {
      EXPECT_EQ(mid.kind, PathBinding::Kind::JointVelocity) << mid.label();
      EXPECT_EQ(mid.joint, v_joint);
      EXPECT_EQ(mid.label(), "joint " + std::to_string(v_joint + 1) + " velocity");
    } else {
      EXPECT_EQ(mid.kind, PathBinding::Kind::JointAcceleration) << mid.label();
    }
    // The sampler: on the line, at rest at both ends, the end reached.
    for (double t = 0; t <= timing->duration(); t += timing->duration() / 97) {
      const JointState s = timing->at(t);
      const double sigma = timing->pathAt(t).position;
      EXPECT_LT((s.q - (q0 + sigma * (q1 - q0))).norm(), 1e-12) << t;
      for (int j = 0; j < kDof; ++j) {
        EXPECT_LE(std::abs(s.qd[j]), L.max_velocity[j] * (1 + 1e-9)) << t;
        EXPECT_LE(std::abs(s.qdd[j]), L.max_acceleration[j] * (1 + 1e-9)) << t;
      }
    }
    EXPECT_LT((timing->at(timing->duration()).q - q1).norm(), 1e-15);
    EXPECT_EQ(timing->at(timing->duration()).qd.norm(), 0);
  }
}

/// Each joint a sum of three sines of s in [0, 1], with its exact derivatives.
GridPath randomPath(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> amp(-0.8, 0.8), freq(0.5, 6), phase(0, 6.28);
  double A[kDof][3], w[kDof][3], f[kDof][3];
  for (int j = 0; j < kDof; ++j)
    for (int m = 0; m < 3; ++m) A[j][m] = amp(rng), w[j][m] = freq(rng), f[j][m] = phase(rng);
  // A random, uneven grid.
  std::uniform_real_distribution<double> gap(0.2, 1.0);
  std::vector<double> s = {0};
  for (int i = 1; i < n; ++i) s.push_back(s.back() + gap(rng));
  GridPath p;
  for (double& si : s) si /= s.back();
  for (double si : s) {
    JointVector q, dq, ddq;
    for (int j = 0; j < kDof; ++j) {
      q[j] = dq[j] = ddq[j] = 0;
      for (int m = 0; m < 3; ++m) {
        const double arg = w[j][m] * si + f[j][m];
        q[j] += A[j][m] * std::sin(arg);
        dq[j] += A[j][m] * w[j][m] * std::cos(arg);
        ddq[j] -= A[j][m] * w[j][m] * w[j][m] * std::sin(arg);
      }
    }
    p.s.push_back(si);
    p.q.push_back(q);
    p.dq.push_back(dq);
    p.ddq.push_back(ddq);
  }
  return p;
}

/// The largest ratio to its limit of any joint velocity at the grid points, and of any joint
/// acceleration at both ends of every interval (under that interval's sddot).
double worstRatio(const GridPath& p, const PathLimits& L, const std::vector<double>& x,
                  const std::vector<double>& u) {
  double worst = 0;
  for (size_t i = 0; i < p.s.size(); ++i)
    for (int j = 0; j < kDof; ++j)
      worst = std::max(worst, std::abs(p.dq[i][j]) * std::sqrt(x[i]) / L.max_velocity[j]);
  for (size_t i = 0; i + 1 < p.s.size(); ++i)
    for (size_t e : {i, i + 1})
      for (int j = 0; j < kDof; ++j)
        worst = std::max(worst,
                         std::abs(p.dq[e][j] * u[i] + p.ddq[e][j] * x[e]) / L.max_acceleration[j]);
  return worst;
}

/// The time of x (sdot^2 at the grid points) under piecewise constant sddot.
double timeOf(const GridPath& p, const std::vector<double>& x) {
  double t = 0;
  for (size_t i = 0; i + 1 < p.s.size(); ++i)
    t += 2 * (p.s[i + 1] - p.s[i]) / (std::sqrt(x[i]) + std::sqrt(x[i + 1]));
  return t;
}

TEST(PathParameterization, RandomPathsHoldTheLimitsAndBeatAUniformLaw) {
  std::mt19937_64 rng(2018);
  std::uniform_real_distribution<double> vel(0.5, 3), acc(1, 10);
  for (int c = 0; c < test::caseCount(2000); ++c) {
    const int n = 20 + static_cast<int>(rng() % 400);
    const GridPath path = randomPath(rng, n);
    PathLimits L;
    for (int j = 0; j < kDof; ++j) L.max_velocity[j] = vel(rng), L.max_acceleration[j] = acc(rng);
    const std::string where = "case " + std::to_string(c);
    auto timing = parameterizePath(path, L);
    ASSERT_TRUE(timing) << where << ": " << timing.error().message;
    std::vector<double> x;
    for (double r : timing->rates()) x.push_back(r * r);
    EXPECT_LE(worstRatio(path, L, x, timing->accelerations()), 1 + 1e-9) << where;
    // The end state: at rest at s_N, the last time the duration.
    EXPECT_EQ(timing->rates().front(), 0) << where;
    EXPECT_EQ(timing->rates().back(), 0) << where;
    EXPECT_EQ(timing->pathAt(timing->duration()).position, path.s.back()) << where;
    EXPECT_EQ(timing->times().back(), timing->duration());
    for (size_t i = 0; i + 1 < path.s.size(); ++i) {  // x_{i+1} = x_i + 2 D u_i
      const double D = path.s[i + 1] - path.s[i];
      EXPECT_NEAR(x[i + 1], x[i] + 2 * D * timing->accelerations()[i], 1e-9 * (1 + x[i]))
          << where << " interval " << i;
    }
    // A simple feasible alternative: an LSPB in s at a uniform speed V and acceleration A that
    // every joint allows everywhere (half its acceleration to sddot, half to the sdot^2 term).
    double V = INFINITY, A = INFINITY;
    for (int j = 0; j < kDof; ++j) {
      double d1 = 0, d2 = 0;
      for (size_t i = 0; i < path.s.size(); ++i)
        d1 = std::max(d1, std::abs(path.dq[i][j])), d2 = std::max(d2, std::abs(path.ddq[i][j]));
      V = std::min({V, L.max_velocity[j] / d1, std::sqrt(0.5 * L.max_acceleration[j] / d2)});
      A = std::min(A, 0.5 * L.max_acceleration[j] / d1);
    }
    std::vector<double> alt;
    for (double s : path.s) alt.push_back(std::min({V * V, 2 * A * s, 2 * A * (1 - s)}));
    alt.back() = 0;
    std::vector<double> alt_u;
    for (size_t i = 0; i + 1 < path.s.size(); ++i)
      alt_u.push_back((alt[i + 1] - alt[i]) / (2 * (path.s[i + 1] - path.s[i])));
    ASSERT_LE(worstRatio(path, L, alt, alt_u), 1 + 1e-9) << where << ": the alternative";
    EXPECT_LE(timing->duration(), timeOf(path, alt) * (1 + 1e-9)) << where;
    // The grid times are those of x.
    EXPECT_NEAR(timing->duration(), timeOf(path, x), 1e-9 * timing->duration()) << where;
  }
}

TEST(PathParameterization, PathLimitsCapAndBoundaryRates) {
  JointVector q0 = JointVector::Zero(), q1 = JointVector::Constant(0.1);
  const GridPath path = straightPath(q0, q1, 501);
  PathLimits L;
  L.max_velocity = JointVector::Constant(100);
  L.max_acceleration = JointVector::Constant(100);
  L.max_path_velocity = 0.5;  // 2 s of cruise, 0.25 s to reach it at 2 /s^2
  L.max_path_acceleration = 2;
  auto t = parameterizePath(path, L);
  ASSERT_TRUE(t) << t.error().message;
  EXPECT_NEAR(t->duration(), lspbTime(0.5, 2), 1e-3 * lspbTime(0.5, 2));
  EXPECT_EQ(t->bindings()[250].label(), "path velocity");
  EXPECT_EQ(t->bindings()[10].label(), "path acceleration");
  const auto spans = t->bindingSpans();
  ASSERT_GE(spans.size(), 3u);
  EXPECT_EQ(spans.front().s_from, 0);
  EXPECT_EQ(spans.back().s_to, 1);
  // A cap on sdot^2 in the middle third: slower, held there.
  L.max_x.assign(501, INFINITY);
  for (int i = 167; i <= 333; ++i) L.max_x[static_cast<size_t>(i)] = 0.01;
  auto capped = parameterizePath(path, L);
  ASSERT_TRUE(capped);
  EXPECT_GT(capped->duration(), t->duration());
  EXPECT_LE(capped->rates()[250], 0.1 * (1 + 1e-12));
  EXPECT_EQ(capped->bindings()[250].label(), "speed cap");
  // Moving at both ends: from 0.3 to 0.4 (s-units/s).
  L.max_x.clear();
  L.start_rate = 0.3;
  L.end_rate = 0.4;
  auto moving = parameterizePath(path, L);
  ASSERT_TRUE(moving) << moving.error().message;
  EXPECT_DOUBLE_EQ(moving->rates().front(), 0.3);
  EXPECT_DOUBLE_EQ(moving->rates().back(), 0.4);
  EXPECT_LT(moving->duration(), t->duration());
  // An end rate over the path speed limit, a start too fast to stop: refused as limits.
  L.end_rate = 0.6;
  auto over = parameterizePath(path, L);
  ASSERT_FALSE(over);
  EXPECT_EQ(over.error().kind, ErrorKind::Limit);
  L.end_rate = 0;
  L.start_rate = 0.5;
  L.max_path_acceleration = 0.1;  // stopping from 0.5 needs 1.25 > 1 of path
  auto cannot_stop = parameterizePath(path, L);
  ASSERT_FALSE(cannot_stop);
  EXPECT_NE(cannot_stop.error().message.find("start rate"), std::string::npos)
      << cannot_stop.error().message;
}

TEST(PathParameterization, BadInputIsRefused) {
  const GridPath ok = straightPath(JointVector::Zero(), JointVector::Constant(1), 10);
  PathLimits L;
  L.max_velocity = JointVector::Constant(1);
  L.max_acceleration = JointVector::Constant(1);
  ASSERT_TRUE(parameterizePath(ok, L));
  GridPath bad = ok;
  bad.s[4] = bad.s[3];
  EXPECT_EQ(parameterizePath(bad, L).error().kind, ErrorKind::BadInput);
  bad = ok;
  bad.dq.pop_back();
  EXPECT_FALSE(parameterizePath(bad, L));
  bad = ok;
  bad.ddq[2][1] = NAN;
  EXPECT_FALSE(parameterizePath(bad, L));
  bad = straightPath(JointVector::Zero(), JointVector::Constant(1), 1);
  EXPECT_FALSE(parameterizePath(bad, L));
  PathLimits bad_limits = L;
  bad_limits.max_acceleration[3] = 0;
  EXPECT_NE(parameterizePath(ok, bad_limits).error().message.find("joint 4"), std::string::npos);
  bad_limits = L;
  bad_limits.max_x = {1, 2};
  EXPECT_FALSE(parameterizePath(ok, bad_limits));
  bad_limits = L;
  bad_limits.start_rate = -1;
  EXPECT_FALSE(parameterizePath(ok, bad_limits));
  // No limit at all bounds the acceleration: refused, not infinite.
  EXPECT_FALSE(parameterizePath(ok, PathLimits{}));
}

}  // namespace
}  // namespace pickplace
