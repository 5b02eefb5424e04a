// Synchronised PTP moves. See include/pickplace/motion/joint_move.hpp.
#include "pickplace/motion/joint_move.hpp"

#include <fmt/format.h>

#include <cmath>

#include "motion/polynomial.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/motion/state_move.hpp"

namespace pickplace {
namespace {

std::string jointName(const RobotModel& model, int i) {
  const std::string& name = model.joint(i).name;
  return name.empty() ? fmt::format("joint {}", i + 1) : fmt::format("joint {} ({})", i + 1, name);
}

Result<void> checkVector(const RobotModel& model, const JointVector& v, const char* what) {
  for (int i = 0; i < kDof; ++i)
    if (!std::isfinite(v[i]))
      return fail(fmt::format("{}: {} is not finite ({})", what, jointName(model, i), v[i]));
  return {};
}

Result<void> checkPositions(const RobotModel& model, const JointVector& q, const char* what) {
  if (auto ok = checkVector(model, q, what); !ok) return ok;
  for (int i = 0; i < kDof; ++i) {
    const JointLimits& l = model.limits(i);
    if (q[i] < l.min - 1e-12 || q[i] > l.max + 1e-12)
      return fail(fmt::format(
          "{}: {} at {:.6g} rad ({:.4f} deg) is outside its limits [{:.4f}, {:.4f}] deg", what,
          jointName(model, i), q[i], q[i] * kRadToDeg, l.min * kRadToDeg, l.max * kRadToDeg));
  }
  return {};
}

ProfileLimits scaledLimits(const RobotModel& model, int i, double s) {
  const JointLimits& l = model.limits(i);
  return {l.max_velocity * s, l.max_acceleration * s * s, l.max_jerk * s * s * s};
}

bool limitsJerk(ProfileType type) {
  return type == ProfileType::Quintic || type == ProfileType::SCurve;
}

/// Every joint's polynomial of the request's boundary conditions over duration T.
Result<std::array<Profile, kDof>> polynomials(const JointMoveRequest& r, double T) {
  std::array<Profile, kDof> out{};
  for (int i = 0; i < kDof; ++i) {
    if (r.profile == ProfileType::Cubic) {
      auto c = CubicProfile::create(r.from[i], r.to[i], T, r.from_velocity[i], r.to_velocity[i]);
      if (!c) return tl::unexpected(c.error());
      out[static_cast<size_t>(i)] = *c;
    } else {
      auto q = QuinticProfile::create(r.from[i], r.to[i], T, r.from_velocity[i], r.to_velocity[i],
                                      r.from_acceleration[i], r.to_acceleration[i]);
      if (!q) return tl::unexpected(q.error());
      out[static_cast<size_t>(i)] = *q;
    }
  }
  return out;
}

bool withinScaled(const RobotModel& model, const std::array<Profile, kDof>& joints,
                  ProfileType type, double s) {
  for (int i = 0; i < kDof; ++i) {
    const ProfileLimits l = scaledLimits(model, i, s);
    const ProfilePeaks p = joints[static_cast<size_t>(i)].peaks();
    constexpr double tol = 1 + 1e-12;
    if (p.velocity > l.max_velocity * tol || p.acceleration > l.max_acceleration * tol)
      return false;
    if (limitsJerk(type) && p.jerk > l.max_jerk * tol) return false;
  }
  return true;
}

std::string withJoint(const RobotModel& model, int i, const Error& e) {
  return fmt::format("{}: {}", jointName(model, i), e.message);
}

/// The lspb or scurve shape every joint follows under phase synchronisation: from 0 to 1 within
/// v_i / |dq_i|, a_i / |dq_i|, j_i / |dq_i| of every moving joint.
ProfileLimits normalisedLimits(const RobotModel& model, const JointMoveRequest& r) {
  ProfileLimits out;
  for (int i = 0; i < kDof; ++i) {
    const double dq = std::abs(r.to[i] - r.from[i]);
    if (dq == 0) continue;
    const ProfileLimits l = scaledLimits(model, i, r.speed);
    out.max_velocity = std::min(out.max_velocity, l.max_velocity / dq);
    out.max_acceleration = std::min(out.max_acceleration, l.max_acceleration / dq);
    out.max_jerk = std::min(out.max_jerk, l.max_jerk / dq);
  }
  return out;
}

/// Every joint on one normalised lspb or scurve shape (already of the move's duration).
void phaseSynchronise(const JointMoveRequest& r, const Profile& shape, JointMove& move) {
  for (int i = 0; i < kDof; ++i) {
    auto& slot = move.joints[static_cast<size_t>(i)];
    if (const auto* l = std::get_if<LspbProfile>(&shape.variant())) {
      auto joint = LspbProfile::withBlend(r.from[i], r.to[i], l->duration(), l->blendTime());
      slot = joint ? Profile(*joint) : Profile(*l);  // withBlend cannot fail on a valid shape
    } else {
      const auto& s = std::get<SCurveProfile>(shape.variant());
      slot = s.withEnds(r.from[i], r.to[i]);
    }
  }
  move.duration = shape.duration();
}

/// S-curve with boundary states: every joint its own jerk-limited profile, one duration.
Result<JointMove> planScurveWithStates(const RobotModel& model, const JointMoveRequest& r) {
  JointMove move;
  move.profile = ProfileType::SCurve;
  if (!r.duration) {
    StateMoveRequest sr;
    sr.from.q = r.from, sr.from.qd = r.from_velocity, sr.from.qdd = r.from_acceleration;
    sr.to.q = r.to, sr.to.qd = r.to_velocity, sr.to.qdd = r.to_acceleration;
    sr.speed = r.speed;
    PICKPLACE_TRY(const StateMove m, planStateMove(model, sr));
    for (int i = 0; i < kDof; ++i)
      move.joints[static_cast<size_t>(i)] = m.joints[static_cast<size_t>(i)];
    move.duration = m.duration;
    move.leading_joint = m.leading_joint;
    return move;
  }
  move.duration = *r.duration;
  for (int i = 0; i < kDof; ++i) {
    auto p = JerkProfile::withDuration({r.from[i], r.from_velocity[i], r.from_acceleration[i]},
                                       {r.to[i], r.to_velocity[i], r.to_acceleration[i]},
                                       *r.duration, scaledLimits(model, i, r.speed));
    if (!p) return fail(p.error().kind, withJoint(model, i, p.error()));
    move.joints[static_cast<size_t>(i)] = *p;
  }
  PICKPLACE_CHECK(checkJointPositionRange(model, move));
  return move;
}

}  // namespace

JointState JointMove::at(double t) const {
  JointState s;
  for (int i = 0; i < kDof; ++i) {
    const ProfileState p = joints[static_cast<size_t>(i)].at(t);
    s.q[i] = p.position;
    s.qd[i] = p.velocity;
    s.qdd[i] = p.acceleration;
    s.qddd[i] = p.jerk;
  }
  return s;
}

JointVector JointMove::start() const {
  JointVector q;
  for (int i = 0; i < kDof; ++i) q[i] = joints[static_cast<size_t>(i)].startPosition();
  return q;
}

JointVector JointMove::end() const {
  JointVector q;
  for (int i = 0; i < kDof; ++i) q[i] = joints[static_cast<size_t>(i)].endPosition();
  return q;
}

JointVector JointMove::startVelocity() const {
  if (duration == 0) return JointVector::Zero();
  return at(0).qd;
}

JointVector JointMove::endVelocity() const {
  if (duration == 0) return JointVector::Zero();
  return at(duration).qd;
}

std::string_view ptpSynchronizationName(PtpSynchronization s) {
  return s == PtpSynchronization::Phase ? "phase" : "time";
}

Result<PtpSynchronization> parsePtpSynchronization(std::string_view text) {
  if (text == "phase") return PtpSynchronization::Phase;
  if (text == "time") return PtpSynchronization::Time;
  return fail(fmt::format("unknown synchronisation '{}': expected phase or time", text));
}

Result<void> checkJointPositionRange(const RobotModel& model, const JointMove& move) {
  for (int i = 0; i < kDof; ++i) {
    const JointLimits& l = model.limits(i);
    const auto [lo, hi] = move.joints[static_cast<size_t>(i)].positionRange();
    constexpr double tol = 1e-12;
    if (hi > l.max + tol)
      return fail(ErrorKind::Limit,
                  fmt::format("{}: the {} move peaks at {:.6g} rad ({:.2f} deg) on the way, over "
                              "its upper limit {:.2f} deg",
                              jointName(model, i), profileTypeName(move.profile), hi,
                              hi * kRadToDeg, l.max * kRadToDeg));
    if (lo < l.min - tol)
      return fail(ErrorKind::Limit,
                  fmt::format("{}: the {} move dips to {:.6g} rad ({:.2f} deg) on the way, under "
                              "its lower limit {:.2f} deg",
                              jointName(model, i), profileTypeName(move.profile), lo,
                              lo * kRadToDeg, l.min * kRadToDeg));
  }
  return {};
}

std::vector<LimitWarning> checkJointLimits(const RobotModel& model, const JointMove& move,
                                           double relative_tolerance) {
  std::vector<LimitWarning> out;
  const double tol = 1 + relative_tolerance;
  for (int i = 0; i < kDof; ++i) {
    const ProfilePeaks p = move.joints[static_cast<size_t>(i)].peaks();
    const JointLimits& l = model.limits(i);
    auto add = [&](const char* quantity, double peak, double limit, const char* unit) {
      out.push_back({i, quantity, peak, limit,
                     fmt::format("{}: {} {:.6g} {} exceeds its limit {:.6g} {}",
                                 jointName(model, i), quantity, peak, unit, limit, unit)});
    };
    if (p.velocity > l.max_velocity * tol) add("velocity", p.velocity, l.max_velocity, "rad/s");
    if (p.acceleration > l.max_acceleration * tol)
      add("acceleration", p.acceleration, l.max_acceleration, "rad/s^2");
    if (limitsJerk(move.profile) && p.jerk > l.max_jerk * tol)
      add("jerk", p.jerk, l.max_jerk, "rad/s^3");
  }
  return out;
}

Result<JointMove> planJointMove(const RobotModel& model, const JointMoveRequest& r) {
  if (auto ok = checkPositions(model, r.from, "ptp start"); !ok) return tl::unexpected(ok.error());
  if (auto ok = checkPositions(model, r.to, "ptp goal"); !ok) return tl::unexpected(ok.error());
  if (auto ok = checkVector(model, r.from_velocity, "ptp start velocity"); !ok)
    return tl::unexpected(ok.error());
  if (auto ok = checkVector(model, r.to_velocity, "ptp goal velocity"); !ok)
    return tl::unexpected(ok.error());
  if (!(r.speed > 0 && r.speed <= 1))
    return fail(fmt::format("ptp: speed must be a fraction in (0, 1], got {}", r.speed));
  if (r.duration && !(std::isfinite(*r.duration) && *r.duration > 0))
    return fail(fmt::format("ptp: duration must be > 0 s, got {} s", *r.duration));
  if (r.blend && r.profile != ProfileType::Lspb)
    return fail(fmt::format("ptp: a blend time applies to the lspb profile only, not {}",
                            profileTypeName(r.profile)));
  if (r.blend && !(std::isfinite(*r.blend) && *r.blend > 0))
    return fail(fmt::format("ptp: blend time must be > 0 s, got {} s", *r.blend));
  if (auto ok = checkVector(model, r.from_acceleration, "ptp start acceleration"); !ok)
    return tl::unexpected(ok.error());
  if (auto ok = checkVector(model, r.to_acceleration, "ptp goal acceleration"); !ok)
    return tl::unexpected(ok.error());
  const bool has_acceleration = !r.from_acceleration.isZero(0) || !r.to_acceleration.isZero(0);
  const bool has_velocity =
      !r.from_velocity.isZero(0) || !r.to_velocity.isZero(0) || has_acceleration;
  if (has_velocity && r.profile == ProfileType::Lspb)
    return fail(
        "ptp: the lspb profile is rest to rest; boundary velocities need cubic, quintic or "
        "scurve");
  if (has_acceleration && r.profile == ProfileType::Cubic)
    return fail(
        "ptp: a cubic takes boundary velocities only; boundary accelerations need quintic or "
        "scurve");
  if (has_velocity && r.profile == ProfileType::SCurve) return planScurveWithStates(model, r);
  const bool phase =
      r.synchronization == PtpSynchronization::Phase && (r.to - r.from).cwiseAbs().maxCoeff() > 0 &&
      (r.profile == ProfileType::SCurve || (r.profile == ProfileType::Lspb && !r.blend));

  JointMove move;
  move.profile = r.profile;
  const double s = r.speed;

  if (r.duration) {  // honoured as given
    const double T = *r.duration;
    move.duration = T;
    for (int i = 0; i < kDof; ++i) {
      auto& slot = move.joints[static_cast<size_t>(i)];
      switch (r.profile) {
        case ProfileType::Cubic:
        case ProfileType::Quintic:
          break;
        case ProfileType::Lspb: {
          auto l = LspbProfile::withBlend(r.from[i], r.to[i], T,
                                          r.blend.value_or(kDefaultBlendFraction * T));
          if (!l) return fail(withJoint(model, i, l.error()));
          slot = *l;
          break;
        }
        case ProfileType::SCurve: {
          auto c = SCurveProfile::minimumTime(r.from[i], r.to[i], scaledLimits(model, i, s));
          if (!c) return fail(withJoint(model, i, c.error()));
          slot = c->timeScaled(T);
          break;
        }
      }
    }
    if (r.profile == ProfileType::Cubic || r.profile == ProfileType::Quintic) {
      auto p = polynomials(r, T);
      if (!p) return tl::unexpected(p.error());
      move.joints = *p;
    }
    if (phase && r.profile == ProfileType::SCurve) {
      PICKPLACE_TRY(const auto shape, SCurveProfile::minimumTime(0, 1, normalisedLimits(model, r)));
      phaseSynchronise(r, shape.timeScaled(T), move);
    }
    if (has_velocity) PICKPLACE_CHECK(checkJointPositionRange(model, move));
    move.warnings = checkJointLimits(model, move);
    return move;
  }

  // Minimum time: every joint under its own (scaled) limits, the slowest sets the duration.
  std::array<double, kDof> times{};
  if (r.profile == ProfileType::Lspb && r.blend) {
    const double tb = *r.blend;
    for (int i = 0; i < kDof; ++i) {
      const ProfileLimits l = scaledLimits(model, i, s);
      const double h = std::abs(r.to[i] - r.from[i]);
      times[static_cast<size_t>(i)] =
          h == 0 ? 0.0 : tb + std::max(h / l.max_velocity, h / (l.max_acceleration * tb));
    }
  } else {
    for (int i = 0; i < kDof; ++i) {
      const ProfileLimits l = scaledLimits(model, i, s);
      auto& slot = move.joints[static_cast<size_t>(i)];
      Result<void> ok;
      switch (r.profile) {
        case ProfileType::Cubic: {
          auto c = CubicProfile::minimumTime(r.from[i], r.to[i], l, r.from_velocity[i],
                                             r.to_velocity[i]);
          if (c)
            slot = *c;
          else
            ok = tl::unexpected(c.error());
          break;
        }
        case ProfileType::Quintic: {
          auto q = QuinticProfile::minimumTime(r.from[i], r.to[i], l, r.from_velocity[i],
                                               r.to_velocity[i], r.from_acceleration[i],
                                               r.to_acceleration[i]);
          if (q)
            slot = *q;
          else
            ok = tl::unexpected(q.error());
          break;
        }
        case ProfileType::Lspb: {
          auto p = LspbProfile::minimumTime(r.from[i], r.to[i], l);
          if (p)
            slot = *p;
          else
            ok = tl::unexpected(p.error());
          break;
        }
        case ProfileType::SCurve: {
          auto p = SCurveProfile::minimumTime(r.from[i], r.to[i], l);
          if (p)
            slot = *p;
          else
            ok = tl::unexpected(p.error());
          break;
        }
      }
      if (!ok) return fail(withJoint(model, i, ok.error()));
      times[static_cast<size_t>(i)] = slot.duration();
    }
  }
  int lead = 0;
  for (int i = 1; i < kDof; ++i)
    if (times[static_cast<size_t>(i)] > times[static_cast<size_t>(lead)]) lead = i;
  double T = times[static_cast<size_t>(lead)];
  if (r.profile == ProfileType::Lspb && r.blend) T = std::max(T, 2 * *r.blend);

  if (T == 0 && !has_velocity) {  // nothing moves: the minimum-time profiles are at rest
    move.duration = 0;
    return move;
  }
  move.leading_joint = lead;
  if (phase) {
    const ProfileLimits shape_limits = normalisedLimits(model, r);
    if (r.profile == ProfileType::Lspb) {
      PICKPLACE_TRY(const auto shape, LspbProfile::minimumTime(0, 1, shape_limits));
      phaseSynchronise(r, shape, move);
    } else {
      PICKPLACE_TRY(const auto shape, SCurveProfile::minimumTime(0, 1, shape_limits));
      phaseSynchronise(r, shape, move);
    }
    return move;
  }

  switch (r.profile) {
    case ProfileType::Cubic:
    case ProfileType::Quintic: {
      auto p = polynomials(r, T);
      if (!p) return tl::unexpected(p.error());
      if (has_velocity && !withinScaled(model, *p, r.profile, s)) {
        // With boundary velocities a longer duration is not always feasible for every joint:
        // search the smallest duration >= T at which all of them are.
        const double T2 = detail::smallestFeasibleDuration(T, [&](double t) {
          auto q = polynomials(r, t);
          return q && withinScaled(model, *q, r.profile, s);
        });
        if (!std::isfinite(T2))
          return fail(
              "ptp: no common duration keeps every joint within its limits with these "
              "boundary velocities");
        T = T2;
        p = polynomials(r, T);
        move.leading_joint = -1;
        // The joint closest to a limit at the common duration set it.
        double worst = -1;
        for (int i = 0; i < kDof; ++i) {
          const ProfileLimits l = scaledLimits(model, i, s);
          const ProfilePeaks pk = (*p)[static_cast<size_t>(i)].peaks();
          double u = std::max(pk.velocity / l.max_velocity, pk.acceleration / l.max_acceleration);
          if (limitsJerk(r.profile)) u = std::max(u, pk.jerk / l.max_jerk);
          if (u > worst) worst = u, move.leading_joint = i;
        }
      }
      move.joints = *p;
      move.duration = T;
      if (has_velocity) PICKPLACE_CHECK(checkJointPositionRange(model, move));
      break;
    }
    case ProfileType::Lspb:
      for (int i = 0; i < kDof; ++i) {
        auto& slot = move.joints[static_cast<size_t>(i)];
        if (r.blend) {
          auto l = LspbProfile::withBlend(r.from[i], r.to[i], T, *r.blend);
          if (!l) return fail(withJoint(model, i, l.error()));
          slot = *l;
        } else {
          slot = std::get<LspbProfile>(slot.variant()).timeScaled(T);
        }
      }
      break;
    case ProfileType::SCurve:
      for (int i = 0; i < kDof; ++i) {
        auto& slot = move.joints[static_cast<size_t>(i)];
        slot = std::get<SCurveProfile>(slot.variant()).timeScaled(T);
      }
      break;
  }
  move.duration = T;
  return move;
}

}  // namespace pickplace
