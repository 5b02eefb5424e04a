// Program -> Plan: expansion of tasks into stages, planning on the motion library, sampling, and
// the checks run as passes over the samples (plan_checks.cpp) with the gripper timeline
// (gripper_timeline.cpp).
#include "pickplace/program/planner.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "pickplace/core/rotation.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"
#include "pickplace/kinematics/ik.hpp"
#include "pickplace/motion/cartesian_move.hpp"
#include "pickplace/motion/joint_move.hpp"
#include "program/message_format.hpp"
#include "program/plan_blends.hpp"
#include "program/plan_checks.hpp"
#include "program/plausibility.hpp"
#include "program/ptp_routing.hpp"
#include "program/stage_limits.hpp"

namespace pickplace {
namespace {

/// "the place is out of reach by 12 mm", or "the place: invalid pose: ..." (no "is" before a
/// noun).
std::string unsolved(const std::string& description, const IkResult& result) {
  const bool invalid = result.diagnostics.failure == IkFailure::InvalidPose;
  return invalid ? fmt::format("{}: {}", description, result.describe())
                 : fmt::format("{} is {}", description, result.describe());
}

Step makeStep(StageKind kind, std::string name, const std::string& context, int task) {
  Step step;
  step.kind = kind;
  step.name = std::move(name);
  step.context = context;
  step.task = task;
  return step;
}

/// The stage as people read it in messages: "task 1 (pick cube), stage 'above pick'".
std::string where(const Step& step) {
  return fmt::format("{}, stage '{}'", step.context, step.name);
}

/// A planning failure of stage `stage` (0-based index of `step` in the expanded program), at
/// time `t` [s] when known: the sentence starts with where(step), the location has the fields.
tl::unexpected<Error> failAt(ErrorKind kind, const Step& step, int stage, const std::string& why,
                             double t = std::numeric_limits<double>::quiet_NaN()) {
  ErrorLocation location;
  location.task = step.task;
  location.step = step.program_step;
  location.stage = stage;
  location.stage_name = step.name;
  location.time_s = t;
  return fail(kind, fmt::format("{}: {}", where(step), why), std::move(location));
}

struct Planner {
  const TaskFile& task;
  const RobotModel& model;
  IkSolver ik;
  double dt;
  Plan plan;
  std::vector<int> segment_stage;  ///< stage index of each trajectory segment
  PtpRouting routing;              ///< colliding joint moves go around (ptp_routing.hpp)

  PlanOptions options;

  Planner(const TaskFile& task_in, double dt_in, const PlanOptions& options_in)
      : task(task_in),
        model(task_in.robot),
        ik(task_in.robot),
        dt(dt_in),
        plan{.task = task_in},
        routing(task_in),
        options(options_in) {}

  /// Index of the stage being planned (run() pushes it when its move is done).
  int currentStage() const { return static_cast<int>(plan.stages.size()); }
  Result<JointVector> solveTarget(const Step& step, const JointVector& q) const;
  Result<void> planPtp(const Step& step, JointVector& q, Stage& stage);
  Result<void> planLin(const Step& step, JointVector& q);
  Result<void> run(std::vector<Step> steps);
  void sample();
  Result<void> check();
  Result<void> failOnCollision(const CollisionPass& pass);
};

Result<JointVector> Planner::solveTarget(const Step& step, const JointVector& q) const {
  const Target& target = step.target;
  if (target.kind == Target::Kind::Joints) {
    if (!model.withinLimits(target.q, 1e-12)) {
      return failAt(ErrorKind::Limit, step, currentStage(),
                    fmt::format("{} lies outside the joint limits", target.description));
    }
    return target.q;
  }
  const IkResult result = ik.solveAll(target.X_WT, q);
  if (target.branch) {
    const IkSolution* best = nullptr;
    for (const IkSolution& s : result) {
      if (!s.within_limits || !s.has_branch || !(s.branch == *target.branch)) continue;
      if (best == nullptr || jointDistance(s.q, q) < jointDistance(best->q, q)) best = &s;
    }
    if (best == nullptr) {
      const bool failed = result.diagnostics.failure != IkFailure::None;
      const std::string why =
          failed ? result.describe() : "not reachable within the joint limits on that branch";
      return failAt(failed ? result.errorKind() : ErrorKind::Limit, step, currentStage(),
                    fmt::format("{} has no solution on branch {}: {}", target.description,
                                branchLabel(*target.branch), why));
    }
    return best->q;
  }
  const IkSolution* best = nearestSolution(result, q);
  if (best == nullptr) {
    return failAt(result.errorKind(), step, currentStage(), unsolved(target.description, result));
  }
  return best->q;
}

Result<void> Planner::planPtp(const Step& step, JointVector& q, Stage& stage) {
  auto goal = solveTarget(step, q);
  if (!goal) return tl::unexpected(goal.error());
  if ((*goal - q).cwiseAbs().maxCoeff() < 1e-12) return {};  // already there: an empty stage
  JointMoveRequest request;
  request.from = q;
  request.to = *goal;
  request.profile = step.joint.profile;
  request.speed = step.joint.speed;
  if (step.joint.profile == ProfileType::Lspb && step.joint.blend) {
    // The report's rule, blend = f T: the shortest T that keeps every joint within its limits
    // (V = dq / (T (1 - f)) <= v, A = V / (f T) <= a).
    const double f = *step.joint.blend;
    const double s = step.joint.speed;
    double duration = 0;
    for (int i = 0; i < kDof; ++i) {
      const double dq = std::abs(request.to[i] - request.from[i]);
      if (dq == 0) continue;
      const double v = model.limits(i).max_velocity * s;
      const double a = model.limits(i).max_acceleration * s * s;
      duration = std::max({duration, dq / (v * (1 - f)), std::sqrt(dq / (a * f * (1 - f)))});
    }
    request.duration = duration;
    request.blend = f * duration;
  }
  auto move = planJointMove(model, request);
  if (!move) return failAt(move.error().kind, step, currentStage(), move.error().message);
  if (!move->warnings.empty()) {
    return failAt(ErrorKind::Limit, step, currentStage(), move->warnings.front().message);
  }
  auto routed = routing.route(step, *move);
  if (!routed) return failAt(routed.error().kind, step, currentStage(), routed.error().message);
  std::vector<JointMove> moves;
  std::vector<PathMove> paths;
  if (*routed) {
    stage.routed_around = (*routed)->around;
    stage.routed_waypoints = (*routed)->waypoints;
    moves = std::move((*routed)->moves);
    paths = std::move((*routed)->paths);
  } else {
    moves.push_back(std::move(*move));
  }
  q = moves.empty() ? paths.back().end() : moves.back().end();
  auto append = [&](auto&& m) -> Result<void> {
    segment_stage.push_back(static_cast<int>(plan.stages.size()));
    if (auto ok = plan.trajectory.append(std::move(m), step.name); !ok) {
      return failAt(ok.error().kind, step, currentStage(), ok.error().message);
    }
    return {};
  };
  for (PathMove& p : paths) PICKPLACE_CHECK(append(std::move(p)));
  for (JointMove& m : moves) PICKPLACE_CHECK(append(std::move(m)));
  return {};
}

Result<void> Planner::planLin(const Step& step, JointVector& q) {
  const Pose from = forwardKinematics(model, q);
  const Pose& to = step.target.X_WT;
  if ((to.translation() - from.translation()).norm() < 1e-9 &&
      rotationAngleBetween(from.linear(), to.linear()) < 1e-9) {
    return {};  // already there
  }
  // An unreachable end is said as such before the line is tried.
  const IkResult end = ik.solveAll(to, q);
  if (nearestSolution(end, q) == nullptr) {
    return failAt(end.errorKind(), step, currentStage(), unsolved(step.target.description, end));
  }
  CartesianMoveRequest request;
  request.from = from;
  request.to = to;
  request.start = q;
  request.profile = step.linear.profile;
  request.limits.speed = step.linear.speed;
  request.limits.acceleration = step.linear.acceleration;
  request.limits.rotation_speed = step.linear.rotation_speed;
  request.sample_period = std::max(dt, kLineIkPeriod);
  auto move = planCartesianMove(model, ik, request);
  if (!move) {
    return failAt(move.error().kind, step, currentStage(),
                  fmt::format("the line to {}: {}", step.target.description, move.error().message));
  }
  // The end configuration is on the branch the line says it ends on (the start's, the wrist
  // flipped where it passed the wrist singularity).
  const JointVector q_end = move->end();
  const IkResult at_end = ik.solveAll(forwardKinematics(model, q_end), q_end);
  for (const IkSolution& s : at_end) {
    if (s.has_branch && jointDistance(s.q, q_end) < 1e-12 && !(s.branch == move->endBranch())) {
      return failAt(ErrorKind::Singularity, step, currentStage(),
                    fmt::format("the line starts on branch {} and ends on {}",
                                branchLabel(move->branch()), branchLabel(s.branch)));
    }
  }
  const Pose reached = forwardKinematics(model, q_end);
  if ((reached.translation() - to.translation()).norm() > 1e-6 ||
      rotationAngleBetween(reached.linear(), to.linear()) > 1e-6) {
    return failAt(ErrorKind::Unreachable, step, currentStage(),
                  fmt::format("the line ends {} from {}",
                              mm((reached.translation() - to.translation()).norm()),
                              step.target.description));
  }
  for (const std::string& warning : move->warnings()) {
    plan.report.warnings.push_back(fmt::format("{}: {}", where(step), warning));
  }
  plan.report.ik_solves += move->ikSolves();
  q = q_end;
  segment_stage.push_back(static_cast<int>(plan.stages.size()));
  if (auto ok = plan.trajectory.append(std::move(*move), step.name); !ok) {
    return failAt(ok.error().kind, step, currentStage(), ok.error().message);
  }
  return {};
}

Result<void> Planner::run(std::vector<Step> steps) {
  JointVector q = task.home;
  plan.dt = dt;
  for (size_t index = 0; index < steps.size(); ++index) {
    const Step& step = steps[index];
    Stage stage;
    stage.name = step.name;
    stage.kind = step.kind;
    stage.task = step.task;
    stage.context = step.context;
    stage.object = step.object;
    stage.start_s = plan.trajectory.empty() ? 0.0 : plan.trajectory.duration();
    const size_t segments_before = plan.trajectory.segments().size();
    switch (step.kind) {
      case StageKind::Ptp:
        if (auto ok = planPtp(step, q, stage); !ok) return ok;
        break;
      case StageKind::Lin:
        if (auto ok = planLin(step, q); !ok) return ok;
        break;
      case StageKind::Grip:
      case StageKind::Release:
      case StageKind::Wait:
        if (step.duration > 0) {
          segment_stage.push_back(static_cast<int>(plan.stages.size()));
          if (auto ok = plan.trajectory.appendHold(q, step.duration, step.name); !ok) {
            return failAt(ok.error().kind, step, currentStage(), ok.error().message);
          }
        }
        break;
    }
    stage.end_s = plan.trajectory.empty() ? 0.0 : plan.trajectory.duration();
    const bool moved = (step.kind == StageKind::Ptp || step.kind == StageKind::Lin) &&
                       plan.trajectory.segments().size() > segments_before;
    if (moved && index > 0 && plan.stages.back().zone_m > 0) {
      BlendedPair pair{steps[index - 1], step, plan.stages.back(), stage, where(steps[index - 1])};
      if (auto ok = blendLastMove(model, dt, plan.trajectory, pair, plan.report.warnings); !ok) {
        return failAt(ok.error().kind, step, currentStage(), ok.error().message);
      }
    } else if (!moved && index > 0) {
      plan.stages.back().zone_m = 0;  // nothing to blend into: the arm stops there
    }
    stage.zone_m = moved ? plannedZone(steps, index) : 0;
    if (step.kind == StageKind::Grip || step.kind == StageKind::Release) {
      routing.gripperAction(step, q);
      GripperEvent event;
      event.kind =
          step.kind == StageKind::Grip ? GripperEvent::Kind::Close : GripperEvent::Kind::Open;
      event.start_s = stage.start_s;
      event.end_s = stage.end_s;
      event.stage = static_cast<int>(plan.stages.size());
      event.object = step.object;
      plan.events.push_back(event);
    }
    plan.stages.push_back(stage);
  }
  if (plan.trajectory.empty()) {
    segment_stage.push_back(std::max(0, static_cast<int>(plan.stages.size()) - 1));
    if (auto ok = plan.trajectory.appendHold(q, 0.0, "start"); !ok) return ok;
  }
  plan.steps = std::move(steps);
  return {};
}

void Planner::sample() {
  const auto& segments = plan.trajectory.segments();
  SampleTimes& times = plan.sample_times;
  times = SampleTimes{};
  const auto point = [&](size_t index, double t) {
    times.addPoint(t, static_cast<int>(index), segment_stage[index]);
  };
  for (size_t i = 0; i < segments.size(); ++i) {
    // A segment owns the time from its start to the next one's start (a blended segment starts
    // while the one before it still runs: the overlap is sampled once, in the later segment).
    const double t0 = segments[i].start_time;
    const double t1 = i + 1 < segments.size() ? segments[i + 1].start_time : segments[i].endTime();
    // The end of a blend (the previous move's end) is a sample too: its stage ends there.
    double blend_end = -1;
    if (i > 0 && segments[i].overlap > 0) blend_end = segments[i - 1].endTime();
    if (i == 0) point(i, t0);
    // Grid points strictly inside the segment, then its end: every boundary is a sample.
    for (auto k = static_cast<long>(std::floor(t0 / dt)) + 1;; ++k) {
      const double t = static_cast<double>(k) * dt;
      if (blend_end > t0 + 1e-9 && blend_end < t1 - 1e-9 && blend_end <= t + 1e-9) {
        point(i, blend_end);
        blend_end = -1;
        if (std::abs(t - times.lastTime()) <= 1e-9) continue;
      }
      if (t >= t1 - 1e-9) break;
      if (t <= t0 + 1e-9) continue;
      times.addGridPoint(k, dt, static_cast<int>(i), segment_stage[i]);
    }
    if (t1 > t0 || i == 0) {
      if (i + 1 < segments.size()) {
        // A blend's start: the later segment, whose state adds the earlier one's. The boundary
        // belongs to the stage that starts there.
        times.addPoint(t1, static_cast<int>(segments[i + 1].overlap > 0 ? i + 1 : i),
                       segment_stage[i + 1]);
      } else if (t1 > t0) {
        point(i, t1);
      }
    }
  }
  // Stages without a segment of their own (zero duration) and sample ranges of every stage.
  const size_t n = times.size();
  size_t cursor = 0;
  for (Stage& stage : plan.stages) {
    cursor = std::max(cursor, std::min(times.countBefore(stage.start_s - 1e-9), n - 1));
    stage.first_sample = static_cast<int>(cursor);
    const size_t through_end = times.countAtOrBefore(stage.end_s + 1e-9);
    stage.last_sample = static_cast<int>(std::max(cursor, through_end > 0 ? through_end - 1 : 0));
  }
}

/// A plan that collides: the first collision found (in time order of first contact), said as
/// the simulator says it, with the task, the stage and the time of its deepest point.
Result<void> Planner::failOnCollision(const CollisionPass& pass) {
  const std::vector<PlanCollision>& found = pass.collisions();
  if (options.collisions_out) *options.collisions_out = found;
  size_t first = 0;
  for (size_t i = 1; i < found.size(); ++i) {
    if (found[i].first_t_s < found[first].first_t_s) first = i;
  }
  const PlanCollision& c = found[first];
  const Step& step = plan.steps[static_cast<size_t>(c.stage)];
  ErrorLocation location;
  location.task = step.task;
  location.step = step.program_step;
  location.stage = c.stage;
  location.stage_name = step.name;
  location.time_s = c.t_s;
  std::string message = pass.sentence(plan, first);
  if (found.size() > 1) {
    message += fmt::format(" ({} more contact{} in the plan)", found.size() - 1,
                           found.size() == 2 ? "" : "s");
  }
  return fail(ErrorKind::Collision, message, std::move(location));
}

/// The gripper timeline, then the passes over the samples (plan_checks.hpp), one block after
/// another: the first failure in time is the one reported, at one sample the joint limits
/// before the table.
Result<void> Planner::check() {
  plan.gripper_timeline =
      gripperTimeline(plan.events, tcpAtEventEnds(plan), task.objects, task.checks);
  // After the timeline: the samples' gripper comes from it.
  const PlanSamples samples(plan, PlanSamples::Manipulability::Kept);
  const size_t n = samples.size();
  PlanReport& report = plan.report;
  report.min_table_clearance = std::numeric_limits<double>::infinity();
  PathKinematics path;
  LimitPeaks peaks;
  StageLimitPass stage_limits(plan.stages);
  std::optional<CollisionPass> collisions;
  if (options.check_collisions) {
    collisions.emplace(plan, options.collision_check_every_sample
                                 ? CollisionPass::Sampling::EverySample
                                 : CollisionPass::Sampling::ByMargin);
  }
  // A contact with colliding_plan_out set: the other checks go on, the plan is handed out.
  bool collided = false;
  // One chunk of the samples' cache: a block is evaluated once for all the passes.
  constexpr size_t kBlock = PlanSamples::kChunk;
  for (SampleRange block{0, 0}; block.begin < n; block.begin = block.end) {
    block.end = std::min(n, block.begin + kBlock);
    computePathKinematics(samples, block, path);
    const std::optional<SampleFailure> limits = checkJointLimits(samples, block, peaks);
    const std::optional<SampleFailure> table =
        checkTable(samples, block, report.min_table_clearance);
    const std::optional<SampleFailure>& first =
        table && (!limits || table->sample < limits->sample) ? table : limits;
    if (collisions) collisions->run(samples, block);
    const std::optional<size_t> contact = collisions ? collisions->firstSample() : std::nullopt;
    // A limit or the table found at the same moment keeps its own sentence ("goes 10.0 mm below
    // the table top"): the contact found on the line into that sample is the same event.
    if (!collided && contact && (!first || *contact + 1 < first->sample)) {
      collided = true;
      if (!options.colliding_plan_out) {
        // The first failure is a collision: the rest of the plan for the whole list, then fail.
        for (SampleRange rest{block.end, 0}; rest.begin < n; rest.begin = rest.end) {
          rest.end = std::min(n, rest.begin + kBlock);
          collisions->run(samples, rest);
        }
        return failOnCollision(*collisions);
      }
    }
    if (first) {
      if (collisions && options.collisions_out) *options.collisions_out = collisions->collisions();
      const int stage = samples.stage(first->sample);
      return failAt(first->kind, plan.steps[static_cast<size_t>(stage)], stage, first->why,
                    samples.time(first->sample));
    }
    stage_limits.run(samples, block);
  }
  if (collisions && !collided) {
    collisions->finish(samples);
    report.clearance = collisions->clearance();
    if (options.collisions_out) options.collisions_out->clear();
  }
  report.peak_speed_fraction = peaks.speed_fraction;
  report.peak_acceleration_fraction = peaks.acceleration_fraction;
  report.min_manipulability = path.min_manipulability;
  report.min_manipulability_t = path.min_manipulability_t;
  report.min_manipulability_stage = path.min_manipulability_stage;
  for (std::string& warning : nearSingularWarnings(plan, path)) {
    report.warnings.push_back(std::move(warning));
  }
  report.tcp_path_length = path.tcp_path_length;
  report.cycle_time_s = plan.trajectory.duration();
  if (collided) {
    report.collisions = collisions->collisions();
    const PlanCollision& first =
        *std::min_element(report.collisions.begin(), report.collisions.end(),
                          [](const auto& a, const auto& b) { return a.first_t_s < b.first_t_s; });
    // In contact: the clearance is 0, at the first contact found.
    report.clearance = {0.0, first.part, first.obstacle, first.first_t_s, first.stage};
    Result<void> failure = failOnCollision(*collisions);
    *options.colliding_plan_out = std::move(plan);
    return failure;
  }
  return {};
}

}  // namespace

Result<std::vector<Step>> expandProgram(const TaskFile& task) {
  if (task.explicit_program) return task.program;
  std::map<std::string, Pose> where_is;
  for (const auto& object : task.objects) where_is[object.name] = object.X_WG;
  std::vector<Step> steps;
  for (size_t i = 0; i < task.tasks.size(); ++i) {
    const PickPlaceTask& t = task.tasks[i];
    const int index = static_cast<int>(i);
    const std::string context = fmt::format("task {} ({})", i + 1, t.name);
    ErrorLocation location;
    location.task = index;
    if (!where_is.count(t.object)) {
      return fail(ErrorKind::BadInput,
                  fmt::format("{}: there is no object '{}'", context, t.object), location);
    }
    const Pose X_pick = where_is.at(t.object);
    Pose X_place = t.X_WG_place;
    if (!t.on.empty()) {
      if (!where_is.count(t.on)) {
        return fail(ErrorKind::BadInput,
                    fmt::format("{}: there is no object '{}' to place on", context, t.on),
                    location);
      }
      X_place = where_is.at(t.on) * t.X_WG_place;
    }
    auto add = [&](StageKind kind, std::string name) -> Step& {
      steps.push_back(makeStep(kind, std::move(name), context, index));
      steps.back().joint = t.joint;
      steps.back().linear = t.linear;
      steps.back().zone = t.zone;  // planned only where a move follows (plannedZone)
      return steps.back();
    };
    // One end of the task, `end` ("pick", "place") in the stage names and target labels: above
    // the pose (the pose itself without an approach distance), down to it, the gripper step,
    // back up.
    auto addEnd = [&](const Pose& X, double approach, const char* end, StageKind gripper,
                      const char* gripper_stage, double gripper_time) {
      add(StageKind::Ptp, fmt::format("above {}", end)).target =
          approach > 0 ? Target::pose(approachPose(X, approach),
                                      fmt::format("the approach point above the {}", end))
                       : Target::pose(X, fmt::format("the {} pose", end));
      if (approach > 0) {
        add(StageKind::Lin, fmt::format("approach {}", end)).target =
            Target::pose(X, fmt::format("the {} pose", end));
      }
      Step& step = add(gripper, gripper_stage);
      step.object = t.object;
      step.duration = gripper_time;
      if (approach > 0) {
        add(StageKind::Lin, fmt::format("depart {}", end)).target = Target::pose(
            approachPose(X, approach), fmt::format("the depart point above the {}", end));
      }
    };
    addEnd(X_pick, t.approach_pick, "pick", StageKind::Grip, "grip", task.motion.gripper.close);
    for (size_t v = 0; v < t.via.size(); ++v) {
      Step& via = add(StageKind::Ptp, "via");
      via.name = t.via.size() == 1 ? "via" : fmt::format("via {}", v + 1);
      via.target = t.via[v];
    }
    addEnd(X_place, t.approach_place, "place", StageKind::Release, "release",
           task.motion.gripper.open);
    where_is[t.object] = X_place;
  }
  Step home = makeStep(StageKind::Ptp, "home", "return home", -1);
  home.joint = task.motion.joint;
  home.target = Target::joints(task.home, "the home pose");
  steps.push_back(home);
  return steps;
}

Result<Plan> planProgram(const TaskFile& task, const PlanOptions& options) {
  const double dt = options.dt > 0 ? options.dt : task.motion.dt;
  if (!(dt >= kMinSampleTime && dt <= kMaxSampleTime)) {
    return fail(fmt::format("the sample time must lie in [{:g}, {:g}] s, got {:g}", kMinSampleTime,
                            kMaxSampleTime, dt));
  }
  auto steps = expandProgram(task);
  if (!steps) return tl::unexpected(steps.error());
  Planner planner(task, dt, options);
  // A value that looks like a unit slip is a warning of the plan, and the note of a failure it
  // likely caused (a 60 m tool is "out of reach" otherwise, with no word on why).
  const std::vector<std::string> implausible = plausibilityWarnings(task, *steps);
  planner.plan.report.warnings = implausible;
  const auto noted = [&](Error error) {
    if (!implausible.empty()) error.message += "; note: " + implausible.front();
    return tl::unexpected(std::move(error));
  };
  if (auto ok = planner.run(std::move(*steps)); !ok) return noted(ok.error());
  const double cycle = planner.plan.trajectory.empty() ? 0.0 : planner.plan.trajectory.duration();
  if (cycle / dt > kMaxPlanSamples) {
    Error error{ErrorKind::Limit,
                fmt::format("the cycle of {:.3f} s sampled every {:g} s would take {:.0f} "
                            "samples, more than the cap of {:.0f}: a longer sample time "
                            "(motion.dt), shorter waits or faster moves",
                            cycle, dt, cycle / dt, kMaxPlanSamples),
                {}};
    error.location.field = "motion.dt";
    return noted(std::move(error));
  }
  planner.sample();
  if (auto ok = planner.check(); !ok) return noted(ok.error());
  return std::move(planner.plan);
}

}  // namespace pickplace
