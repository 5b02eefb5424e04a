#pragma once
// The passes over a sampled plan, one job each: the kinematics along the path (the TCP of every
// sample, the lowest manipulability and the path length for the report), the TCP at the gripper
// events, the gripper per sample, the joint limits and the table. The planner (planner.cpp)
// runs them over one block of samples after another, so that a block stays in the cache from
// one pass to the next; a check returns the first sample of its block that fails it and why,
// and the planner names the task and the stage.
#include <array>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pickplace/core/error.hpp"
#include "pickplace/program/plan_samples.hpp"
#include "pickplace/program/planner.hpp"

namespace pickplace {

/// The samples [begin, end) of a plan (indices into its PlanSamples).
struct SampleRange {
  size_t begin = 0;
  size_t end = 0;
};

/// A check's first failing sample: its index, the kind and the reason.
struct SampleFailure {
  size_t sample = 0;
  ErrorKind kind = ErrorKind::Limit;
  std::string why;
};

/// The TCP when each gripper event is done: FK of the sample at the end of its stage (every
/// stage boundary is a sample).
std::vector<Pose> tcpAtEventEnds(const Plan& plan);

/// What the kinematics along the path give the report: the lowest manipulability |det J| (J is
/// square, so sqrt(det(J J^T)) = |det J|), its time and stage (the first sample if several),
/// and the length of the TCP's path.
struct PathKinematics {
  double min_manipulability = std::numeric_limits<double>::infinity();  ///< m^3
  double min_manipulability_t = 0;                                      ///< s
  int min_manipulability_stage = 0;
  double tcp_path_length = 0;  ///< m
  /// Per stage: the lowest manipulability and the sample where it is (-1: none sampled).
  std::vector<double> stage_min_manipulability;
  std::vector<long> stage_min_sample;
};
/// The manipulability and path length of the samples into `path`. @pre the samples before
/// `range` done; `samples` keep the manipulability (PlanSamples::Manipulability::Kept).
void computePathKinematics(const PlanSamples& samples, SampleRange range, PathKinematics& path);

/// The arm's typical manipulability [m^3]: the median of |det J| over 256 configurations drawn
/// (seeded) uniformly within the joint limits. Near-singular warnings are relative to it.
double typicalManipulability(const RobotModel& model);

/// A path is near a singularity where its manipulability falls below this fraction of the
/// arm's typical one (docs/planning.md).
inline constexpr double kNearSingularFraction = 0.01;

/// One warning per stage whose lowest manipulability is below kNearSingularFraction of the
/// typical: the stage, the time, the value and the joint whose motion raises it the most.
std::vector<std::string> nearSingularWarnings(const Plan& plan, const PathKinematics& path);

/// Every joint's position within its limits, |qd| and |qdd| within max_velocity and
/// max_acceleration; the peaks as fractions of the limits.
struct LimitPeaks {
  std::array<double, kDof> speed_fraction{};
  std::array<double, kDof> acceleration_fraction{};
};
std::optional<SampleFailure> checkJointLimits(const PlanSamples& samples, SampleRange range,
                                              LimitPeaks& peaks);

/// The TCP and every corner of the object the gripper timeline holds stay above the table top
/// (within checks.table_clearance); a failure says how deep its stage goes, from when.
/// `min_clearance`: the lowest TCP or held-object point above the table so far [m] (stays
/// infinite without a table).
std::optional<SampleFailure> checkTable(const PlanSamples& samples, SampleRange range,
                                        double& min_clearance);

/// The arm, the tool and the held object against the cell and the arm itself, at every sample
/// and on the straight joint line to the next (the continuous bound of collision/checker.hpp),
/// with what the gripper timeline holds and the simulator's exclusions for the object being
/// gripped (plan_collisions.cpp). Passes go through the plan in order.
class CollisionPass {
 public:
  /// Every sample checked, or only where the margins of the last check do not cover them (the
  /// same hits and closest approach; EverySample is the reference in tests).
  enum class Sampling { ByMargin, EverySample };
  explicit CollisionPass(const Plan& plan, Sampling sampling = Sampling::ByMargin);
  ~CollisionPass();
  /// Checks the samples `range` and the lines from each to the next: a sample the margin of an
  /// earlier check covers (nothing can touch there) is not checked again.
  void run(const PlanSamples& samples, SampleRange range);
  /// After the last range: checks the covered samples that could hold a closer approach than
  /// the one found, so clearance() is the least over every sample.
  void finish(const PlanSamples& samples);
  /// The collisions found so far, in the order first found; the first sample in contact.
  const std::vector<PlanCollision>& collisions() const;
  std::optional<size_t> firstSample() const;
  const PlanClearance& clearance() const;
  /// The simulator's sentence for collision i: "task 1 (pick cube): link 3 (j3) hits obstacle
  /// 'post' (penetration 12.0 mm) at t = 1.234 s in stage 'above place'".
  std::string sentence(const Plan& plan, size_t i) const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace pickplace
