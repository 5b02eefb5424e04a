// A plan's samples on demand (program/plan_samples.hpp).
#include "pickplace/program/plan_samples.hpp"

#include <algorithm>
#include <cmath>

#include "pickplace/kinematics/forward_kinematics.hpp"
#include "pickplace/program/planner.hpp"

namespace pickplace {

size_t SampleTimes::runIndexOf(size_t i) const {
  const auto after =
      std::upper_bound(runs_.begin(), runs_.end(), i,
                       [](size_t index, const Run& run) { return index < run.first; });
  return static_cast<size_t>(after - runs_.begin()) - 1;
}

SampleTimes::Entry SampleTimes::entryOf(const Run& run, size_t i) {
  // The grid time as k dt, the same number the grid gives wherever it is computed.
  const double t =
      run.dt > 0 ? static_cast<double>(run.k0 + static_cast<long>(i - run.first)) * run.dt : run.t;
  return {t, run.segment, run.stage};
}

SampleTimes::Entry SampleTimes::at(size_t i) const {
  return entryOf(runOf(i), i);
}

double SampleTimes::time(size_t i) const {
  return at(i).t;
}

int SampleTimes::stage(size_t i) const {
  return runOf(i).stage;
}

namespace {
/// The first index of [0, count) at which `before` turns false (it is true, then false).
template <class Before>
size_t firstNotBefore(size_t count, Before&& before) {
  size_t low = 0, high = count;
  while (low < high) {
    const size_t mid = low + (high - low) / 2;
    if (before(mid)) {
      low = mid + 1;
    } else {
      high = mid;
    }
  }
  return low;
}
}  // namespace

size_t SampleTimes::countBefore(double t) const {
  return firstNotBefore(count_, [&](size_t i) { return time(i) < t; });
}

size_t SampleTimes::countAtOrBefore(double t) const {
  return firstNotBefore(count_, [&](size_t i) { return time(i) <= t; });
}

void SampleTimes::addPoint(double t, int segment, int stage) {
  runs_.push_back({count_, 1, t, 0, 0.0, segment, stage});
  ++count_;
}

void SampleTimes::addGridPoint(long k, double dt, int segment, int stage) {
  if (!runs_.empty()) {
    Run& last = runs_.back();
    if (last.dt == dt && last.segment == segment && last.stage == stage &&
        last.k0 + static_cast<long>(last.count) == k) {
      ++last.count;
      ++count_;
      return;
    }
  }
  runs_.push_back({count_, 1, 0.0, k, dt, segment, stage});
  ++count_;
}

double SampleTimes::lastTime() const {
  return time(count_ - 1);
}

PlanSamples::PlanSamples(const Plan& plan, Manipulability manipulability)
    : plan_(&plan), keep_manipulability_(manipulability == Manipulability::Kept) {}

size_t PlanSamples::size() const {
  return plan_->sample_times.size();
}

double PlanSamples::time(size_t i) const {
  return plan_->sample_times.time(i);
}

void PlanSamples::evaluateInto(const SampleTimes::Entry& entry, TrajectorySample& s) const {
  s.t = entry.t;
  s.segment = entry.segment;
  const JointState state = plan_->trajectory.stateIn(static_cast<size_t>(s.segment), s.t);
  s.q = state.q;
  s.qd = state.qd;
  s.qdd = state.qdd;
  s.qddd = state.qddd;
}

TrajectorySample PlanSamples::evaluate(size_t i) const {
  TrajectorySample s;
  evaluateInto(plan_->sample_times.at(i), s);
  LinkFrames frames;
  computeLinkFrames(plan_->task.robot, s.q, frames);
  s.X_WT = frames.tcp();
  return s;
}

JointVector PlanSamples::joints(size_t i) const {
  const SampleTimes::Entry entry = plan_->sample_times.at(i);
  return plan_->trajectory.stateIn(static_cast<size_t>(entry.segment), entry.t).q;
}

double PlanSamples::gripperAt(size_t i) const {
  return plan_->gripper_timeline.closedAt(plan_->sample_times.time(i));
}

const PlanSamples::Slot& PlanSamples::fill(size_t chunk) const {
  Slot& slot = slots_[chunk % kSlots];
  const GripperTimeline& timeline = plan_->gripper_timeline;
  const RobotModel& model = plan_->task.robot;
  const size_t begin = chunk * kChunk;
  const size_t end = std::min(size(), begin + kChunk);
  slot.samples.resize(end - begin);
  slot.gripper.resize(end - begin);
  slot.stages.resize(end - begin);
  if (keep_manipulability_) slot.manipulability.resize(end - begin);
  LinkFrames frames;
  int done = -2;  // not looked up yet
  plan_->sample_times.forEach(begin, end, [&](size_t k, const SampleTimes::Entry& entry) {
    const size_t at = k - begin;
    TrajectorySample& s = slot.samples[at];
    evaluateInto(entry, s);
    slot.stages[at] = entry.stage;
    // The link frames give the TCP and the Jacobian at once.
    computeAxesAndTcp(model, s.q, frames);
    s.X_WT = frames.tcp();
    if (keep_manipulability_) slot.manipulability[at] = std::abs(jacobianDeterminant(frames));
    // The samples are in time order: the last gripper action done moves forward only.
    done = done == -2 ? timeline.lastDoneAt(s.t) : timeline.lastDoneAt(s.t, done);
    slot.gripper[at] = timeline.closedAt(s.t, done);
  });
  slot.chunk = chunk;
  return slot;
}

std::vector<TrajectorySample> PlanSamples::gather(const std::vector<size_t>& indices) const {
  std::vector<TrajectorySample> out;
  out.reserve(indices.size());
  for (const size_t i : indices) out.push_back(evaluate(i));
  return out;
}

std::vector<TrajectorySample> PlanSamples::all() const {
  std::vector<TrajectorySample> out;
  out.reserve(size());
  for (size_t i = 0; i < size(); ++i) out.push_back((*this)[i]);
  return out;
}

std::vector<double> PlanSamples::allGripper() const {
  std::vector<double> out;
  out.reserve(size());
  for (size_t i = 0; i < size(); ++i) out.push_back(gripper(i));
  return out;
}

std::vector<int> PlanSamples::allStages() const {
  std::vector<int> out;
  out.reserve(size());
  for (size_t i = 0; i < size(); ++i) out.push_back(stage(i));
  return out;
}

}  // namespace pickplace
