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

namespace {
/// m: how far beyond the closest approach so far a second look measures (what it may pass over).
constexpr double kRecheckReach = 0.005;
/// m: covered stretches whose bound lies this little above the closest approach are looked at
/// again (the rounding of the distances, far below it).
constexpr double kTieSlack = 1e-6;
}  // namespace

struct CollisionPass::State {
  State(const Plan& plan, bool each_sample)
      : arm(plan.task.robot, cellOf(plan.task), plan.task.tool_geometry,
            {.table_tolerance = plan.task.checks.table_clearance,
             .object_tolerance = plan.task.checks.support_distance}),
        every_sample(each_sample) {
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

  /// The gripper actions done by t: a release leaves the object where the tool let it go.
  void doActionsUntil(const Plan& plan, double t) {
    const auto& actions = plan.gripper_timeline.actions;
    const int now = plan.gripper_timeline.lastDoneAt(t, done);
    for (int a = done + 1; a <= now; ++a) {
      const GripperAction& action = actions[static_cast<size_t>(a)];
      if (action.releases()) {
        X_WG[static_cast<size_t>(action.object)] = action.X_WG;
        arm.setObjectPose(action.object, action.X_WG);
      }
    }
    done = now;
  }

  /// Back to the objects' poses at the start, for a second pass through the plan.
  void undoActions(const Plan& plan) {
    for (size_t i = 0; i < plan.task.objects.size(); ++i) {
      X_WG[i] = plan.task.objects[i].X_WG;
      arm.setObjectPose(static_cast<int>(i), X_WG[i]);
    }
    done = -1;
  }

  /// What a check reads of sample k: from the samples' cache (the pass over the blocks), or
  /// evaluated on their own (the second look at covered stretches, which would otherwise fill
  /// a chunk of the cache for a few samples far apart).
  struct At {
    size_t k = 0;
    double t = 0;
    int stage = 0;
    JointVector q = JointVector::Zero();
    Pose X_WT = Pose::Identity();
    double gripper = 1;
  };
  static At cached(const PlanSamples& samples, size_t k) {
    const TrajectorySample& s = samples[k];
    return {k, s.t, samples.stage(k), s.q, s.X_WT, samples.gripper(k)};
  }
  /// The same with the link frames computed into `frames` (the check then uses them).
  At evaluated(const PlanSamples& samples, size_t k) {
    const Plan& plan = samples.plan();
    At at{k,
          samples.time(k),
          plan.sample_times.stage(k),
          samples.joints(k),
          Pose::Identity(),
          samples.gripperAt(k)};
    computeLinkFrames(plan.task.robot, at.q, frames);
    at.X_WT = frames.tcp();
    return at;
  }

  /// What is held, gripped and where the fingers are at a sample (after doActionsUntil).
  struct Held {
    int held = -1;
    Pose X_TO = Pose::Identity();
    int gripped = -1;
    double gripper_closed = 1;
  };
  Held heldAt(const Plan& plan, const At& at, bool lined_up = true) const {
    const auto& actions = plan.gripper_timeline.actions;
    Held h;
    if (done >= 0) {
      h.held = actions[static_cast<size_t>(done)].held;
      h.X_TO = actions[static_cast<size_t>(done)].X_TO;
    }
    const CheckSettings& checks = plan.task.checks;
    h.gripped = h.held >= 0 || !lined_up
                    ? -1
                    : linedUpObject(X_WG, at.X_WT, checks.attach_distance, checks.attach_angle);
    h.gripper_closed = at.gripper;
    return h;
  }

  /// Checks a sample with the cell cutoff and the arm-against-itself cutoff given; the report's
  /// closest approach and the hits recorded. `frames_ready`: `frames` hold the sample's link
  /// frames already (evaluated).
  void checkSample(const Plan& plan, const At& at, const Held& h, double cutoff, double self_cutoff,
                   bool frames_ready = false) {
    if (!frames_ready) computeLinkFrames(plan.task.robot, at.q, frames);
    const Pose X_WG_held = frames.tcp() * h.X_TO;
    query = ArmQuery{};
    query.held = h.held;
    query.gripped = h.gripped;
    query.gripper_closed = h.gripper_closed;
    query.X_WG_held = h.held >= 0 ? &X_WG_held : nullptr;
    query.distance_cutoff = cutoff;
    query.self_distance_cutoff = self_cutoff;
    // Only the least distances and the hits count here: a pair that cannot be the least is
    // bounded, not measured (the same least distances, hits and depths as measuring each,
    // which the check of every sample, the reference in tests, still does).
    query.distances_as_bounds = !every_sample;
    arm.check(frames, query, result);
    query.X_WG_held = nullptr;
    const int stage = at.stage;
    const double t = at.t;
    for (const ArmHit& hit : result.hits) record(hit, stage, t);
    if (!result.hits.empty() && !first_sample) first_sample = at.k;
    // The closest approach to the cell (the arm against itself is measured for contact only);
    // the earliest of equal ones, as the samples come in time order.
    if (result.clearance < clearance.distance_m ||
        (result.clearance == clearance.distance_m && t < clearance.t_s)) {
      clearance.distance_m = result.clearance;
      clearance.part = arm.partLabel(result.clearance_part);
      clearance.obstacle = arm.bodyName(result.clearance_body);
      clearance.t_s = t;
      clearance.stage = stage;
    }
  }

  ArmCollisionChecker arm;
  bool every_sample;
  std::vector<Pose> X_WG;  ///< where the objects are now
  int done = -1;           ///< the last gripper action done
  std::vector<PlanCollision> collisions;
  std::map<std::tuple<int, ArmPart::Kind, int, CellBody::Kind, int>, size_t> index;
  std::optional<size_t> first_sample;
  PlanClearance clearance;
  LinkFrames frames;
  ArmQuery query;
  ArmCheckResult result;
  size_t next = 0;  ///< the next sample to check: those before it are checked or covered
  /// How many samples past a check its cutoff is chosen to cover (grows while the margins do).
  size_t horizon = 8;
  /// Samples [begin, end) a check's margin covered: nothing there touches, and the closest
  /// approach there is at least `lower` [m]. Kept where that may be below the final one.
  struct Covered {
    size_t begin, end;
    double lower;
  };
  std::vector<Covered> covered;
  std::vector<double> reach;  ///< scratch: the bound from a checked sample to each after it
};

CollisionPass::CollisionPass(const Plan& plan, Sampling sampling)
    : state_(std::make_unique<State>(plan, sampling == Sampling::EverySample)) {}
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

void CollisionPass::run(const PlanSamples& samples, SampleRange range) {
  const Plan& plan = samples.plan();
  State& s = *state_;
  const size_t n = samples.size();
  constexpr size_t kMaxHorizon = 256;
  for (size_t k = std::max(range.begin, s.next); k < range.end; k = s.next) {
    s.next = k + 1;
    const State::At at = State::cached(samples, k);
    s.doActionsUntil(plan, at.t);
    const State::Held h = s.heldAt(plan, at);
    const double held_reach = s.arm.heldReach(h.held, h.X_TO);
    // How far the arm may move from here to each later sample of this range with the same
    // gripper state (the sum of the per-step bounds: the path need not be straight), as far as
    // the horizon; the cutoffs are chosen to cover that far.
    s.reach.clear();
    double ahead = 0;
    for (size_t j = k + 1; j < n && j <= k + s.horizon; ++j) {
      ahead += s.arm.displacementBound(samples[j - 1].q, samples[j].q, held_reach);
      s.reach.push_back(ahead);
      if (j + 1 >= range.end || s.every_sample) break;
      if (plan.gripper_timeline.lastDoneAt(samples[j].t, s.done) != s.done) break;
      // A change of what is held or of the fingers ends the stretch; so does the end of the
      // object the tool was lined up on (it counted for nothing here). One it comes to line up
      // on does not: it counted here, so the margin only errs on the safe side.
      const State::Held at_j = s.heldAt(plan, State::cached(samples, j), h.gripped >= 0);
      if (at_j.held != h.held || at_j.gripper_closed != h.gripper_closed) break;
      if (h.gripped >= 0 && at_j.gripped != h.gripped) break;
    }
    // The cell as far as the closest approach so far (the report's clearance) plus the motion
    // needs; the arm against itself only as far as the motion needs.
    const double cover = 2 * ahead;
    s.checkSample(plan, at, h, s.clearance.distance_m + cover, cover);
    if (s.reach.empty() || !s.result.hits.empty()) continue;
    const double margin = motionMargin(s.result, s.arm.options(), s.query);
    // The samples the margin covers, and the motion through them: the last one covered is
    // checked next, from where the margin is measured again.
    size_t last = k;
    while (last - k < s.reach.size() && s.reach[last - k] < margin) ++last;
    s.horizon = std::clamp<size_t>(2 * std::max<size_t>(last - k, 1), 2, kMaxHorizon);
    if (last > k + 1) {
      s.next = last;
      const double lower =
          std::min(s.result.clearance, s.query.distance_cutoff) - s.reach[last - k - 2];
      if (lower <= s.clearance.distance_m + kTieSlack) {
        s.covered.push_back({k + 1, last, lower});
      }
      continue;
    }
    if (last == k + 1) continue;  // the line to the next sample is covered
    // The line to the next sample, halved as its margins need; the next sample is checked in
    // its own turn.
    const SegmentCheck line = checkSegment(s.arm, plan.task.robot, s.query, h.X_TO, samples[k].q,
                                           samples[k + 1].q, &s.result, SegmentEnd::LeftToCaller);
    if (line.free) continue;
    const double t = samples[k].t + line.s * (samples[k + 1].t - samples[k].t);
    const int stage = samples.stage(k);
    for (const ArmHit& hit : line.at.hits) s.record(hit, stage, t);
    if (!s.first_sample) s.first_sample = k;
  }
}

void CollisionPass::finish(const PlanSamples& samples) {
  const Plan& plan = samples.plan();
  State& s = *state_;
  // The covered samples whose lower bound lies below the closest approach found: checked now,
  // so the report's closest approach is the least over every sample.
  const double found = s.clearance.distance_m;
  s.undoActions(plan);
  for (const State::Covered& c : s.covered) {
    // 1 um of slack: a sample may tie with the closest approach (the earliest of equal ones
    // is reported), and a pair without a closed form is measured by FCL's GJK only to its
    // tolerance (1e-9 m; docs/collision.md, "A tie, explained").
    if (c.lower > found + kTieSlack) continue;
    // Within the stretch, by the same bound: the samples after a check that stay farther than
    // the closest approach so far are passed over (the gripper state is the stretch's own).
    // The samples evaluated on their own: the joints alone where only the bound is walked.
    for (size_t k = c.begin; k < c.end;) {
      const State::At at = s.evaluated(samples, k);
      s.doActionsUntil(plan, at.t);
      const State::Held h = s.heldAt(plan, at);
      const double cutoff = s.clearance.distance_m + kRecheckReach;
      s.checkSample(plan, at, h, cutoff, 0, true);
      const double here = std::min(s.result.clearance, cutoff);
      const double held_reach = s.arm.heldReach(h.held, h.X_TO);
      double moved = 0;
      size_t next = k + 1;
      JointVector before = at.q;
      for (; next < c.end; ++next) {
        const JointVector q = samples.joints(next);
        moved += s.arm.displacementBound(before, q, held_reach);
        before = q;
        if (here - moved <= s.clearance.distance_m + kTieSlack) break;
      }
      k = next;
    }
  }
  s.covered.clear();
}

}  // namespace pickplace
