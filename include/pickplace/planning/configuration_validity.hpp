#pragma once
// What the router asks of a collision model: the clearance of one configuration, what blocks
// it, and a bound on how fast the arm's points move with each joint. From these two the
// continuous checks follow (conservative advancement): at q with clearance d, every q' with
// sum_i r_i |q'_i - q_i| < d is free too, since no point of the arm moves farther than that.
// So a segment or a timed move is covered by the balls of the configurations looked at (halved
// where not covered, stepped forward before a contact), never sampled at a fixed resolution:
// nothing thinner than a step can be passed through.
#include <algorithm>
#include <array>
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
  // The margin at t: how far any point may move from q(t) and keep the clearance, m, measured
  // as far as `reach` asks.
  auto margin = [&](double t, double reach) {
    return validity.clearance(q_of_t(t), reach + keep) - check.clearance;
  };
  const double span = speed * duration;
  const double d0 = margin(0, span);
  if (d0 < check.resolution) return 0;
  const double d1 = margin(duration, span);
  const double first = d1 < check.resolution ? duration : -1;
  if (!(speed > 0)) return first;
  // The stretches that neither end's margin covers, halved where each is looked at, the
  // earlier half first: a look covers its margin on both sides (twice what a step forward
  // covers). Each half leaves at most half its stretch uncovered, and a look whose margin is
  // at least the resolution covers twice the resolution: at most log2(span / resolution) + 2
  // levels, far below the stack's depth for any arm.
  struct Stretch {
    double ta, tb;  ///< s
    double da, db;  ///< m: the margins at ta and tb (0 at a contact)
  };
  std::array<Stretch, 128> stack;
  size_t top = 0;
  stack[top++] = {0, duration, d0, std::max(d1, 0.0)};
  while (top > 0) {
    const Stretch s = stack[--top];
    const double open = speed * (s.tb - s.ta) - s.da - s.db;  // m: not covered
    if (open <= 0) continue;
    // The middle of what is not covered; its margin reaches as far as the farther end.
    const double tm = std::clamp(s.ta + (s.da + open / 2) / speed, s.ta, s.tb);
    const double dm = margin(tm, speed * std::max(tm - s.ta, s.tb - tm));
    if (dm < check.resolution) {
      // In contact at tm, so the first contact lies in [ta, tm], after the stretches already
      // covered: stepped from ta by its margins as far as tm (halving would close in on tm
      // without an end), as a step forward covers what lies before the point it lands on.
      double t = s.ta, d = s.da;
      for (;;) {
        t += d / speed;
        if (t >= tm) return tm;
        d = margin(t, speed * (tm - t));
        if (d < check.resolution) return t;
      }
    }
    if (top + 2 > stack.size()) return tm;  // unreachable (the bound above): counted a contact
    stack[top++] = {tm, s.tb, dm, s.db};
    stack[top++] = {s.ta, tm, s.da, dm};
  }
  return first;
}

}  // namespace pickplace
