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
#include <cmath>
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
  /// The clearance at q as clearance() gives it and, in `lever`, per joint a bound at q on how
  /// far the checked points it moves lie from its axis, m/rad: turning joint i alone by dq from
  /// q moves none of them farther than lever_i |dq| (ArmQuery::lever_arms). No larger than
  /// motionBound(), which takes the chain at full stretch; the default is motionBound() itself.
  /// The continuous checks cover more of a curve with each look with it (CurveCover).
  virtual double look(const JointVector& q, double cutoff, JointVector& lever) const {
    lever = motionBound();
    return clearance(q, cutoff);
  }
};

/// How far along a curve one look covers it. The curve's joints move at most `rate` per unit
/// of its parameter (rad, or rad/s for a timed curve). A look at q with margin d and lever arms
/// lambda covers h on either side, the larger of d / S and the root of A h + B h^2 / 2 = d,
/// where S = sum_i R_i rate_i (R = motionBound(): the bound the whole curve shares), A =
/// sum_i lambda_i rate_i and B = sum_i rate_i sum_{j>i} R_j rate_j. While the parameter moves
/// by h the lever arm of joint i grows by at most sum_{j>i} R_j rate_j h (only the joints
/// beyond it move its points relative to its axis; those before it move the axis with them), so
/// no point moves farther than A h + B h^2 / 2: every configuration within h is free.
class CurveCover {
 public:
  CurveCover(const ConfigurationValidity& validity, const JointVector& rate);
  /// m per unit of the parameter: S, how fast any point can move along the whole curve.
  double speed() const { return speed_; }
  /// m per unit of the parameter: A, how fast the points move at a look with these lever arms.
  double rateAt(const JointVector& lever) const { return lever.dot(rate_); }
  /// The parameter a look with margin `margin` (m, >= 0) covers on either side, where the
  /// points move at `rate` (rateAt of its lever arms); at least margin / speed().
  double span(double margin, double rate) const;
  /// m: how far any point moves within `h` of a look whose rate (rateAt) is `at`, at most: what
  /// a look there must measure to cover h (its cutoff). A look's rate is no larger than a
  /// look's `h` away plus B h.
  double reach(double at, double h) const {
    return std::min(speed_ * h, at * h + growth_ * h * h / 2);
  }
  double growth() const { return growth_; }  ///< B, m per unit of the parameter squared

 private:
  JointVector rate_;
  double speed_ = 0;   ///< S
  double growth_ = 0;  ///< B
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
  const CurveCover cover(validity, peak_speed);
  const double speed = cover.speed();  // m/s
  const double keep = check.clearance + check.resolution;
  // The margin at t: how far any point may move from q(t) and keep the clearance, m, measured
  // as far as `reach` asks; `span`: how long before and after t the curve stays within it, s.
  JointVector lever;
  auto margin = [&](double t, double reach, double& span) {
    const double d = validity.look(q_of_t(t), reach + keep, lever) - check.clearance;
    span = cover.span(std::max(d, 0.0), cover.rateAt(lever));
    return d;
  };
  const double whole = speed * duration;
  double h0 = 0, h1 = 0;
  const double d0 = margin(0, whole, h0);
  if (d0 < check.resolution) return 0;
  const double d1 = margin(duration, whole, h1);
  const double first = d1 < check.resolution ? duration : -1;
  if (!(speed > 0)) return first;
  // The stretches that neither end's look covers, halved where each is looked at, the earlier
  // half first: a look covers its span on both sides (twice what a step forward covers). Each
  // half leaves at most half its stretch uncovered, and a look whose margin is at least the
  // resolution covers at least resolution / speed on either side: at most
  // log2(speed * duration / resolution) + 2 levels, far below the stack's depth for any arm.
  struct Stretch {
    double ta, tb;  ///< s
    double ha, hb;  ///< s: how far the looks at ta and tb cover into it (0 at a contact)
  };
  std::array<Stretch, 128> stack;
  size_t top = 0;
  stack[top++] = {0, duration, h0, h1};
  while (top > 0) {
    const Stretch s = stack[--top];
    const double open = (s.tb - s.ta) - s.ha - s.hb;  // s: not covered
    if (open <= 0) continue;
    // The middle of what is not covered; its margin reaches as far as the farther end.
    const double tm = std::clamp(s.ta + s.ha + open / 2, s.ta, s.tb);
    double hm = 0;
    const double dm = margin(tm, speed * std::max(tm - s.ta, s.tb - tm), hm);
    if (dm < check.resolution) {
      // In contact at tm, so the first contact lies in [ta, tm], after the stretches already
      // covered: stepped from ta by its spans as far as tm (halving would close in on tm
      // without an end), as a step forward covers what lies before the point it lands on.
      double t = s.ta, h = s.ha;
      for (;;) {
        t += h;
        if (t >= tm) return tm;
        const double d = margin(t, speed * (tm - t), h);
        if (d < check.resolution) return t;
      }
    }
    if (top + 2 > stack.size()) return tm;  // unreachable (the bound above): counted a contact
    stack[top++] = {tm, s.tb, hm, s.hb};
    stack[top++] = {s.ta, tm, s.ha, hm};
  }
  return first;
}

}  // namespace pickplace
