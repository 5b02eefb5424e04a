#pragma once
// What the router asks of a collision model: the clearance of one configuration, what blocks
// it, and a bound on how fast the arm's points move with each joint. From these two the
// continuous checks follow (conservative advancement): at q with clearance d, every q' with
// sum_i r_i |q'_i - q_i| < d is free too, since no point of the arm moves farther than that.
// So a segment or a timed move is stepped by what the clearance allows, never by a fixed
// resolution: nothing thinner than a step can be passed through.
#include <algorithm>
#include <string>

#include "pickplace/core/types.hpp"

namespace pickplace {

class ConfigurationValidity {
 public:
  virtual ~ConfigurationValidity() = default;
  /// The least distance between the arm (tool, held object) and anything it may not touch, m;
  /// <= 0 in contact. Pairs farther than `cutoff` may be left out (the answer is then > cutoff).
  /// A lower bound serves (the checks stay conservative): ArmValidity answers a cylinder or
  /// two boxes apart by a bound where that decides, and in contact only the sign counts (a
  /// hit's depth may be a bound, ArmQuery::hit_depths_as_bounds).
  virtual double clearance(const JointVector& q, double cutoff) const = 0;
  /// The name of what the arm is closest to (or in) at q: an obstacle's name, "table", or
  /// empty when nothing is near.
  virtual std::string closestObstacle(const JointVector& q) const = 0;
  /// r_i, m/rad: no point of the checked bodies moves farther than r_i |dq_i| when joint i
  /// turns by dq_i (the others fixed).
  virtual const JointVector& motionBound() const = 0;
};

/// An obstacle's name as messages say it: "the table", "'post'", "nothing".
std::string obstacleLabel(const std::string& name);

/// What a continuous check needs: the clearance to keep (m, >= 0) and the least step below
/// which a clearance counts as contact (m, > 0: the checks always end).
struct ContinuousCheck {
  double clearance = 0;      ///< m
  double resolution = 1e-4;  ///< m: closer than clearance + this is "touching"
};

/// The clearance at q is at least check.clearance + check.resolution.
bool configurationFree(const ConfigurationValidity& validity, const JointVector& q,
                       const ContinuousCheck& check);

/// Every configuration of the straight joint line from a to b keeps the clearance (a and b
/// included). `checks` counts the clearance queries made, when given.
bool segmentFree(const ConfigurationValidity& validity, const JointVector& a, const JointVector& b,
                 const ContinuousCheck& check, int* checks = nullptr);

/// A timed joint curve q(t), t in [0, duration], whose joint speeds never exceed `peak_speed`
/// (rad/s, per joint): free at every instant. Returns the first time found in contact, or a
/// negative number when the curve is free.
template <class Curve>
double firstContact(const ConfigurationValidity& validity, const Curve& q_of_t, double duration,
                    const JointVector& peak_speed, const ContinuousCheck& check);

/// m/s: how fast any point of the arm can move at most with these joint speeds.
double pointSpeedBound(const ConfigurationValidity& validity, const JointVector& joint_speed);

template <class Curve>
double firstContact(const ConfigurationValidity& validity, const Curve& q_of_t, double duration,
                    const JointVector& peak_speed, const ContinuousCheck& check) {
  const double speed = pointSpeedBound(validity, peak_speed);  // m/s
  const double keep = check.clearance + check.resolution;
  double t = 0;
  for (;;) {
    const JointVector q = q_of_t(t);
    const double remaining = speed * (duration - t);
    const double d = validity.clearance(q, remaining + keep) - check.clearance;
    if (d < check.resolution) return t;
    if (t >= duration) return -1;
    // Free up to where the arm can have moved d; the step never falls below the resolution.
    t = speed > 0 ? std::min(duration, t + d / speed) : duration;
  }
}

}  // namespace pickplace
