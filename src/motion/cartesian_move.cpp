// Straight-line Cartesian moves. See include/pickplace/motion/cartesian_move.hpp.
//
// Here: the line, the time law of a planned move, and planCartesianMove, which runs the passes
// of src/motion/lin_passes.hpp in order:
//  1. the request check and the IK branch of the start;
//  2. the nominal path profile sigma(t) under the TCP limits (lspb or scurve, rest to rest);
//  3. knot sampling: IK at the knots of the nominal time grid on the start's shoulder and
//     elbow, the wrist solution nearest to the knot before (through the wrist singularity the
//     label flips), bisected where the joints jump, the failure located where the line cannot
//     go on;
//  4. dq/dsigma and d2q/dsigma2 at the knots;
//  5. refinement: knots added where the interpolated TCP leaves the line;
//  6. the joint velocity/acceleration check under the nominal timing; where it fails, the line
//     is sampled again on a grid by the path (not by the nominal time) and sigma re-timed by
//     time-optimal path parameterisation (TOPP-RA) under every joint and TCP constraint;
//  7. the final law checked between the knots as well; a uniform slow-down where it is over.
#include "pickplace/motion/cartesian_move.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <utility>

#include "motion/hermite.hpp"
#include "motion/lin_passes.hpp"

namespace pickplace {

// --- the line ----------------------------------------------------------------------------------

namespace detail {

LinLine LinLine::between(const Pose& from, const Pose& to) {
  LinLine line;
  line.from = from;
  line.to = to;
  line.p_from = from.translation();
  line.p_to = to.translation();
  line.quat_from = Quaternion(from.linear()).normalized();
  line.quat_to = Quaternion(to.linear()).normalized();
  if (line.quat_from.dot(line.quat_to) < 0) line.quat_to.coeffs() *= -1;  // shortest arc
  line.length = (line.p_to - line.p_from).norm();
  line.angle = line.quat_from.angularDistance(line.quat_to);
  return line;
}

Pose LinLine::at(double sigma) const {
  Pose X = Pose::Identity();
  X.translation() = p_from + sigma * (p_to - p_from);
  X.linear() = quat_from.slerp(sigma, quat_to).toRotationMatrix();
  return X;
}

tl::unexpected<Error> LinFailure::at(double sigma, const std::string& why, ErrorKind kind) const {
  if (out_) *out_ = {sigma * length_, sigma, why};
  return fail(kind, fmt::format("lin fails at {:.3f} mm of {:.3f} mm along the line ({:.1f} %): {}",
                                sigma * length_ * 1e3, length_ * 1e3, sigma * 100, why));
}

}  // namespace detail

Pose CartesianMove::poseAtFraction(double sigma) const {
  return line_.at(sigma);
}

ProfileState CartesianMove::pathAt(double t) const {
  if (stretch_ == 1) return pathAtUnstretched(t);
  ProfileState s = pathAtUnstretched(t >= duration() ? duration_ : t / stretch_);
  s.velocity /= stretch_;
  s.acceleration /= stretch_ * stretch_;
  s.jerk /= stretch_ * stretch_ * stretch_;
  return s;
}

JointState CartesianMove::at(double t) const {
  if (stretch_ == 1) return atUnstretched(t);
  JointState s =
      atUnstretched(t > duration() ? 2 * duration_ : (t == duration() ? duration_ : t / stretch_));
  s.qd /= stretch_;
  s.qdd /= stretch_ * stretch_;
  s.qddd /= stretch_ * stretch_ * stretch_;
  return s;
}

ProfileState CartesianMove::pathAtUnstretched(double t) const {
  if (time_knots_.empty()) return nominal_.at(t);
  if (!(t > 0)) return {0, 0, 0, 0};
  if (t >= duration_) return {1, 0, 0, 0};
  auto it = std::upper_bound(time_knots_.begin(), time_knots_.end(), t);
  const size_t k = static_cast<size_t>(std::distance(time_knots_.begin(), it)) - 1;
  const double tau = t - time_knots_[k];
  if (follows_nominal_[k]) {
    ProfileState s = nominal_.at(knots_[k].t_nominal + tau);
    s.position = std::min(1.0, s.position);
    return s;
  }
  const double dt = time_knots_[k + 1] - time_knots_[k];
  const double r0 = rate_knots_[k], r1 = rate_knots_[k + 1];
  const double u = (r1 - r0) / dt;
  ProfileState s;
  s.position = std::min(1.0, knots_[k].sigma + r0 * tau + 0.5 * u * tau * tau);
  s.velocity = r0 + u * tau;
  s.acceleration = u;
  return s;
}

Pose CartesianMove::poseAt(double t) const {
  return poseAtFraction(pathAt(t).position);
}

JointVector CartesianMove::start() const {
  return knots_.front().q;
}
JointVector CartesianMove::end() const {
  return knots_.back().q;
}

JointState CartesianMove::atUnstretched(double t) const {
  JointState out;
  if (!(t > 0) || knots_.size() < 2) {
    out.q = knots_.front().q;
    if (knots_.size() < 2) out.q = knots_.back().q;
    if (t == 0 && knots_.size() >= 2) {
      const ProfileState s = pathAtUnstretched(0);
      out.qdd = knots_.front().dq * s.acceleration;
      out.qddd = knots_.front().dq * s.jerk;
    }
    return out;
  }
  if (t > duration_) {
    out.q = knots_.back().q;
    return out;
  }
  const ProfileState s = pathAtUnstretched(t);
  const double sigma = std::clamp(s.position, 0.0, 1.0);
  auto it = std::upper_bound(knots_.begin(), knots_.end(), sigma,
                             [](double v, const Knot& k) { return v < k.sigma; });
  size_t k = static_cast<size_t>(std::distance(knots_.begin(), it));
  k = std::clamp<size_t>(k, 1, knots_.size() - 1) - 1;
  const Knot& a = knots_[k];
  const Knot& b = knots_[k + 1];
  const double h = b.sigma - a.sigma;
  const double u = (sigma - a.sigma) / h;
  const detail::Hermite H = detail::hermiteBetween(a, b, u);
  const JointVector q1 = H.dp / h, q2 = H.ddp / (h * h);
  out.qd = q1 * s.velocity;
  out.qdd = q1 * s.acceleration + q2 * s.velocity * s.velocity;
  const JointVector q3 = H.dddp / (h * h * h);
  out.q = H.p;
  if (t == duration_) out.q = knots_.back().q;
  out.qddd = q1 * s.jerk + 3 * q2 * s.velocity * s.acceleration +
             q3 * s.velocity * s.velocity * s.velocity;
  return out;
}

Pose approachPose(const Pose& X_WT, double distance) {
  Pose X = X_WT;
  X.translation() -= distance * X_WT.linear().col(2);
  return X;
}

// --- planning ----------------------------------------------------------------------------------

Result<CartesianMove> planCartesianMove(const RobotModel& model, const IkSolver& ik,
                                        const CartesianMoveRequest& r, CartesianFailure* failure) {
  PICKPLACE_CHECK(detail::checkLinRequest(model, r));
  CartesianMove m;
  m.line_ = detail::LinLine::between(r.from, r.to);
  PICKPLACE_TRY(m.branch_, detail::startBranch(ik, r));
  m.end_branch_ = m.branch_;
  const detail::LinFailure fail_at(m.line_.length, failure);

  if (m.line_.length < 1e-12 && m.line_.angle < 1e-12) {  // nothing to do
    m.knots_.push_back({0, r.start, JointVector::Zero(), JointVector::Zero()});
    m.knots_.push_back({1, r.start, JointVector::Zero(), JointVector::Zero()});
    m.nominal_ = LspbProfile::withBlend(0, 1, 0, 0).value_or(LspbProfile{});
    m.duration_ = 0;
    return m;
  }

  PICKPLACE_TRY(const detail::NominalTiming timing,
                detail::nominalTiming(m.line_, r.limits, r.profile));
  m.nominal_ = timing.profile;

  detail::LineIk line_ik(model, ik, m.line_, m.branch_, fail_at);
  std::vector<double> wrist_flips;
  PICKPLACE_CHECK(detail::sampleKnots(line_ik, timing, r.start, r.sample_period, fail_at, m.knots_,
                                      wrist_flips));
  for (double sigma : wrist_flips) {
    const Branch before = m.end_branch_;
    m.end_branch_.wrist = before.wrist == Wrist::Flip ? Wrist::NoFlip : Wrist::Flip;
    m.warnings_.push_back(fmt::format(
        "lin passes through the wrist singularity at {:.3f} mm along the line: the joints go on "
        "continuously, the branch changes from {} to {}",
        sigma * m.line_.length * 1e3, branchLabel(before), branchLabel(m.end_branch_)));
  }
  const detail::Twist twist = detail::lineTwist(m.line_);
  detail::differentiateKnots(model, twist, m.knots_);
  PICKPLACE_CHECK(
      detail::refineOnLine(model, m.line_, twist, timing.profile, line_ik, fail_at, m.knots_));
  m.ik_solves_ = line_ik.solves();

  const JointVector v_lim = model.maxVelocities() * r.joint_limit_fraction;
  const JointVector a_lim = model.maxAccelerations() * r.joint_limit_fraction;
  if (!detail::overLimitsAtNominal(m.knots_, timing.profile, v_lim, a_lim)) {
    m.duration_ = timing.duration;
    m.checkBetweenKnots(v_lim, a_lim, r.sample_period);
    return m;
  }

  // The joints limit the line: re-timed on a grid by the path (its length, rotation and the
  // bends of the joint path), the same grid whatever the TCP limits, so that a faster nominal
  // profile never leaves a coarser grid (and a slower line).
  PICKPLACE_CHECK(detail::sampleGridKnots(line_ik, m.line_, timing, r.start, fail_at, m.knots_));
  detail::differentiateKnots(model, twist, m.knots_);
  PICKPLACE_CHECK(detail::refineBends(model, twist, timing.profile, line_ik, m.knots_));
  PICKPLACE_CHECK(
      detail::refineOnLine(model, m.line_, twist, timing.profile, line_ik, fail_at, m.knots_));
  m.ik_solves_ = line_ik.solves();
  PICKPLACE_TRY(detail::Retiming retimed, detail::retime(m.knots_, timing, v_lim, a_lim, fail_at));
  m.bindings_ = std::move(retimed.bindings);
  m.time_knots_ = std::move(retimed.time_knots);
  m.rate_knots_ = std::move(retimed.rate_knots);
  m.follows_nominal_ = std::move(retimed.follows_nominal);
  m.duration_ = retimed.duration;
  m.time_scaled_ = true;
  if (detail::slowdownWorthSaying(m.duration_, timing.duration)) {
    m.warnings_.push_back(fmt::format(
        "lin slowed down for the joint limits between {:.3f} and {:.3f} mm along the line: {:.6f} "
        "s instead of {:.6f} s",
        retimed.slow_from * m.line_.length * 1e3, retimed.slow_to * m.line_.length * 1e3,
        m.duration_, timing.duration));
  }
  if (r.profile == ProfileType::SCurve)
    m.warnings_.push_back(
        "lin: the re-timed line is acceleration-limited; the jerk limit of the scurve profile "
        "is not kept where it slows down");
  m.checkBetweenKnots(v_lim, a_lim, r.sample_period);
  return m;
}

}  // namespace pickplace
