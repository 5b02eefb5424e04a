// The passes over a sampled plan (plan_checks.hpp).
#include "program/plan_checks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "pickplace/core/units.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"
#include "program/message_format.hpp"

namespace pickplace {
namespace {

/// Relative slack on velocity and acceleration limits (the profiles meet them to ~1e-12).
constexpr double kLimitSlack = 1e-6;

/// The lowest corner of object `object` held with grasp X_TO by the TCP at X_WT [m].
double lowestCorner(const ObjectSpec& object, const Pose& X_WT, const Pose& X_TO) {
  double low = std::numeric_limits<double>::infinity();
  for (const Vector3& p : boxCorners(object, X_WT * X_TO)) low = std::min(low, p.z());
  return low;
}

}  // namespace

std::vector<Pose> tcpAtEventEnds(const Plan& plan) {
  std::vector<Pose> X_WT;
  X_WT.reserve(plan.events.size());
  const PlanSamples samples(plan);
  for (const GripperEvent& event : plan.events) {
    const Stage& stage = plan.stages[static_cast<size_t>(event.stage)];
    X_WT.push_back(samples.evaluate(static_cast<size_t>(stage.last_sample)).X_WT);
  }
  return X_WT;
}

void computePathKinematics(const PlanSamples& samples, SampleRange range, PathKinematics& path) {
  for (size_t k = range.begin; k < range.end; ++k) {
    const TrajectorySample& s = samples[k];
    const double w = samples.manipulability(k);
    const auto stage = static_cast<size_t>(samples.stage(k));
    if (stage >= path.stage_min_manipulability.size()) {
      path.stage_min_manipulability.resize(stage + 1, std::numeric_limits<double>::infinity());
      path.stage_min_sample.resize(stage + 1, -1);
    }
    if (w < path.stage_min_manipulability[stage]) {
      path.stage_min_manipulability[stage] = w;
      path.stage_min_sample[stage] = static_cast<long>(k);
    }
    if (w < path.min_manipulability) {
      path.min_manipulability = w;
      path.min_manipulability_t = s.t;
      path.min_manipulability_stage = samples.stage(k);
    }
    if (k > 0) {
      path.tcp_path_length += (s.X_WT.translation() - samples[k - 1].X_WT.translation()).norm();
    }
  }
}

double typicalManipulability(const RobotModel& model) {
  std::mt19937_64 rng(20240611);
  std::vector<double> values;
  constexpr int kConfigurations = 256;
  values.reserve(kConfigurations);
  for (int n = 0; n < kConfigurations; ++n) {
    JointVector q;
    for (int i = 0; i < kDof; ++i) {
      const JointLimits& l = model.limits(i);
      q[i] =
          std::uniform_real_distribution<double>(std::max(l.min, -kPi), std::min(l.max, kPi))(rng);
    }
    values.push_back(manipulability(model, q));
  }
  std::nth_element(values.begin(), values.begin() + kConfigurations / 2, values.end());
  return values[kConfigurations / 2];
}

std::vector<std::string> nearSingularWarnings(const Plan& plan, const PathKinematics& path) {
  std::vector<std::string> warnings;
  const RobotModel& model = plan.task.robot;
  double typical = -1;  // computed when the first stage is low enough to need it
  const PlanSamples samples(plan);
  for (size_t stage = 0; stage < path.stage_min_sample.size(); ++stage) {
    const long k = path.stage_min_sample[stage];
    if (k < 0) continue;
    const double w = path.stage_min_manipulability[stage];
    if (typical < 0) typical = typicalManipulability(model);
    if (!(w < kNearSingularFraction * typical)) continue;
    // The joint that raises the manipulability most when it moves 1 degree either way: the
    // one to change (q5 at a wrist singularity, q3 stretched at the elbow).
    const auto at = static_cast<size_t>(k);
    const JointVector q_min = samples.joints(at);  // the joints alone: no FK needed here
    int joint = 0;
    double best_gain = -1;
    for (int i = 0; i < kDof; ++i) {
      for (const double step : {-kDegToRad, kDegToRad}) {
        JointVector q = q_min;
        q[i] += step;
        const double gain = manipulability(model, q) - w;
        if (gain > best_gain) {
          best_gain = gain;
          joint = i;
        }
      }
    }
    const Stage& st = plan.stages[stage];
    warnings.push_back(fmt::format(
        "{}, stage '{}': the path comes near a singularity at t = {:.3f} s (manipulability "
        "{:.3g} m^3, {:.2g}% of the arm's typical {:.3g} m^3; warned below {:g}%); joint {} ({}) "
        "moves it away fastest",
        st.context, st.name, samples.time(at), w, 100 * w / typical, typical,
        100 * kNearSingularFraction, joint + 1, model.joint(joint).name));
  }
  return warnings;
}

std::optional<SampleFailure> checkJointLimits(const PlanSamples& samples, SampleRange range,
                                              LimitPeaks& peaks) {
  const RobotModel& model = samples.plan().task.robot;
  const JointVector vmax = model.maxVelocities();
  const JointVector amax = model.maxAccelerations();
  for (size_t k = range.begin; k < range.end; ++k) {
    const TrajectorySample& s = samples[k];
    for (int i = 0; i < kDof; ++i) {
      const JointLimits& limits = model.limits(i);
      if (s.q[i] < limits.min - 1e-9 || s.q[i] > limits.max + 1e-9) {
        return SampleFailure{
            k, ErrorKind::Limit,
            fmt::format("joint {} ({}) reaches {:.2f} deg at t = {:.3f} s, outside its limits "
                        "[{:g}, {:g}] deg",
                        i + 1, model.joint(i).name, s.q[i] * kRadToDeg, s.t, limits.min * kRadToDeg,
                        limits.max * kRadToDeg)};
      }
      const double v = std::abs(s.qd[i]) / vmax[i];
      const double a = std::abs(s.qdd[i]) / amax[i];
      // "joint 2 (j2) moves at 181.0 deg/s at t = 1.234 s, above its limit 180 deg/s"
      const auto above = [&](const char* verb, double value, double limit, const char* unit) {
        return SampleFailure{k, ErrorKind::Limit,
                             fmt::format("joint {} ({}) {} at {:.1f} {} at t = {:.3f} s, above "
                                         "its limit {:g} {}",
                                         i + 1, model.joint(i).name, verb, value * kRadToDeg, unit,
                                         s.t, limit * kRadToDeg, unit)};
      };
      if (v > 1 + kLimitSlack) return above("moves", std::abs(s.qd[i]), vmax[i], "deg/s");
      if (a > 1 + kLimitSlack) {
        return above("accelerates", std::abs(s.qdd[i]), amax[i], "deg/s^2");
      }
      const auto ui = static_cast<size_t>(i);
      peaks.speed_fraction[ui] = std::max(peaks.speed_fraction[ui], v);
      peaks.acceleration_fraction[ui] = std::max(peaks.acceleration_fraction[ui], a);
    }
  }
  return std::nullopt;
}

std::optional<SampleFailure> checkTable(const PlanSamples& samples, SampleRange range,
                                        double& min_clearance) {
  const Plan& plan = samples.plan();
  if (!plan.task.table_z || range.begin >= range.end) return std::nullopt;
  const double table = *plan.task.table_z;
  const double below = table - plan.task.checks.table_clearance;
  const std::vector<ObjectSpec>& objects = plan.task.objects;
  const GripperTimeline& timeline = plan.gripper_timeline;
  // How deep `height` goes from sample k to the end of its stage [m] (past the range: FK).
  const auto deepest = [&](size_t k, auto&& height) {
    const Stage& stage = plan.stages[static_cast<size_t>(samples.stage(k))];
    double low = std::numeric_limits<double>::infinity();
    for (size_t j = k; j <= static_cast<size_t>(stage.last_sample); ++j) {
      low = std::min(low, height(samples[j].X_WT));
    }
    return table - low;
  };
  int done = timeline.lastDoneAt(samples[range.begin].t);
  for (size_t k = range.begin; k < range.end; ++k) {
    // A reference into the samples' cache: `deepest` reads on past it, so t is kept apart.
    const TrajectorySample& s = samples[k];
    const double t = s.t;
    const double tcp_z = s.X_WT.translation().z();
    if (tcp_z < below) {
      const auto tcpHeight = [](const Pose& X_WT) { return X_WT.translation().z(); };
      return SampleFailure{k, ErrorKind::Collision,
                           fmt::format("the TCP goes {} below the table top (from t = {:.3f} s)",
                                       mm(deepest(k, tcpHeight)), t)};
    }
    double lowest = tcp_z;
    done = timeline.lastDoneAt(s.t, done);
    if (done >= 0 && timeline.actions[static_cast<size_t>(done)].held >= 0) {
      const GripperAction& holding = timeline.actions[static_cast<size_t>(done)];
      const ObjectSpec& object = objects[static_cast<size_t>(holding.held)];
      const double low = lowestCorner(object, s.X_WT, holding.X_TO);
      if (low < below) {
        const auto heldHeight = [&](const Pose& X_WT) {
          return lowestCorner(object, X_WT, holding.X_TO);
        };
        return SampleFailure{
            k, ErrorKind::Collision,
            fmt::format("the held object '{}' goes {} below the table top (from t = {:.3f} s)",
                        object.name, mm(deepest(k, heldHeight)), t)};
      }
      lowest = std::min(lowest, low);
    }
    min_clearance = std::min(min_clearance, lowest - table);
  }
  return std::nullopt;
}

}  // namespace pickplace
