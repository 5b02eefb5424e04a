#pragma once
// Inverse kinematics, the one entry point for the rest of the library: the analytic solver when
// the model is of its class (six revolute joints, axis 1 perpendicular to the parallel axes 2 and
// 3, a spherical wrist), the numeric solver otherwise. Solves for the TCP pose in the world.
//
// Branch naming (docs/kinematics.md): shoulder front|back (the wrist centre in front of or
// behind axis 1, in the arm's own x direction at q1), elbow up|down, wrist noflip|flip (the
// sign of q5 relative to the model's zero). Label text: "front/up/noflip".
#include <array>
#include <cstdint>
#include <string>

#include "pickplace/core/error.hpp"
#include "pickplace/core/types.hpp"
#include "pickplace/robot/robot_model.hpp"

namespace pickplace {

enum class Shoulder : std::uint8_t { Front, Back };
enum class Elbow : std::uint8_t { Up, Down };
enum class Wrist : std::uint8_t { NoFlip, Flip };

struct Branch {
  Shoulder shoulder = Shoulder::Front;
  Elbow elbow = Elbow::Up;
  Wrist wrist = Wrist::NoFlip;
  friend bool operator==(const Branch&, const Branch&) = default;
};

/// "front/up/noflip" etc.
std::string branchLabel(const Branch& branch);
/// Parses a label back; error for anything else.
Result<Branch> parseBranch(const std::string& label);

/// How far a configuration is from each singularity (0 = exactly singular).
struct SingularityDistances {
  double wrist = 0;     ///< |sin| of the angle between axes 4 and 6 [-]
  double shoulder = 0;  ///< distance of the wrist centre from axis 1 [m]
  double elbow = 0;     ///< |sin| of the elbow angle away from fully stretched/folded [-]
};

struct IkSolution {
  JointVector q = JointVector::Zero();
  Branch branch;
  bool within_limits = false;
  SingularityDistances singularity;
};

/// Why a pose has no solution.
enum class IkFailure : std::uint8_t {
  None,
  InvalidPose,             ///< NaN/inf or a rotation that is not orthonormal
  OutOfReach,              ///< the wrist centre is too far or too near: see out_of_reach_by
  OrientationUnreachable,  ///< position reachable, orientation not (e.g. a missing wrist range)
  OutsideLimits,           ///< solutions exist, none within the joint limits
  NoConvergence,           ///< numeric solver only
};

/// Up to 8 branches, more when a joint range beyond 2 pi gives q and q +- 2 pi.
inline constexpr int kMaxIkSolutions = 32;

struct IkResult {
  std::array<IkSolution, kMaxIkSolutions> solutions{};
  int count = 0;
  IkFailure failure = IkFailure::None;
  double out_of_reach_by = 0;    ///< m, for OutOfReach
  int iterations = 0;            ///< numeric solver only
  double position_error = 0;     ///< m, of the best solution (numeric solver)
  double orientation_error = 0;  ///< rad, of the best solution (numeric solver)

  const IkSolution* begin() const { return solutions.data(); }
  const IkSolution* end() const { return solutions.data() + count; }
  bool empty() const { return count == 0; }
  /// A sentence: "out of reach by 312.0 mm", "outside the joint limits (joint 2)", ...
  std::string describe() const;
};

class IkSolver {
 public:
  explicit IkSolver(const RobotModel& model);
  IkSolver(const IkSolver&);
  IkSolver& operator=(const IkSolver&);
  ~IkSolver();

  bool isAnalytic() const;
  /// Empty when analytic; otherwise which condition of the analytic class fails.
  const std::string& whyNotAnalytic() const;
  const RobotModel& model() const;

  /// Every solution (analytic), or what the numeric solver found from `reference` and restarts.
  /// Solutions outside the limits are included, flagged. No heap allocation (analytic).
  IkResult solveAll(const Pose& X_WT, const JointVector& reference) const;

  /// The solution within limits nearest to `reference` (weighted squared joint distance;
  /// weights default to 1). The error says why there is none.
  Result<IkSolution> solveNearest(const Pose& X_WT, const JointVector& reference,
                                  const JointVector& weights = JointVector::Ones()) const;

  /// The solution of one branch (within limits), nearest to reference among its 2 pi
  /// representatives.
  Result<IkSolution> solveBranch(const Pose& X_WT, const Branch& branch,
                                 const JointVector& reference) const;

 private:
  struct Impl;
  Impl* impl_;
};

/// Selection over a result: nearest within limits, or nullptr.
const IkSolution* nearestSolution(const IkResult& result, const JointVector& reference,
                                  const JointVector& weights = JointVector::Ones());

}  // namespace pickplace
