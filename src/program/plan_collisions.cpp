// The planner's collision pass: the arm's collision model (collision/arm_collision.hpp) at every
// sample and the continuous line check (collision/checker.hpp) to the next sample, with the
// gripper timeline's held object and the objects where the timeline leaves them.
#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <tuple>

#include "pickplace/collision/checker.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"
#include "program/message_format.hpp"
#include "program/plan_checks.hpp"

namespace pickplace {

struct CollisionPass::State {
  explicit State(const Plan& plan)
      : arm(plan.task.robot, cellOf(plan.task), plan.task.tool_geometry,
            {.table_tolerance = plan.task.checks.table_clearance,
             .object_tolerance = plan.task.checks.support_distance}) {
    for (const ObjectSpec& object : plan.task.objects) X_WG.push_back(object.X_WG);
  }

  void record(const ArmHit& hit, int stage, double t) {
    auto [entry, first] = index.try_emplace(
        {stage, hit.part.kind, hit.part.index, hit.body.kind, hit.body.index}, collisions.size());
    if (first) {
      collisions.push_back({stage, arm.partLabel(hit.part), arm.bodyName(hit.body),
                            arm.bodyLabel(hit.body), t, t, hit.penetration, t});
      return;
    }
    PlanCollision& c = collisions[entry->second];
    c.last_t_s = std::max(c.last_t_s, t);
    if (hit.penetration > c.depth_m) {
      c.depth_m = hit.penetration;
      c.t_s = t;
    }
  }

  ArmCollisionChecker arm;
  std::vector<Pose> X_WG;  ///< where the objects are now
  int done = -1;           ///< the last gripper action done
  std::vector<PlanCollision> collisions;
  std::map<std::tuple<int, ArmPart::Kind, int, CellBody::Kind, int>, size_t> index;
  std::optional<size_t> first_sample;
  PlanClearance clearance;
  LinkFrames frames;
  ArmCheckResult result;
};

CollisionPass::CollisionPass(const Plan& plan) : state_(std::make_unique<State>(plan)) {}
CollisionPass::~CollisionPass() = default;

const std::vector<PlanCollision>& CollisionPass::collisions() const {
  return state_->collisions;
}
std::optional<size_t> CollisionPass::firstSample() const {
  return state_->first_sample;
}
const PlanClearance& CollisionPass::clearance() const {
  return state_->clearance;
}

std::string CollisionPass::sentence(const Plan& plan, size_t i) const {
  const PlanCollision& c = state_->collisions[i];
  const Stage& stage = plan.stages[static_cast<size_t>(c.stage)];
  return hitSentence(stage.context, c.part, c.body, c.depth_m, c.t_s, stage.name, c.first_t_s);
}

void CollisionPass::run(const Plan& plan, SampleRange range) {
  State& s = *state_;
  const auto& actions = plan.gripper_timeline.actions;
  const CheckSettings& checks = plan.task.checks;
  for (size_t k = range.begin; k < range.end; ++k) {
    const TrajectorySample& sample = plan.samples[k];
    // The gripper actions done by now: a release leaves the object where the tool let it go.
    const int done = plan.gripper_timeline.lastDoneAt(sample.t, s.done);
    for (int a = s.done + 1; a <= done; ++a) {
      const GripperAction& action = actions[static_cast<size_t>(a)];
      if (action.releases()) {
        s.X_WG[static_cast<size_t>(action.object)] = action.X_WG;
        s.arm.setObjectPose(action.object, action.X_WG);
      }
    }
    s.done = done;
    const int held = done >= 0 ? actions[static_cast<size_t>(done)].held : -1;
    const Pose X_TO = done >= 0 ? actions[static_cast<size_t>(done)].X_TO : Pose::Identity();
    computeLinkFrames(plan.task.robot, sample.q, s.frames);
    const Pose& X_WT = s.frames.tcp();
    const Pose X_WG_held = X_WT * X_TO;
    ArmQuery query;
    query.held = held;
    query.gripped =
        held >= 0 ? -1 : linedUpObject(s.X_WG, X_WT, checks.attach_distance, checks.attach_angle);
    query.gripper_closed = plan.gripper.empty() ? 1.0 : plan.gripper[k];
    query.X_WG_held = held >= 0 ? &X_WG_held : nullptr;
    const bool has_next = k + 1 < plan.samples.size();
    const double bound = has_next ? s.arm.displacementBound(sample.q, plan.samples[k + 1].q,
                                                            s.arm.heldReach(held, X_TO))
                                  : 0.0;
    // The cell as far as the closest approach so far (the report's clearance) or the motion to
    // the next sample needs; the arm against itself only as far as the motion needs.
    query.distance_cutoff = std::max(s.clearance.distance_m, 2 * bound);
    query.self_distance_cutoff = 2 * bound;
    s.arm.check(s.frames, query, s.result);
    const int stage = plan.stage_of_sample[k];
    for (const ArmHit& hit : s.result.hits) s.record(hit, stage, sample.t);
    if (!s.result.hits.empty() && !s.first_sample) s.first_sample = k;
    // The closest approach to the cell (the arm against itself is measured for contact only).
    if (s.result.clearance < s.clearance.distance_m) {
      s.clearance.distance_m = s.result.clearance;
      s.clearance.part = s.arm.partLabel(s.result.clearance_part);
      s.clearance.obstacle = s.arm.bodyName(s.result.clearance_body);
      s.clearance.t_s = sample.t;
      s.clearance.stage = stage;
    }
    if (!has_next || !s.result.hits.empty()) continue;
    // The line to the next sample: free when the margin here exceeds how far the arm can move.
    if (motionMargin(s.result, s.arm.options(), query) > bound) continue;
    query.X_WG_held = nullptr;
    // The next sample is checked in its own turn.
    const SegmentCheck line =
        checkSegment(s.arm, plan.task.robot, query, X_TO, sample.q, plan.samples[k + 1].q,
                     &s.result, SegmentEnd::LeftToCaller);
    if (line.free) continue;
    const double t = sample.t + line.s * (plan.samples[k + 1].t - sample.t);
    for (const ArmHit& hit : line.at.hits) s.record(hit, stage, t);
    if (!s.first_sample) s.first_sample = k;
  }
}

}  // namespace pickplace
