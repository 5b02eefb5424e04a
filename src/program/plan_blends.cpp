// Zones in the planner. See src/program/plan_blends.hpp.
#include "program/plan_blends.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "pickplace/motion/blend.hpp"
#include "program/message_format.hpp"

namespace pickplace {
namespace {

bool isMove(StageKind kind) {
  return kind == StageKind::Ptp || kind == StageKind::Lin;
}

/// The fraction of the joint velocity limits a move keeps: a PTP its speed override, a line
/// the full limits.
double velocityFraction(const Step& step) {
  return step.kind == StageKind::Ptp ? step.joint.speed : 1.0;
}

bool jerkLimited(const Step& step) {
  return step.kind == StageKind::Ptp && step.joint.profile == ProfileType::SCurve;
}

}  // namespace

double plannedZone(const std::vector<Step>& steps, size_t index) {
  if (index + 1 >= steps.size()) return 0;
  const Step& step = steps[index];
  if (!isMove(step.kind) || !isMove(steps[index + 1].kind)) return 0;
  return std::max(0.0, step.zone);
}

Result<void> blendLastMove(const RobotModel& model, double dt, Trajectory& trajectory,
                           BlendedPair pair, std::vector<std::string>& warnings) {
  const auto& segments = trajectory.segments();
  if (segments.size() < 2) return {};
  BlendRequest request;
  request.radius = pair.previous.zone_m;
  request.sample_period = dt;
  request.velocity_fraction =
      std::max(velocityFraction(pair.previous_step), velocityFraction(pair.next_step));
  request.check_jerk = jerkLimited(pair.previous_step) && jerkLimited(pair.next_step);
  PICKPLACE_TRY(const Blend blend,
                planBlend(model, segments[segments.size() - 2], segments.back(), request));
  const std::string zone = mm(request.radius);
  if (blend.overlap <= 0) {
    warnings.push_back(fmt::format("{}: the {} zone cannot be blended ({}): the arm stops there",
                                   pair.where, zone, blend.why));
    pair.previous.zone_m = 0;  // a fine point after all: the arm stops there
    return {};
  }
  PICKPLACE_CHECK(trajectory.blendWithPrevious(blend.overlap));
  // The next stage moves back by the overlap, its own duration unchanged.
  pair.next.start_s = trajectory.segments().back().start_time;
  pair.next.end_s = trajectory.duration();
  pair.previous.blend = StageBlend{pair.next.start_s, pair.previous.end_s, blend.reach};
  if (blend.bound != BlendBound::Zone) {
    warnings.push_back(fmt::format(
        "{}: the {} zone is shrunk to a blend of {:.3f} s (the zone allows {:.3f} s) that leaves "
        "the point by at most {}: {}",
        pair.where, zone, blend.overlap, blend.zone_overlap, mm(blend.reach), blend.why));
  }
  return {};
}

}  // namespace pickplace
