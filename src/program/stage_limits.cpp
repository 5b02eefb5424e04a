// Which limit binds where along each move (stage_limits.hpp).
#include "program/stage_limits.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace pickplace {
namespace {

/// Within this fraction of its value a limit binds: the samples of a profile at its limit
/// read 1 to rounding, a bound phase of a time-optimal line within its 0.999 margin.
constexpr double kBinds = 0.995;

/// A limit: what (none, a joint's velocity, acceleration or jerk, the TCP speed) and whose.
struct Binding {
  enum class Kind : unsigned char { None, Velocity, Acceleration, Jerk, TcpSpeed };
  Kind kind = Kind::None;
  int joint = -1;
  bool operator==(const Binding&) const = default;
};

std::string label(const RobotModel& model, const Binding& b) {
  if (b.kind == Binding::Kind::TcpSpeed) return "TCP speed";
  const std::string& name = model.joint(b.joint).name;
  const std::string joint = name.empty() ? fmt::format("joint {}", b.joint + 1) : name;
  const char* quantity = b.kind == Binding::Kind::Velocity       ? "velocity"
                         : b.kind == Binding::Kind::Acceleration ? "acceleration"
                                                                 : "jerk";
  return fmt::format("{} {}", joint, quantity);
}

/// A stage's limits as its samples are compared with them: per joint the velocity,
/// acceleration and jerk limits its step scales to (infinite where a limit does not apply or
/// is not set: it never binds).
struct StageBounds {
  std::array<double, kDof> velocity{}, acceleration{}, jerk{};
  bool line = false;
};

StageBounds boundsOf(const RobotModel& model, const Step& step) {
  constexpr double kNever = std::numeric_limits<double>::infinity();
  const auto usable = [](double limit) {
    return limit > 0 && std::isfinite(limit) ? limit : kNever;
  };
  StageBounds b;
  b.line = step.kind == StageKind::Lin;
  const double scale = b.line ? 1.0 : step.joint.speed;
  const bool jerk = !b.line && step.joint.profile == ProfileType::SCurve;
  for (int i = 0; i < kDof; ++i) {
    const JointLimits& l = model.limits(i);
    const auto k = static_cast<size_t>(i);
    b.velocity[k] = usable(l.max_velocity * scale);
    b.acceleration[k] = usable(l.max_acceleration * scale * scale);
    b.jerk[k] = jerk ? usable(l.max_jerk * scale * scale * scale) : kNever;
  }
  return b;
}

/// The binding limit at sample k of a stage planned by `step` (Kind::None: none binds).
Binding bindingAt(const PlanSamples& samples, const Step& step, const StageBounds& bounds,
                  size_t k) {
  const TrajectorySample& s = samples[k];
  double best = kBinds;
  Binding binding;
  // An infinite limit gives 0 (or NaN for an infinite value): never at least kBinds.
  auto consider = [&](double value, double limit, int joint, Binding::Kind kind) {
    const double fraction = std::abs(value) / limit;
    if (fraction >= best) best = fraction, binding = {kind, joint};
  };
  for (int i = 0; i < kDof; ++i) {
    const auto k_i = static_cast<size_t>(i);
    consider(s.qd[i], bounds.velocity[k_i], i, Binding::Kind::Velocity);
    consider(s.qdd[i], bounds.acceleration[k_i], i, Binding::Kind::Acceleration);
    consider(s.qddd[i], bounds.jerk[k_i], i, Binding::Kind::Jerk);
  }
  if (bounds.line && binding.kind == Binding::Kind::None) {
    // The TCP speed over the step into this sample (a line's cruise is straight and uniform).
    const TrajectorySample& before = samples[k - 1];
    const double dt = s.t - before.t;
    if (dt > 0 && step.linear.speed > 0) {
      const double speed = (s.X_WT.translation() - before.X_WT.translation()).norm() / dt;
      if (speed >= kBinds * step.linear.speed) binding.kind = Binding::Kind::TcpSpeed;
    }
  }
  return binding;
}

}  // namespace

struct StageLimitPass::State {
  std::vector<Stage>& stages;
  std::vector<Binding> open;  ///< the span each stage has open
};

StageLimitPass::StageLimitPass(std::vector<Stage>& stages)
    : state_(std::make_unique<State>(State{stages, std::vector<Binding>(stages.size())})) {
  for (Stage& stage : stages) stage.limited_by.clear();
}
StageLimitPass::~StageLimitPass() = default;

void StageLimitPass::run(const PlanSamples& samples, SampleRange range) {
  const Plan& plan = samples.plan();
  const RobotModel& model = plan.task.robot;
  std::vector<Stage>& stages = state_->stages;
  int bounds_stage = -1;  // the stage `bounds` are of
  StageBounds bounds;
  for (size_t k = range.begin; k < range.end; ++k) {
    const int stage_k = samples.stage(k);
    const auto index = static_cast<size_t>(stage_k);
    if (index >= stages.size() || index >= plan.steps.size()) continue;
    Stage& stage = stages[index];
    const Step& step = plan.steps[index];
    if (step.kind != StageKind::Ptp && step.kind != StageKind::Lin) continue;
    // A stage's first sample is the boundary: its acceleration is the move before's end.
    if (k == 0 || samples.stage(k - 1) != stage_k) continue;
    if (bounds_stage != stage_k) {
      bounds = boundsOf(model, step);
      bounds_stage = stage_k;
    }
    const Binding binding = bindingAt(samples, step, bounds, k);
    const double t = samples[k].t;
    Binding& open = state_->open[index];
    if (binding.kind != Binding::Kind::None && binding == open) {
      stage.limited_by.back().to_s = t;
      continue;
    }
    open = binding;
    if (binding.kind != Binding::Kind::None)
      stage.limited_by.push_back({label(model, binding), t, t});
  }
}

}  // namespace pickplace
