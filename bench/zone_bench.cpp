// Zones (issue 13): the default cycle with a 10 mm zone at every intermediate point beside the
// same cycle stopped at every point, at the same limits, in the same run. Counters: the cycle
// time [s] each plans, and on the blended one how much shorter it is than the stopped one
// (target >= 25 %). Planning time: target < 5 ms.
//
// Beside them, a lower bound on any blended cycle within the same zones at the same limits
// (`bound_cycle_s`, `best_shorter_pct`): outside the zones the lines are driven exactly, at no
// more than their speed and acceleration; between the exact parts every joint moves under its
// own velocity and acceleration limits from the line's state at one end to the other's
// (time-optimal per joint, jerk ignored: a jerk limit only adds time); grip and release last
// what they last. No blending of any kind within those zones can beat it.
#include <benchmark/benchmark.h>

#include <Eigen/QR>
#include <algorithm>
#include <cmath>

#include "pickplace/formats/task_file.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"
#include "pickplace/program/planner.hpp"

namespace pickplace::bench {
namespace {

/// The default task with `zone_m` [m] at every intermediate point (0: stopped).
TaskFile defaultWithZone(double zone_m) {
  TaskFile task = *defaultTask();
  task.motion.zone = zone_m;
  for (PickPlaceTask& t : task.tasks) t.zone = zone_m;
  return task;
}

double cycleTime(const TaskFile& task) {
  auto plan = planProgram(task);
  return plan ? plan->report.cycle_time_s : 0.0;
}

/// The least time one axis needs to move by d from velocity v0 to v1 under |v| <= vmax and
/// |a| <= amax (accelerate, cruise, brake), s; a lower bound where that needs an overshoot.
double axisTime(double d, double v0, double v1, double vmax, double amax) {
  if (d < 0) {
    d = -d;
    v0 = -v0;
    v1 = -v1;
  }
  const double peak = std::sqrt(amax * d + (v0 * v0 + v1 * v1) / 2);
  if (peak < std::max(v0, v1)) return std::max(std::abs(v1 - v0) / amax, d / vmax);
  if (peak <= vmax) return (2 * peak - v0 - v1) / amax;
  return (2 * vmax - v0 - v1) / amax +
         (d - (2 * vmax * vmax - v0 * v0 - v1 * v1) / (2 * amax)) / vmax;
}

/// The least time a line part of `length` takes at up to `speed` and `acceleration`, from rest
/// at `rest_ends` of its ends (0, 1 or 2), s.
double lineTime(double length, double speed, double acceleration, int rest_ends) {
  if (rest_ends == 0) return length / speed;
  const double ramp = speed * speed / (2 * acceleration);  // distance to reach the speed
  if (length >= rest_ends * ramp) return length / speed + rest_ends * speed / (2 * acceleration);
  return rest_ends * std::sqrt(2 * (length / rest_ends) / acceleration);
}

/// The lower bound on the cycle of the stopped plan's program with `zone` [m] at its zoned
/// points (every point but the grip, the release and the ends), or 0 where the program is not
/// the default's pattern (joint moves joined to lines or to fine points).
double blendedCycleBound(const Plan& stopped, double zone) {
  const TaskFile& task = stopped.task;
  const RobotModel& robot = task.robot;
  const double s = task.motion.joint.speed;
  const JointVector vmax = robot.maxVelocities() * s, amax = robot.maxAccelerations() * s * s;
  const LinearMotion& line = task.motion.linear;
  const auto& stages = stopped.stages;
  const PlanSamples stopped_samples(stopped);
  auto fine = [&](size_t boundary) {  // the point between stage boundary - 1 and boundary
    if (boundary == 0 || boundary == stages.size()) return true;
    const StageKind a = stages[boundary - 1].kind, b = stages[boundary].kind;
    return a == StageKind::Grip || a == StageKind::Release || b == StageKind::Grip ||
           b == StageKind::Release;
  };
  struct End {
    JointVector q;
    JointVector v_full;  ///< the joint velocity at the line's full speed (zero at rest)
  };
  // A line's exact part ends `zone` from its zoned end: that configuration (to the 1 ms sample)
  // and its joint velocity at the line's speed along it with the orientation held.
  auto exactEnd = [&](const Stage& lin, bool at_start) {
    const Vector3 from = stopped_samples[static_cast<size_t>(lin.first_sample)].X_WT.translation();
    const Vector3 to = stopped_samples[static_cast<size_t>(lin.last_sample)].X_WT.translation();
    const Vector3& zoned = at_start ? from : to;
    size_t k = static_cast<size_t>(at_start ? lin.first_sample : lin.last_sample);
    while ((stopped_samples[k].X_WT.translation() - zoned).norm() < zone) {
      k = at_start ? k + 1 : k - 1;
    }
    Eigen::Matrix<double, 6, 1> twist = Eigen::Matrix<double, 6, 1>::Zero();
    twist.head<3>() = line.speed * (to - from).normalized();
    const JointVector q = stopped_samples[k].q;
    return End{q, jacobian(robot, q).colPivHouseholderQr().solve(twist)};
  };
  double bound = 0;
  for (size_t i = 0; i < stages.size(); ++i) {
    const Stage& stage = stages[i];
    switch (stage.kind) {
      case StageKind::Grip:
      case StageKind::Release:
      case StageKind::Wait:
        bound += stage.duration();
        break;
      case StageKind::Lin: {
        const bool zoned_start = !fine(i), zoned_end = !fine(i + 1);
        const Vector3 a =
            stopped_samples[static_cast<size_t>(stage.first_sample)].X_WT.translation();
        const Vector3 b =
            stopped_samples[static_cast<size_t>(stage.last_sample)].X_WT.translation();
        const double exact = (b - a).norm() - zone * (zoned_start + zoned_end);
        if (exact > 0) {
          bound += lineTime(exact, line.speed, line.acceleration, !zoned_start + !zoned_end);
        }
        break;
      }
      case StageKind::Ptp: {
        // From the exact end of the line before (or rest at a fine point) to the exact start of
        // the line after; each line's speed there anywhere from 0 to its programmed one.
        auto endAt = [&](size_t boundary, bool before) -> std::optional<End> {
          const int sample = before ? stage.first_sample : stage.last_sample;
          if (fine(boundary)) {
            return End{stopped_samples[static_cast<size_t>(sample)].q, JointVector::Zero()};
          }
          const Stage& next = stages[before ? boundary - 1 : boundary];
          if (next.kind != StageKind::Lin) return std::nullopt;
          return exactEnd(next, !before);
        };
        const std::optional<End> from = endAt(i, true), to = endAt(i + 1, false);
        if (!from || !to) return 0;
        double least = INFINITY;
        for (int a = 0; a <= 10; ++a) {
          for (int b = 0; b <= 10; ++b) {
            double t = 0;
            for (int j = 0; j < kDof; ++j) {
              t = std::max(t, axisTime(to->q[j] - from->q[j], a / 10.0 * from->v_full[j],
                                       b / 10.0 * to->v_full[j], vmax[j], amax[j]));
            }
            least = std::min(least, t);
          }
        }
        bound += least;
        break;
      }
    }
  }
  return bound;
}

void planLoop(benchmark::State& state, const TaskFile& task) {
  Result<Plan> plan = planProgram(task);
  if (!plan) {
    state.SkipWithError(plan.error().message.c_str());
    return;
  }
  for (auto _ : state) {
    plan = planProgram(task);
    benchmark::DoNotOptimize(plan);
  }
  state.counters["cycle_s"] = plan->report.cycle_time_s;
  state.counters["samples"] = static_cast<double>(plan->sample_times.size());
}

void BM_PlanDefaultCycleStopped(benchmark::State& state) {
  planLoop(state, defaultWithZone(0));
}
BENCHMARK(BM_PlanDefaultCycleStopped)->Unit(benchmark::kMillisecond);

void BM_PlanDefaultCycleZone10mm(benchmark::State& state) {
  const TaskFile task = defaultWithZone(0.010);
  planLoop(state, task);
  const Result<Plan> stopped_plan = planProgram(defaultWithZone(0));
  const double stopped = stopped_plan ? stopped_plan->report.cycle_time_s : 0.0;
  state.counters["stopped_cycle_s"] = stopped;
  state.counters["shorter_pct"] = 100 * (1 - cycleTime(task) / stopped);
  if (stopped_plan) {
    const double bound = blendedCycleBound(*stopped_plan, 0.010);
    state.counters["bound_cycle_s"] = bound;
    state.counters["best_shorter_pct"] = 100 * (1 - bound / stopped);
  }
}
BENCHMARK(BM_PlanDefaultCycleZone10mm)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace pickplace::bench
