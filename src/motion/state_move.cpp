// Six-joint moves between any two states. See include/pickplace/motion/state_move.hpp.
#include "pickplace/motion/state_move.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "pickplace/core/units.hpp"
#include "pickplace/motion/profiles.hpp"

namespace pickplace {
namespace {

std::string jointName(const RobotModel& model, int i) {
  const std::string& name = model.joint(i).name;
  return name.empty() ? fmt::format("joint {}", i + 1) : fmt::format("joint {} ({})", i + 1, name);
}

Error withJoint(const RobotModel& model, int i, Error e) {
  e.message = jointName(model, i) + ": " + e.message;
  return e;
}

Result<void> checkPositionRange(const RobotModel& model, int i, const JerkProfile& profile) {
  const JointLimits& l = model.limits(i);
  const auto [lo, hi] = profile.positionRange();
  constexpr double tol = 1e-12;
  if (hi > l.max + tol)
    return fail(ErrorKind::Limit,
                fmt::format("{} would reach {:.6g} rad ({:.2f} deg) on the way, over its upper "
                            "limit {:.2f} deg",
                            jointName(model, i), hi, hi * kRadToDeg, l.max * kRadToDeg));
  if (lo < l.min - tol)
    return fail(ErrorKind::Limit,
                fmt::format("{} would reach {:.6g} rad ({:.2f} deg) on the way, under its lower "
                            "limit {:.2f} deg",
                            jointName(model, i), lo, lo * kRadToDeg, l.min * kRadToDeg));
  return {};
}

bool atRest(const KinematicState& s) {
  return s.velocity == 0 && s.acceleration == 0;
}

}  // namespace

void StateMove::at(double t, JointState& out) const {
  for (int i = 0; i < kDof; ++i) {
    const ProfileState p = joints[static_cast<size_t>(i)].at(t);
    out.q[i] = p.position;
    out.qd[i] = p.velocity;
    out.qdd[i] = p.acceleration;
    out.qddd[i] = p.jerk;
  }
}

JointState StateMove::at(double t) const {
  JointState s;
  at(t, s);
  return s;
}

namespace {

/// The first n joint indices of `order`, slowest first by key(i) (an insertion sort: six).
template <class Key>
void slowestFirst(std::array<int, kDof>& order, int n, Key&& key) {
  for (int a = 1; a < n; ++a)
    for (int b = a;
         b > 0 && key(order[static_cast<size_t>(b)]) > key(order[static_cast<size_t>(b - 1)]); --b)
      std::swap(order[static_cast<size_t>(b)], order[static_cast<size_t>(b - 1)]);
}

/// The joints of one plan on their way to a common duration.
struct Joints {
  Joints(const std::array<KinematicState, kDof>& f, const std::array<KinematicState, kDof>& t,
         const std::array<ProfileLimits, kDof>& l, bool scan, StateMove& m)
      : from(f), to(t), limits(l), by_scan(scan), move(m) {}

  const std::array<KinematicState, kDof>& from;
  const std::array<KinematicState, kDof>& to;
  const std::array<ProfileLimits, kDof>& limits;
  bool by_scan = false;
  StateMove& move;  // the plan's own (returned without a copy)
  std::array<FeasibleDurations, kDof> feasible{};
  std::array<JerkScan, kDof> scans;  // for the longer durations
  std::array<bool, kDof> known{};    // minimum time (in move.joints) and feasible starts found

  bool complete() const {
    return std::all_of(known.begin(), known.end(), [](bool k) { return k; });
  }

  Result<void> minimum(const RobotModel& model, int i, bool tail) {
    const auto k = static_cast<size_t>(i);
    auto p =
        by_scan
            ? JerkProfile::minimumTimeByScan(from[k], to[k], limits[k], &feasible[k], &scans[k])
            : JerkProfile::minimumTime(from[k], to[k], limits[k], &feasible[k], &scans[k], tail);
    if (!p) return tl::unexpected(withJoint(model, i, p.error()));
    move.joints[k] = *p;
    known[k] = true;
    return {};
  }

  /// The slowest joint's minimum and which joint has it (the first of a tie).
  void lead() {
    move.duration = 0, move.leading_joint = -1;
    for (int i = 0; i < kDof; ++i) {
      const double t = move.joints[static_cast<size_t>(i)].duration();
      if (known[static_cast<size_t>(i)] && (move.leading_joint < 0 || t > move.duration))
        move.duration = t, move.leading_joint = i;
    }
  }

  /// Every joint's minimum (the known ones again too: synchronise() overwrites the minima with
  /// its tries), with the bang-bang family (JerkProfile::fasterTail) where it can decide: it
  /// only lowers a joint's minimum below its peak-velocity shape's and adds that duration as an
  /// isolated one, so a joint whose shape is faster than another joint's minimum needs none.
  Result<void> all(const RobotModel& model) {
    for (int i = 0; i < kDof; ++i) PICKPLACE_CHECK(minimum(model, i, /*tail=*/false));
    if (!by_scan) tails();
    lead();
    return {};
  }

  /// Only the joints whose minimum can be the slowest: none is slower than its
  /// JerkProfile::durationBound, so a joint whose bound is below a minimum found is not needed
  /// unless it cannot take the slowest minimum (then synchronise() says so and all() follows).
  Result<void> sparse(const RobotModel& model) {
    std::array<double, kDof> bound{};
    for (int i = 0; i < kDof; ++i) {
      const auto k = static_cast<size_t>(i);
      if (atRest(from[k]) && atRest(to[k])) {  // the double S: its minimum is as cheap
        PICKPLACE_CHECK(minimum(model, i, false));
        bound[k] = move.joints[k].duration();
        continue;
      }
      auto b = JerkProfile::durationBound(from[k], to[k], limits[k]);
      if (!b) return tl::unexpected(withJoint(model, i, b.error()));
      bound[k] = *b;
    }
    std::array<int, kDof> order{};
    for (int i = 0; i < kDof; ++i) order[static_cast<size_t>(i)] = i;
    slowestFirst(order, kDof, [&](int i) { return bound[static_cast<size_t>(i)]; });
    double slowest = -1;
    for (const int i : order) {
      if (bound[static_cast<size_t>(i)] < slowest) break;
      if (!known[static_cast<size_t>(i)]) PICKPLACE_CHECK(minimum(model, i, false));
      slowest = std::max(slowest, move.joints[static_cast<size_t>(i)].duration());
    }
    tails();
    lead();
    return {};
  }

  /// fasterTail for the known joints whose peak-velocity minimum is not below the others'
  /// minima, from the slowest on.
  void tails() {
    std::array<int, kDof> order{};
    int n = 0;
    for (int i = 0; i < kDof; ++i)
      if (known[static_cast<size_t>(i)]) order[static_cast<size_t>(n++)] = i;
    slowestFirst(order, n, [&](int i) { return move.joints[static_cast<size_t>(i)].duration(); });
    double slowest = -1;
    for (int m = 0; m < n; ++m) {
      const auto k = static_cast<size_t>(order[static_cast<size_t>(m)]);
      if (move.joints[k].duration() < slowest) break;
      JerkProfile::fasterTail(from[k], to[k], limits[k], move.joints[k], &feasible[k]);
      slowest = std::max(slowest, move.joints[k].duration());
    }
  }

  /// The smallest common duration: the slowest known minimum, or else (with every joint known)
  /// the first start of a feasible interval after it at which every joint has a profile. Sets
  /// move.duration, the leading joint and every joint's profile; returns -1, or the joint
  /// that blocked the last duration tried.
  int synchronise() {
    std::array<double, kDof * 16 + 1> tries{};
    size_t n = 0;
    tries[n++] = move.duration;
    if (complete())
      for (int i = 0; i < kDof; ++i)
        for (int c = 0; c < feasible[static_cast<size_t>(i)].count; ++c) {
          const double t = feasible[static_cast<size_t>(i)].start[static_cast<size_t>(c)];
          if (t > move.duration) tries[n++] = t;
        }
    std::sort(tries.begin() + 1, tries.begin() + static_cast<std::ptrdiff_t>(n));
    // Only the first try (the slowest minimum) keeps joints at their own minimum time: the
    // later ones are longer than every known joint's. The tries overwrite the minima.
    std::array<double, kDof> own{};
    for (size_t k = 0; k < kDof; ++k) own[k] = known[k] ? move.joints[k].duration() : -1;
    int blocker = -1;
    for (size_t c = 0; c < n; ++c) {
      const double T = tries[c];
      blocker = -1;
      for (int i = 0; i < kDof && blocker < 0; ++i) {
        const auto k = static_cast<size_t>(i);
        if (c == 0 && own[k] == T) continue;     // its minimum-time profile, still in place
        if (atRest(from[k]) && atRest(to[k])) {  // the closed-form double S, stretched
          auto s = SCurveProfile::withDuration(from[k].position, to[k].position, T, limits[k]);
          if (s) {
            move.joints[k] = JerkProfile::fromSCurve(*s);
            continue;
          }
        }
        auto p = by_scan ? JerkProfile::withDurationByScan(from[k], to[k], T, limits[k], &scans[k])
                         : JerkProfile::withDuration(from[k], to[k], T, limits[k], &scans[k]);
        if (p)
          move.joints[k] = *p;
        else
          blocker = i;
      }
      if (blocker < 0) {
        if (c > 0) {
          for (int i = 0; i < kDof; ++i)  // the joint whose interval starts at T set it
            for (int m = 0; m < feasible[static_cast<size_t>(i)].count; ++m)
              if (feasible[static_cast<size_t>(i)].start[static_cast<size_t>(m)] == T)
                move.leading_joint = i;
        }
        move.duration = T;
        return -1;
      }
    }
    return blocker;
  }
};

/// The plan, with the joints timed by JerkProfile's closed form or (`by_scan`) by its scan.
Result<StateMove> plan(const RobotModel& model, const StateMoveRequest& r, bool by_scan) {
  if (!(r.speed > 0 && r.speed <= 1))
    return fail(fmt::format("state move: speed must be a fraction in (0, 1], got {}", r.speed));
  std::array<KinematicState, kDof> from{}, to{};
  std::array<ProfileLimits, kDof> limits{};
  for (int i = 0; i < kDof; ++i) {
    const JointLimits& l = model.limits(i);
    for (const auto& [what, st] : {std::pair{"start", &r.from}, std::pair{"target", &r.to}}) {
      const double q = st->q[i];
      if (!std::isfinite(q) || !std::isfinite(st->qd[i]) || !std::isfinite(st->qdd[i]))
        return fail(fmt::format("state move: {} of {} is not finite", what, jointName(model, i)));
      if (q < l.min - 1e-12 || q > l.max + 1e-12)
        return fail(fmt::format(
            "state move: the {} of {} at {:.6g} rad ({:.4f} deg) is outside its limits [{:.4f}, "
            "{:.4f}] deg",
            what, jointName(model, i), q, q * kRadToDeg, l.min * kRadToDeg, l.max * kRadToDeg));
    }
    const auto k = static_cast<size_t>(i);
    from[k] = {r.from.q[i], r.from.qd[i], r.from.qdd[i]};
    to[k] = {r.to.q[i], r.to.qd[i], r.to.qdd[i]};
    const double s = r.speed;
    limits[k] = {l.max_velocity * s, l.max_acceleration * s * s, l.max_jerk * s * s * s};
  }

  // Every joint's minimum time and the starts of its feasible duration intervals: first only
  // for the joints that can set the common duration (Joints::sparse), then, if the common
  // duration is not simply the slowest minimum, for all.
  StateMove move;
  Joints j(from, to, limits, by_scan, move);
  if (by_scan) {
    PICKPLACE_CHECK(j.all(model));
  } else {
    PICKPLACE_CHECK(j.sparse(model));
  }
  int blocker = j.synchronise();
  if (blocker >= 0 && !j.complete()) {
    PICKPLACE_CHECK(j.all(model));
    blocker = j.synchronise();
  }
  if (blocker >= 0)
    return fail(ErrorKind::Limit,
                fmt::format("state move: no common duration: {} cannot take any duration from "
                            "{:.6g} s on that the other joints can",
                            jointName(model, blocker), move.duration));
  for (int i = 0; i < kDof; ++i)
    PICKPLACE_CHECK(checkPositionRange(model, i, move.joints[static_cast<size_t>(i)]));
  return move;
}

}  // namespace

Result<StateMove> planStateMove(const RobotModel& model, const StateMoveRequest& request) {
  return plan(model, request, false);
}

Result<StateMove> planStateMoveByScan(const RobotModel& model, const StateMoveRequest& request) {
  return plan(model, request, true);
}

}  // namespace pickplace
