#pragma once
// A plan's samples, kept as their times and evaluated from the trajectory's segments on demand
// (as Ruckig keeps a trajectory): the plan holds a few runs of sample times per segment, not one
// record per sample, so its memory grows with the number of stages and not with the cycle time.
// The checks, the JSON, the CSV and the exports read the samples through PlanSamples, in time
// order, each evaluated once per pass.
#include <array>
#include <cstddef>
#include <vector>

#include "pickplace/motion/trajectory.hpp"

namespace pickplace {

struct Plan;

/// When a plan is sampled: the dt grid from 0, plus every segment boundary and the end of every
/// blend (each once), in time order. Kept as runs (a point, or consecutive grid points of one
/// segment and stage), a few per segment.
class SampleTimes {
 public:
  size_t size() const { return count_; }
  bool empty() const { return count_ == 0; }
  /// Sample i's time [s], segment and stage at once. @pre i < size()
  struct Entry {
    double t = 0;
    int segment = 0;
    int stage = 0;
  };
  Entry at(size_t i) const;
  /// f(i, entry) for every sample of [begin, end), walking the runs in order.
  template <class F>
  void forEach(size_t begin, size_t end, F&& f) const;
  /// s. @pre i < size()
  double time(size_t i) const;
  /// The stage sample i belongs to (a boundary belongs to the stage that starts there).
  int stage(size_t i) const;

  /// How many samples lie before t (time < t), or at or before it (time <= t).
  size_t countBefore(double t) const;
  size_t countAtOrBefore(double t) const;

  /// Building, in time order: one sample at t, or the grid point k (t = k dt).
  void addPoint(double t, int segment, int stage);
  void addGridPoint(long k, double dt, int segment, int stage);
  double lastTime() const;  ///< @pre !empty()
  size_t runCount() const { return runs_.size(); }

 private:
  struct Run {
    size_t first = 0;  ///< index of its first sample
    size_t count = 0;
    double t = 0;   ///< a point's time
    long k0 = 0;    ///< a grid run's first grid index
    double dt = 0;  ///< a grid run's step; 0 for a point
    int segment = 0;
    int stage = 0;
  };
  size_t runIndexOf(size_t i) const;
  const Run& runOf(size_t i) const { return runs_[runIndexOf(i)]; }
  static Entry entryOf(const Run& run, size_t i);
  std::vector<Run> runs_;
  size_t count_ = 0;
};

template <class F>
void SampleTimes::forEach(size_t begin, size_t end, F&& f) const {
  if (begin >= end) return;
  for (size_t r = runIndexOf(begin), i = begin; i < end; ++r) {
    const Run& run = runs_[r];
    for (; i < end && i < run.first + run.count; ++i) f(i, entryOf(run, i));
  }
}

/// The samples of a plan, evaluated on demand: the state of the trajectory at each sample time,
/// its TCP (the link frames' last) and the gripper (0 open .. 1 closed, from the gripper timeline);
/// with `Manipulability::Kept` also |det J| of each sample (the planner's report).
/// Chunks of samples are kept in a small cache (16 x 256 samples, about 1.5 MB): a reference
/// returned stays valid until samples more than kSlots - 1 chunks away have been read. Not
/// thread-safe (the cache); each reader makes its own.
class PlanSamples {
 public:
  static constexpr size_t kChunk = 256;
  static constexpr size_t kSlots = 16;

  enum class Manipulability : unsigned char { Skipped, Kept };
  explicit PlanSamples(const Plan& plan, Manipulability manipulability = Manipulability::Skipped);
  const Plan& plan() const { return *plan_; }
  size_t size() const;
  bool empty() const { return size() == 0; }
  /// @pre i < size()
  const TrajectorySample& operator[](size_t i) const { return slotOf(i).samples[i % kChunk]; }
  const TrajectorySample& front() const { return (*this)[0]; }
  const TrajectorySample& back() const { return (*this)[size() - 1]; }
  double time(size_t i) const;
  int stage(size_t i) const { return slotOf(i).stages[i % kChunk]; }
  double gripper(size_t i) const { return slotOf(i).gripper[i % kChunk]; }
  /// |det J| [m^3]. @pre constructed with Manipulability::Kept
  double manipulability(size_t i) const { return slotOf(i).manipulability[i % kChunk]; }

  /// Sample i (or its gripper) evaluated on its own, past the cache: for a few samples far
  /// apart (a thinned plan, the end of a stage).
  TrajectorySample evaluate(size_t i) const;
  double gripperAt(size_t i) const;
  /// Sample i's joint positions alone [rad], evaluated on their own (no FK): for walking a
  /// bound over samples of which few are checked.
  JointVector joints(size_t i) const;

  /// The samples at `indices` (ascending; each evaluated on its own), or every sample (through
  /// the cache), copied out.
  std::vector<TrajectorySample> gather(const std::vector<size_t>& indices) const;
  std::vector<TrajectorySample> all() const;
  std::vector<double> allGripper() const;
  std::vector<int> allStages() const;

 private:
  struct Slot {
    size_t chunk = static_cast<size_t>(-1);
    std::vector<TrajectorySample> samples;
    std::vector<double> gripper;
    std::vector<int> stages;
    std::vector<double> manipulability;
  };
  /// The slot holding sample i's chunk: a hit is read inline, a miss fills the slot.
  const Slot& slotOf(size_t i) const {
    const size_t chunk = i / kChunk;
    const Slot& slot = slots_[chunk % kSlots];
    return slot.chunk == chunk ? slot : fill(chunk);
  }
  const Slot& fill(size_t chunk) const;
  void evaluateInto(const SampleTimes::Entry& entry, TrajectorySample& s) const;
  const Plan* plan_;
  bool keep_manipulability_;
  mutable std::array<Slot, kSlots> slots_{};
};

}  // namespace pickplace
