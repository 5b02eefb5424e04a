// Timing through waypoints (path_timing.hpp).
#include "pickplace/planning/path_timing.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace pickplace {
namespace {

struct ScaledLimits {
  JointVector v, a, j;
};

/// The shortest rest-to-rest time of one segment under the limits: a first guess.
double restToRestTime(const JointVector& delta, const ScaledLimits& lim) {
  double t = 0;
  for (int i = 0; i < kDof; ++i) {
    const double d = std::abs(delta[i]);
    if (d == 0) continue;
    t = std::max(
        {t, 1.875 * d / lim.v[i], std::sqrt(5.7735 * d / lim.a[i]), std::cbrt(60 * d / lim.j[i])});
  }
  return t;
}

/// Per joint at an inner waypoint: the smaller slope when both neighbours go the same way.
double passingVelocity(double slope_in, double slope_out) {
  if (slope_in * slope_out <= 0) return 0;
  return std::abs(slope_in) < std::abs(slope_out) ? slope_in : slope_out;
}

Result<JointMove> segmentMove(const JointVector& q0, const JointVector& q1, const JointVector& v0,
                              const JointVector& v1, double duration, bool cubic) {
  JointMove move;
  move.duration = duration;
  move.profile = cubic ? ProfileType::Cubic : ProfileType::Quintic;
  for (int i = 0; i < kDof; ++i) {
    const auto k = static_cast<size_t>(i);
    if (cubic) {
      PICKPLACE_TRY(move.joints[k], CubicProfile::create(q0[i], q1[i], duration, v0[i], v1[i]));
    } else {
      PICKPLACE_TRY(move.joints[k], QuinticProfile::create(q0[i], q1[i], duration, v0[i], v1[i]));
    }
  }
  return move;
}

/// How far over its limits a move is: the time factor that brings it within (1 = at a limit).
double overLimit(const JointMove& move, const ScaledLimits& lim, bool cubic) {
  double factor = 0;
  for (int i = 0; i < kDof; ++i) {
    const ProfilePeaks p = move.joints[static_cast<size_t>(i)].peaks();
    factor = std::max({factor, p.velocity / lim.v[i], std::sqrt(p.acceleration / lim.a[i]),
                       cubic ? 0.0 : std::cbrt(p.jerk / lim.j[i])});
  }
  return factor;
}

}  // namespace

Result<std::vector<JointMove>> timeJointPath(const RobotModel& robot,
                                             const PathTimingRequest& request) {
  const auto& w = request.waypoints;
  if (w.size() < 2) return fail("a path to time needs at least two waypoints");
  if (!(request.speed > 0 && request.speed <= 1)) {
    return fail(fmt::format("the speed fraction must lie in (0, 1], got {:g}", request.speed));
  }
  const bool cubic = request.profile == ProfileType::Cubic;
  const double s = request.speed;
  ScaledLimits lim{robot.maxVelocities() * s, robot.maxAccelerations() * s * s,
                   robot.maxJerks() * s * s * s};
  const size_t n = w.size() - 1;  // segments
  auto stops = [&](size_t k) {
    return k == 0 || k == n || (k < request.stop_at.size() && request.stop_at[k]);
  };
  std::vector<double> T(n);
  for (size_t k = 0; k < n; ++k) T[k] = std::max(restToRestTime(w[k + 1] - w[k], lim), 1e-6);

  std::vector<JointMove> moves(n);
  auto build = [&]() -> Result<std::vector<double>> {
    std::vector<JointVector> v(n + 1, JointVector::Zero());
    for (size_t k = 1; k < n; ++k) {
      if (stops(k)) continue;
      for (int i = 0; i < kDof; ++i) {
        v[k][i] =
            passingVelocity((w[k][i] - w[k - 1][i]) / T[k - 1], (w[k + 1][i] - w[k][i]) / T[k]);
      }
    }
    std::vector<double> over(n);
    for (size_t k = 0; k < n; ++k) {
      PICKPLACE_TRY(moves[k], segmentMove(w[k], w[k + 1], v[k], v[k + 1], T[k], cubic));
      over[k] = overLimit(moves[k], lim, cubic);
    }
    return over;
  };
  // Balance: every segment's duration by its own factor, a few times (the passing velocities
  // depend on the neighbours' durations, so this only settles).
  for (int round = 0; round < 6; ++round) {
    PICKPLACE_TRY(const std::vector<double> over, build());
    for (size_t k = 0; k < n; ++k) {
      if (over[k] > 0) T[k] *= over[k];
    }
  }
  // Then one factor for all: the shape is kept and every peak lands within its limit.
  PICKPLACE_TRY(const std::vector<double> over, build());
  const double worst = *std::max_element(over.begin(), over.end());
  if (worst > 1) {
    for (double& t : T) t *= worst * (1 + 1e-9);
    PICKPLACE_TRY(const std::vector<double> last, build());
    (void)last;
  }
  return moves;
}

}  // namespace pickplace
