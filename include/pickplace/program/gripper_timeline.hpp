#pragma once
// The gripper timeline of a plan: when the gripper closes and opens, what each close attaches
// (or why it attaches nothing), when the held object is let go and where it ends, and how far
// the gripper is closed at any time. It is the one place the attach rule lives: computed once
// per plan (planProgram stores it in Plan::gripper_timeline) and read by the planner's checks,
// the simulator and, through the plan JSON, the studio page.
//
// The rule: a close attaches, at its end, the object whose grasp frame lies within
// checks.attach_distance of the TCP with grasp z within checks.attach_angle of tool z: the
// named object if the grip names one, else the nearest such object. A close while holding
// changes nothing; an open lets the held object go where the tool leaves it (X_WT * X_TO).
#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "pickplace/collision/cell.hpp"
#include "pickplace/core/types.hpp"
#include "pickplace/program/task.hpp"

namespace pickplace {

/// A gripper action the program asks for: a grip (close) or a release (open) stage.
struct GripperEvent {
  enum class Kind : std::uint8_t { Close, Open };
  Kind kind = Kind::Close;
  double start_s = 0;  ///< the gripper starts to move
  double end_s = 0;    ///< fully closed / open
  int stage = 0;       ///< index into Plan::stages
  std::string object;  ///< the object meant, may be empty
};

/// What a gripper event does to the objects.
enum class GripOutcome : std::uint8_t {
  Attached,        ///< close: `object` now moves with the tool
  AlreadyHolding,  ///< close while holding `object`: nothing changes
  OutOfTolerance,  ///< close: the named `object` is too far from the TCP or turned from it
  NothingInReach,  ///< close: no object within the tolerances (or the named one is unknown)
  NoObjects,       ///< close: the cell has no objects
  Released,        ///< open: `object` stays where the tool leaves it
  NothingHeld,     ///< open with nothing held
};
/// "attached" | "already_holding" | "out_of_tolerance" | "nothing_in_reach" | "no_objects" |
/// "released" | "nothing_held".
std::string_view gripOutcomeName(GripOutcome outcome);

/// One gripper event and what it does.
struct GripperAction {
  GripperEvent event;
  GripOutcome outcome = GripOutcome::NothingHeld;
  Pose X_WT = Pose::Identity();  ///< the TCP when the gripper has closed / opened (event.end_s)
  /// The object concerned (index into the task's objects): the one attached, released or still
  /// held (AlreadyHolding), the one named (OutOfTolerance), the nearest (NothingInReach); -1
  /// for none.
  int object = -1;
  /// From the TCP to that object's grasp frame [m] and between tool z and grasp z [rad] at
  /// event.end_s; NaN without an object.
  double distance = std::numeric_limits<double>::quiet_NaN();
  double angle = std::numeric_limits<double>::quiet_NaN();
  /// Attached: the object's grasp frame in the world where it was picked up; Released: where
  /// it ends. Identity otherwise.
  Pose X_WG = Pose::Identity();
  /// The object held once the event is done (-1 for none) and its grasp frame in the tool
  /// frame, fixed when it was attached (identity when nothing is held).
  int held = -1;
  Pose X_TO = Pose::Identity();
  /// A close that attaches nothing or an open with nothing held: why, as a sentence
  /// ("the gripper closes on nothing: the nearest object, 'cube', is 41.2 mm from the TCP");
  /// empty otherwise.
  std::string why;
  /// How far the gripper is closed (0 open .. 1 closed) as the event starts and ends; it moves
  /// linearly in between.
  double closed_start = 0;
  double closed_end = 0;

  bool attaches() const { return outcome == GripOutcome::Attached; }
  bool releases() const { return outcome == GripOutcome::Released; }
};

struct GripperTimeline {
  std::vector<GripperAction> actions;  ///< one per event, in time order

  /// Slack on the event times [s]: the events end on stage boundaries, which are samples and
  /// simulation steps.
  static constexpr double kTimeSlack = 1e-12;

  /// The last action done by time t [s] (event.end_s <= t), -1 before the first.
  int lastDoneAt(double t) const;
  /// The same, searching forward from `done`, the last action done at an earlier time (for
  /// passes through time in order, once per sample).
  int lastDoneAt(double t, int done) const {
    while (static_cast<size_t>(done + 1) < actions.size() &&
           actions[static_cast<size_t>(done + 1)].event.end_s <= t + kTimeSlack) {
      ++done;
    }
    return done;
  }
  /// 0 open .. 1 closed at t: the last done action's closed_end (0 before any), linear from
  /// closed_start to closed_end while the next one moves; `done` = lastDoneAt(t).
  double closedAt(double t) const { return closedAt(t, lastDoneAt(t)); }
  double closedAt(double t, int done) const {
    double closed = done >= 0 ? actions[static_cast<size_t>(done)].closed_end : 0.0;
    if (static_cast<size_t>(done + 1) < actions.size()) {
      const GripperAction& next = actions[static_cast<size_t>(done + 1)];
      const double t0 = next.event.start_s, t1 = next.event.end_s;
      if (t >= t0 - kTimeSlack && t1 > t0) {
        const double u = std::clamp((t - t0) / (t1 - t0), 0.0, 1.0);
        closed = next.closed_start + (next.closed_end - next.closed_start) * u;
      }
    }
    return closed;
  }
  /// The object held at t, -1 for none; graspAt(t) is its X_TO (identity for none).
  int heldAt(double t) const;
  const Pose& graspAt(double t) const;
};

/// The timeline of `events` (in time order) with the TCP X_WT_end[i] at events[i].end_s, for
/// the objects where the task puts them. @pre X_WT_end.size() == events.size().
GripperTimeline gripperTimeline(const std::vector<GripperEvent>& events,
                                const std::vector<Pose>& X_WT_end,
                                const std::vector<ObjectSpec>& objects,
                                const CheckSettings& checks);

}  // namespace pickplace
