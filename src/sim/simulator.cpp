#include "pickplace/sim/simulator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include "pickplace/collision/arm_collision.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"
#include "pickplace/program/world.hpp"
#include "program/message_format.hpp"

namespace pickplace {
namespace {

struct Box {
  Vector3 centre;
  Rotation axes;
  Vector3 half;
};

Box boxOf(const ObjectSpec& object, const Pose& X_WG, double shrink) {
  Box box;
  box.centre = X_WG * Vector3(0, 0, object.size.z() / 2);
  box.axes = X_WG.linear();
  box.half = (object.size / 2 - Vector3::Constant(shrink)).cwiseMax(0.0);
  return box;
}

bool inside(const Box& box, const Vector3& p_W) {
  const Vector3 p = box.axes.transpose() * (p_W - box.centre);
  return (p.cwiseAbs() - box.half).maxCoeff() < 0;
}

class Simulator {
 public:
  Simulator(const Plan& plan, const SimOptions& options)
      : plan_(plan),
        model_(plan.task.robot),
        checks_(plan.task.checks),
        world_(plan.task.objects, plan.task.checks, plan.task.table_z),
        arm_(plan.task.robot, cellOf(plan.task), plan.task.tool_geometry,
             {.table_tolerance = plan.task.checks.table_clearance,
              .object_tolerance = plan.task.checks.support_distance}) {
    run_.dt = options.dt > 0 ? options.dt : plan.dt;
    record_ = options.record_samples;
  }

  Run run();

 private:
  void add(SimEvent::Kind kind, double t, int stage, std::string object, std::string message) {
    SimEvent event{t, kind, std::move(object), std::move(message), stage, {}, 0, 0};
    if (kind == SimEvent::Kind::Violation) run_.violations.push_back(event);
    if (kind == SimEvent::Kind::Warning) ++run_.warnings;
    run_.events.push_back(std::move(event));
  }
  /// A violation once per kind, object and stage (not on every step it lasts).
  void violation(const std::string& kind, double t, int stage, const std::string& object,
                 std::string message) {
    if (!reported_.insert({kind, object, stage}).second) return;
    add(SimEvent::Kind::Violation, t, stage, object, std::move(message));
  }
  std::string where(int stage) const {
    const Stage& s = plan_.stages[static_cast<size_t>(stage)];
    return fmt::format("{}, stage '{}'", s.context, s.name);
  }
  void close(const GripperAction& action);
  void open(const GripperAction& action);
  void checkStep(double t, int stage, const Pose& X_WT);
  void checkArm(double t, int stage, double gripper, const LinkFrames& frames, const Pose& X_WT);

  const Plan& plan_;
  const RobotModel& model_;
  CheckSettings checks_;
  World world_;
  Run run_;
  bool record_ = true;
  int held_ = -1;
  Pose X_TO_ = Pose::Identity();  ///< the held object's grasp frame in the tool frame
  std::set<std::tuple<std::string, std::string, int>> reported_;
  ArmCollisionChecker arm_;
  ArmCheckResult arm_result_;
  ArmCheckResult self_result_;
  std::vector<Pose> poses_;
  /// A hit once per part, body and stage: where its events are and how deep it went.
  struct PartHit {
    size_t event = 0, violation = 0;
    double first_t = 0, last_t = 0, deepest_t = 0, deepest = 0;
  };
  std::map<std::tuple<ArmPart::Kind, int, CellBody::Kind, int, int>, PartHit> part_hits_;
};

/// The gripper has closed: the timeline says what it holds now, or why nothing.
void Simulator::close(const GripperAction& action) {
  const GripperEvent& event = action.event;
  const int stage = event.stage;
  const double t = event.end_s;
  if (action.outcome == GripOutcome::AlreadyHolding) {
    add(SimEvent::Kind::Warning, t, stage, world_.object(action.object).name,
        fmt::format("{}: {}", where(stage), action.why));
    return;
  }
  if (!action.attaches()) {  // a grip on nothing: names the object only when the grip does
    violation("grip", t, stage,
              action.outcome == GripOutcome::OutOfTolerance ? event.object : std::string(),
              fmt::format("{}: {}", where(stage), action.why));
    return;
  }
  const int found = action.object;
  for (int above : world_.objectsOn(found)) {
    add(SimEvent::Kind::Warning, t, stage, world_.object(above).name,
        fmt::format("{}: '{}' is picked from under '{}', which is left unsupported", where(stage),
                    world_.object(found).name, world_.object(above).name));
  }
  held_ = action.held;
  X_TO_ = action.X_TO;
  add(SimEvent::Kind::Attach, t, stage, world_.object(found).name,
      fmt::format("'{}' attached to the tool ({} from the TCP)", world_.object(found).name,
                  mm(action.distance)));
}

/// The gripper has opened: the timeline says where the held object stays.
void Simulator::open(const GripperAction& action) {
  const GripperEvent& event = action.event;
  const int stage = event.stage;
  const double t = event.end_s;
  if (!action.releases()) {
    add(SimEvent::Kind::Warning, t, stage, event.object,
        fmt::format("{}: {}", where(stage), action.why));
    return;
  }
  const int i = action.object;
  world_.setPose(i, action.X_WG);
  arm_.setObjectPose(i, world_.pose(i));
  held_ = action.held;
  X_TO_ = action.X_TO;
  const std::string& name = world_.object(i).name;
  const Support support = world_.supportOf(i);
  switch (support.kind) {
    case Support::Kind::Table:
      add(SimEvent::Kind::Release, t, stage, name, fmt::format("'{}' released on the table", name));
      break;
    case Support::Kind::Object:
      add(SimEvent::Kind::Release, t, stage, name,
          fmt::format("'{}' released on '{}'", name, world_.object(support.object).name));
      break;
    case Support::Kind::None:
      add(SimEvent::Kind::Release, t, stage, name, fmt::format("'{}' released", name));
      add(SimEvent::Kind::Warning, t, stage, name,
          support.tilted ? fmt::format("{}: '{}' is released tilted: it does not stand level",
                                       where(stage), name)
          : std::isinf(support.gap)
              ? fmt::format("{}: '{}' is released with nothing under it", where(stage), name)
              : fmt::format("{}: '{}' is released unsupported: its bottom is {} {} the surface "
                            "below it",
                            where(stage), name, mm(std::abs(support.gap)),
                            support.gap > 0 ? "above" : "inside"));
      break;
  }
}

void Simulator::checkStep(double t, int stage, const Pose& X_WT) {
  const double clearance = 1e-6;
  const double margin = checks_.support_distance;
  if (plan_.task.table_z) {
    const double table = *plan_.task.table_z;
    if (X_WT.translation().z() < table - clearance) {
      violation("table", t, stage, "",
                fmt::format("{}: the TCP is {} below the table top at t = {:.3f} s", where(stage),
                            mm(table - X_WT.translation().z()), t));
    }
  }
  // The held object against the table and the resting objects is the collision model's
  // (checkArm): the held object is one of the arm's parts there.
  for (int j = 0; j < world_.size(); ++j) {
    if (j == held_) continue;
    const Box box = boxOf(world_.object(j), world_.pose(j), margin);
    if (inside(box, X_WT.translation())) {
      violation("tcp-collision", t, stage, world_.object(j).name,
                fmt::format("{}: the TCP is inside '{}' at t = {:.3f} s", where(stage),
                            world_.object(j).name, t));
    }
  }
}

/// The arm, the tool and the held object against the cell and the arm itself, with the
/// collision model's rules (collision/arm_collision.hpp), said as the planner says it.
void Simulator::checkArm(double t, int stage, double gripper, const LinkFrames& frames,
                         const Pose& X_WT) {
  if (held_ >= 0) arm_.setObjectPose(held_, world_.pose(held_));
  ArmQuery query;
  query.held = held_;
  if (held_ < 0) {
    std::vector<Pose>& X_WG = poses_;
    X_WG.resize(static_cast<size_t>(world_.size()));
    for (int j = 0; j < world_.size(); ++j) X_WG[static_cast<size_t>(j)] = world_.pose(j);
    query.gripped = linedUpObject(X_WG, X_WT, checks_.attach_distance, checks_.attach_angle);
  }
  query.gripper_closed = gripper;
  query.distance_cutoff = run_.arm_clearance.distance;
  query.self = false;  // the arm against the cell here: the clearance below is the cell's
  arm_.check(frames, query, arm_result_);
  if (arm_result_.clearance < run_.arm_clearance.distance) {
    run_.arm_clearance = {arm_result_.clearance, arm_.partLabel(arm_result_.clearance_part),
                          arm_.bodyName(arm_result_.clearance_body), t, stage};
  }
  // The arm against itself: hits only, measured no farther than contact.
  query.distance_cutoff = 0;
  query.self = true;
  arm_.check(frames, query, self_result_);
  for (const ArmCheckResult* result : {&arm_result_, &self_result_}) {
    for (const ArmHit& hit : result->hits) {
      if (result == &self_result_ && hit.body.kind != CellBody::Kind::Link) continue;
      const Stage& s = plan_.stages[static_cast<size_t>(stage)];
      auto [entry, first] = part_hits_.try_emplace(
          {hit.part.kind, hit.part.index, hit.body.kind, hit.body.index, stage});
      PartHit& h = entry->second;
      if (first) h.first_t = t;
      h.last_t = t;
      const bool deeper = first || hit.penetration > h.deepest;
      if (deeper) {
        h.deepest = hit.penetration;
        h.deepest_t = t;
      }
      if (first) {
        h.event = run_.events.size();
        h.violation = run_.violations.size();
        const bool named =
            hit.body.kind == CellBody::Kind::Object || hit.body.kind == CellBody::Kind::Obstacle;
        add(SimEvent::Kind::Violation, t, stage, named ? arm_.bodyName(hit.body) : "", "");
        run_.events[h.event].part = run_.violations[h.violation].part = arm_.partLabel(hit.part);
      }
      // The event and its copy in the violations: the contact so far (labels made once).
      for (SimEvent* e : {&run_.events[h.event], &run_.violations[h.violation]}) {
        e->depth = h.deepest;
        e->contact_to = h.last_t;
        if (deeper) {
          e->message = hitSentence(s.context, e->part, arm_.bodyLabel(hit.body), h.deepest,
                                   h.deepest_t, s.name, h.first_t);
        }
      }
    }
  }
}

Run Simulator::run() {
  // The step grid, plus every stage boundary.
  std::vector<double> times;
  const double duration = plan_.trajectory.duration();
  const double dt = run_.dt;
  for (long k = 0;; ++k) {
    const double t = static_cast<double>(k) * dt;
    if (t > duration + 1e-12) break;
    times.push_back(t);
  }
  for (const Stage& stage : plan_.stages) {
    times.push_back(stage.start_s);
    times.push_back(stage.end_s);
  }
  std::sort(times.begin(), times.end());
  std::vector<double> unique;
  for (double t : times) {
    if (unique.empty() || t - unique.back() > 1e-9) unique.push_back(t);
  }
  if (record_) run_.samples.reserve(unique.size());

  add(SimEvent::Kind::Start, 0, 0, "",
      fmt::format("{} objects, {} stages, cycle {:.3f} s", world_.size(), plan_.stages.size(),
                  duration));
  const std::vector<GripperAction>& actions = plan_.gripper_timeline.actions;
  size_t next_action = 0;
  bool started = false;  // the current gripper event has begun
  size_t stage = 0;
  LinkFrames frames;
  for (double t : unique) {
    // The stage t falls in: the later one at a boundary.
    while (stage + 1 < plan_.stages.size() && plan_.stages[stage + 1].start_s <= t + 1e-12) {
      ++stage;
    }
    const TrajectoryState state = plan_.trajectory.at(t);
    computeLinkFrames(model_, state.joints.q, frames);
    const Pose& X_WT = frames.tcp();
    // Gripper events: "close"/"open" when they begin, what the timeline says once complete.
    while (next_action < actions.size()) {
      const GripperAction& action = actions[next_action];
      const GripperEvent& event = action.event;
      const bool closing = event.kind == GripperEvent::Kind::Close;
      if (!started && event.start_s <= t + 1e-12) {
        add(closing ? SimEvent::Kind::Close : SimEvent::Kind::Open, event.start_s, event.stage,
            event.object, closing ? "the gripper closes" : "the gripper opens");
        started = true;
      }
      if (!started || event.end_s > t + 1e-12) break;
      if (closing) {
        close(action);
      } else {
        open(action);
      }
      started = false;
      ++next_action;
    }
    if (held_ >= 0) world_.setPose(held_, X_WT * X_TO_);
    const int stage_index = static_cast<int>(stage);
    checkStep(t, stage_index, X_WT);
    checkArm(t, stage_index, plan_.gripper_timeline.closedAt(t, static_cast<int>(next_action) - 1),
             frames, X_WT);
    if (record_) {
      run_.samples.push_back({t, state.joints.q, X_WT,
                              plan_.gripper_timeline.closedAt(t, static_cast<int>(next_action) - 1),
                              held_, stage_index});
    }
  }
  const int last_stage = std::max(0, static_cast<int>(plan_.stages.size()) - 1);
  if (held_ >= 0) {
    add(SimEvent::Kind::Warning, duration, last_stage, world_.object(held_).name,
        fmt::format("'{}' is still held at the end of the run", world_.object(held_).name));
  }
  for (int i = 0; i < world_.size(); ++i) {
    ObjectResult result;
    result.name = world_.object(i).name;
    result.size = world_.object(i).size;
    result.initial_pose = world_.object(i).X_WG;
    result.final_pose = world_.pose(i);
    if (i == held_) {
      result.resting_on = "held";
    } else {
      const Support support = world_.supportOf(i);
      result.resting_on = support.kind == Support::Kind::Table ? "table"
                          : support.kind == Support::Kind::Object
                              ? world_.object(support.object).name
                              : "";
    }
    run_.objects.push_back(result);
  }
  add(SimEvent::Kind::End, duration, last_stage, "",
      run_.violations.empty() ? fmt::format("the run completes: {} warning{}", run_.warnings,
                                            run_.warnings == 1 ? "" : "s")
                              : fmt::format("the run fails: {} violation{}", run_.violations.size(),
                                            run_.violations.size() == 1 ? "" : "s"));
  return std::move(run_);
}

}  // namespace

std::string_view simEventName(SimEvent::Kind kind) {
  switch (kind) {
    case SimEvent::Kind::Start:
      return "start";
    case SimEvent::Kind::Close:
      return "close";
    case SimEvent::Kind::Attach:
      return "attach";
    case SimEvent::Kind::Open:
      return "open";
    case SimEvent::Kind::Release:
      return "release";
    case SimEvent::Kind::Warning:
      return "warning";
    case SimEvent::Kind::Violation:
      return "violation";
    case SimEvent::Kind::End:
      return "end";
  }
  return "end";
}

Run simulate(const Plan& plan, const SimOptions& options) {
  Simulator simulator(plan, options);
  return simulator.run();
}

}  // namespace pickplace
