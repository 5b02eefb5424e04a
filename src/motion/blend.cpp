// The blend of two moves through a zone: the overlap the zone allows, then the superposed
// motion checked against the limits and the sphere. See include/pickplace/motion/blend.hpp.
#include "pickplace/motion/blend.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "pickplace/kinematics/forward_kinematics.hpp"

namespace pickplace {
namespace {

/// Bisection steps of a sphere crossing: 2^-30 of a sample period.
constexpr int kCrossingSteps = 30;
/// How much a failed overlap shrinks before the next try, and how many tries.
constexpr double kShrink = 0.8;
constexpr int kTries = 40;

double distanceFrom(const RobotModel& model, const Segment& segment, double t,
                    const Vector3& corner) {
  return (forwardKinematics(model, segment.at(t).q).translation() - corner).norm();
}

/// How long `segment` stays within `radius` of `corner` next to one of its ends (its end when
/// `from_end`, else its start), looking at most `horizon` [s] into it: the time to the first
/// crossing of the sphere, bisected between samples.
double timeInside(const RobotModel& model, const Segment& segment, const Vector3& corner,
                  double radius, double step, double horizon, bool from_end) {
  const auto at = [&](double u) {
    return distanceFrom(model, segment, from_end ? segment.duration - u : u, corner);
  };
  double inside = 0;
  for (double u = step;; u += step) {
    const double probe = std::min(u, horizon);
    if (at(probe) > radius) {
      double lo = inside, hi = probe;
      for (int k = 0; k < kCrossingSteps; ++k) {
        const double mid = 0.5 * (lo + hi);
        (at(mid) > radius ? hi : lo) = mid;
      }
      return lo;
    }
    inside = probe;
    if (probe >= horizon) return horizon;
  }
}

struct Check {
  bool ok = true;
  double reach = 0;  ///< m
  std::string why;
};

/// The superposed motion over an overlap of `overlap` s, sampled at `step`: limits and sphere.
Check checkOverlap(const RobotModel& model, const Segment& previous, const Segment& next,
                   double overlap, const Vector3& corner, const BlendRequest& request,
                   double step) {
  const JointVector v_max = model.maxVelocities() * request.velocity_fraction;
  const JointVector a_max = model.maxAccelerations();
  const JointVector j_max = model.maxJerks();
  const JointVector q_corner = next.at(0).q;
  const double t0 = previous.duration - overlap;
  Check check;
  const auto count = static_cast<long>(std::ceil(overlap / step));
  for (long k = 0; k <= count; ++k) {
    const double u = std::min(overlap, static_cast<double>(k) * step);
    const JointState a = previous.at(t0 + u);
    const JointState b = next.at(u);
    const JointVector q = a.q + b.q - q_corner;
    const JointVector qd = a.qd + b.qd;
    const JointVector qdd = a.qdd + b.qdd;
    const JointVector qddd = a.qddd + b.qddd;
    for (int i = 0; i < kDof; ++i) {
      const JointLimits& limits = model.limits(i);
      const auto over = [&](const char* what) {
        check.ok = false;
        check.why = fmt::format("joint {} would leave its {} limit {:.3f} s into the blend", i + 1,
                                what, u);
      };
      if (q[i] < limits.min || q[i] > limits.max) over("position");
      if (std::abs(qd[i]) > v_max[i]) over("velocity");
      if (std::abs(qdd[i]) > a_max[i]) over("acceleration");
      if (request.check_jerk && std::abs(qddd[i]) > j_max[i]) over("jerk");
      if (!check.ok) return check;
    }
    const double d = (forwardKinematics(model, q).translation() - corner).norm();
    check.reach = std::max(check.reach, d);
    if (d > request.radius) {
      check.ok = false;
      check.why = fmt::format("the superposed path would leave the zone ({:.1f} mm from the point)",
                              d * 1e3);
      return check;
    }
  }
  return check;
}

}  // namespace

Result<Blend> planBlend(const RobotModel& model, const Segment& previous, const Segment& next,
                        const BlendRequest& request) {
  if (!(request.radius > 0) || !std::isfinite(request.radius)) {
    return fail(fmt::format("blend: the zone radius must be > 0 m, got {:g} m", request.radius));
  }
  if (!(request.sample_period > 0) || !std::isfinite(request.sample_period)) {
    return fail(
        fmt::format("blend: the sample period must be > 0 s, got {:g} s", request.sample_period));
  }
  if (!(request.velocity_fraction > 0 && request.velocity_fraction <= 1)) {
    return fail(fmt::format("blend: the velocity fraction must lie in (0, 1], got {:g}",
                            request.velocity_fraction));
  }
  const Vector3 corner = forwardKinematics(model, next.at(0).q).translation();
  const double step = 0.5 * request.sample_period;
  // Half of each move, and no more than the previous one has left after its own overlap.
  const double half = std::min(
      {0.5 * previous.duration, previous.duration - previous.overlap, 0.5 * next.duration});
  const double horizon = std::min(previous.duration - previous.overlap, next.duration);
  // The overlap is sought a hair (1 ppm) inside the zone, so that the check of the superposed
  // path against the zone itself does not hinge on the last bits of the FK (-O0 and -O2 differ).
  const double inner = request.radius * (1 - 1e-6);
  const double before = timeInside(model, previous, corner, inner, step, horizon, true);
  const double after = timeInside(model, next, corner, inner, step, horizon, false);
  Blend blend;
  blend.zone_overlap = std::min(before, after);
  blend.overlap = std::max(0.0, std::min(blend.zone_overlap, half));
  if (blend.overlap < blend.zone_overlap) {
    blend.bound = BlendBound::HalfMove;
    blend.why = "the zone is larger than half of a move allows";
  }
  for (int attempt = 0; attempt < kTries && blend.overlap > step; ++attempt) {
    const Check check = checkOverlap(model, previous, next, blend.overlap, corner, request, step);
    if (check.ok) {
      blend.reach = check.reach;
      return blend;
    }
    blend.bound = BlendBound::JointLimits;
    blend.why = check.why;
    blend.overlap *= kShrink;
  }
  blend.overlap = 0;
  blend.reach = 0;
  return blend;
}

}  // namespace pickplace
