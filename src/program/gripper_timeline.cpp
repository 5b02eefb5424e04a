// The gripper timeline: the attach rule applied once, event by event, to the objects of a plan.
#include "pickplace/program/gripper_timeline.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "pickplace/core/units.hpp"
#include "pickplace/program/world.hpp"
#include "program/message_format.hpp"

namespace pickplace {
namespace {

/// The close of `action` (nothing held): attaches by the rule or says why it cannot.
void close(const World& world, const CheckSettings& checks, GripperAction& action) {
  const Pose& X_WT = action.X_WT;
  const std::string& named = action.event.object;
  int found = -1;
  if (!named.empty()) {
    const int i = world.find(named);
    if (i >= 0 && world.canAttach(i, X_WT)) {
      found = i;
    } else if (i >= 0) {
      action.outcome = GripOutcome::OutOfTolerance;
      action.object = i;
      action.why = fmt::format(
          "the gripper closes on nothing: '{}' is {} from the TCP and turned {:.1f} deg from "
          "it (tolerance {}, {:.1f} deg)",
          named, mm(world.distance(i, X_WT)), world.angle(i, X_WT) * kRadToDeg,
          mm(checks.attach_distance), checks.attach_angle * kRadToDeg);
      return;
    }
  } else {
    found = world.objectAtTcp(X_WT);
  }
  if (found < 0) {
    const int nearest = world.nearestObject(X_WT);
    action.object = nearest;
    action.outcome = nearest < 0 ? GripOutcome::NoObjects : GripOutcome::NothingInReach;
    action.why = nearest < 0 ? std::string("the gripper closes on nothing: there are no objects")
                             : fmt::format(
                                   "the gripper closes on nothing: the nearest object, "
                                   "'{}', is {} from the TCP",
                                   world.object(nearest).name, mm(world.distance(nearest, X_WT)));
    return;
  }
  action.outcome = GripOutcome::Attached;
  action.object = found;
  action.X_WG = world.pose(found);
  action.held = found;
  action.X_TO = X_WT.inverse() * world.pose(found);
}

}  // namespace

std::string_view gripOutcomeName(GripOutcome outcome) {
  switch (outcome) {
    case GripOutcome::Attached:
      return "attached";
    case GripOutcome::AlreadyHolding:
      return "already_holding";
    case GripOutcome::OutOfTolerance:
      return "out_of_tolerance";
    case GripOutcome::NothingInReach:
      return "nothing_in_reach";
    case GripOutcome::NoObjects:
      return "no_objects";
    case GripOutcome::Released:
      return "released";
    case GripOutcome::NothingHeld:
      return "nothing_held";
  }
  return "nothing_held";
}

int GripperTimeline::lastDoneAt(double t) const {
  const auto done =
      std::upper_bound(actions.begin(), actions.end(), t, [](double time, const GripperAction& a) {
        return time + GripperTimeline::kTimeSlack < a.event.end_s;
      });
  return static_cast<int>(done - actions.begin()) - 1;
}

int GripperTimeline::heldAt(double t) const {
  const int done = lastDoneAt(t);
  return done >= 0 ? actions[static_cast<size_t>(done)].held : -1;
}

const Pose& GripperTimeline::graspAt(double t) const {
  static const Pose kNone = Pose::Identity();
  const int done = lastDoneAt(t);
  return done >= 0 ? actions[static_cast<size_t>(done)].X_TO : kNone;
}

GripperTimeline gripperTimeline(const std::vector<GripperEvent>& events,
                                const std::vector<Pose>& X_WT_end,
                                const std::vector<ObjectSpec>& objects,
                                const CheckSettings& checks) {
  World world(objects, checks);
  GripperTimeline timeline;
  timeline.actions.reserve(events.size());
  int held = -1;
  Pose X_TO = Pose::Identity();
  for (size_t i = 0; i < events.size(); ++i) {
    GripperAction action;
    action.event = events[i];
    action.X_WT = X_WT_end[i];
    const bool closing = action.event.kind == GripperEvent::Kind::Close;
    action.closed_start = closing ? 0.0 : 1.0;
    action.closed_end = closing ? 1.0 : 0.0;
    action.held = held;
    action.X_TO = X_TO;
    if (closing && held >= 0) {
      action.outcome = GripOutcome::AlreadyHolding;
      action.object = held;
      action.why =
          fmt::format("the gripper closes again while holding '{}'", world.object(held).name);
    } else if (closing) {
      close(world, checks, action);
    } else if (held < 0) {
      action.outcome = GripOutcome::NothingHeld;
      action.why = "the gripper opens with nothing held";
    } else {
      action.outcome = GripOutcome::Released;
      action.object = held;
      action.X_WG = action.X_WT * X_TO;
      world.setPose(held, action.X_WG);
      action.held = -1;
      action.X_TO = Pose::Identity();
    }
    if (action.object >= 0) {
      action.distance = world.distance(action.object, action.X_WT);
      action.angle = world.angle(action.object, action.X_WT);
    }
    held = action.held;
    X_TO = action.X_TO;
    timeline.actions.push_back(std::move(action));
  }
  return timeline;
}

}  // namespace pickplace
