#pragma once
// Inverse kinematics, the one entry point for the rest of the library: the analytic solver when
// the model is of one of its classes (six revolute joints, axis 1 perpendicular to the parallel
// axes 2 and 3, and a spherical wrist or the UR wrist: analytic_ik.hpp), the numeric solver
// otherwise. Solves for the TCP pose in the world.
//
// Branch naming (docs/inverse-kinematics.md): shoulder front|back (the wrist centre in front of
// or behind axis 1, in the arm's own x direction at q1: frame 1's x axis), elbow up|down (the
// elbow above or below the shoulder-wrist line, seen from the side the arm reaches to), wrist
// noflip|flip (which side of the wrist singularity q5 lies on; noflip is the side of the model's
// zero, or q5 > 0 when q5 = 0 is itself singular). Label text: "front/up/noflip". Solutions of
// the numeric solver have no branch: their label is "numeric". The UR class's shoulder
// left/right, elbow up/down and wrist up/down are front/back, up/down and noflip/flip by the
// same rules (docs/inverse-kinematics.md gives the mapping).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "pickplace/core/error.hpp"
#include "pickplace/core/fixed_vector.hpp"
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

/// How far a configuration is from each singularity (0 = exactly singular). Computed by the
/// analytic solver; zero (not computed) in solutions of the numeric solver (has_branch false).
struct SingularityDistances {
  double wrist = 0;  ///< |sin| of the angle between axes 4 and 6 [-]
  /// Distance of the wrist centre from the plane spanned by axis 1 and the direction of axis 2,
  /// sqrt(rho^2 - b^2) for a wrist centre rho from axis 1 and a shoulder offset b; with no
  /// shoulder offset, the wrist centre's distance from axis 1 [m].
  double shoulder = 0;
  double elbow = 0;  ///< |sin| of the elbow angle away from fully stretched/folded [-]
};

struct IkSolution {
  JointVector q = JointVector::Zero();
  Branch branch;
  bool within_limits = false;
  SingularityDistances singularity;
  bool has_branch = true;  ///< false for solutions of the numeric solver (label "numeric")
};

/// Below these the analytic solver treats a configuration as exactly singular (joint 1 from the
/// reference at the shoulder; the split between joints 4 and 6 nearest to the reference at the
/// wrist). Above them it solves the regular way: the answer then still reproduces the pose.
inline constexpr double kWristSingularTolerance = 1e-10;     ///< |sin| [-]
inline constexpr double kShoulderSingularTolerance = 1e-12;  ///< m
/// Poses this far beyond the workspace boundary are still solved, at the boundary [m].
inline constexpr double kReachTolerance = 1e-10;

/// Which workspace boundary an OutOfReach pose is beyond.
enum class ReachBound : std::uint8_t {
  None,
  TooFar,          ///< the wrist centre beyond the stretched arm
  TooNear,         ///< the wrist centre nearer to axis 2 than the folded arm reaches
  ShoulderOffset,  ///< the wrist centre nearer to axis 1 than the shoulder offset allows
};

/// Why a pose is invalid.
enum class InvalidPoseReason : std::uint8_t {
  None,
  NotFinite,
  NotOrthonormal,
  TooFar,      ///< the position is more than kMaxPoseDistance from the world origin
  Unverified,  ///< no solution reproduces the pose (a length beyond double precision's reach)
};

/// Positions farther than this from the world origin are refused as invalid [m].
inline constexpr double kMaxPoseDistance = 1e6;
/// Every solution solveAll returns reproduces the pose by forward kinematics to within these
/// (the position relative to 1 m plus its distance from the origin) [m], [rad].
inline constexpr double kIkVerifyPositionTolerance = 1e-6;
inline constexpr double kIkVerifyOrientationTolerance = 1e-6;

/// Whether forward kinematics of q reproduces X_WT within the tolerances above.
bool reproducesPose(const RobotModel& model, const JointVector& q, const Pose& X_WT);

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

/// Everything a solve says beyond its solutions: why there are none, how far off, how hard the
/// numeric solver worked.
struct IkDiagnostics {
  IkFailure failure = IkFailure::None;
  bool analytic = true;                                        ///< which solver produced the result
  ReachBound reach_bound = ReachBound::None;                   ///< for OutOfReach
  double out_of_reach_by = 0;                                  ///< m, for OutOfReach
  InvalidPoseReason invalid_reason = InvalidPoseReason::None;  ///< for InvalidPose
  double rotation_error = 0;  ///< max |R^T R - I| of an InvalidPose that is not orthonormal
  /// For OutsideLimits: the joint (0-based) and by how much [rad] the solution nearest to the
  /// limits (smallest total violation) leaves them.
  int limit_joint = -1;
  double limit_violation = 0;
  int iterations = 0;            ///< numeric solver only
  int restarts = 0;              ///< numeric solver: random restarts used
  double position_error = 0;     ///< m, of the best solution (numeric solver)
  double orientation_error = 0;  ///< rad, of the best solution (numeric solver)
  bool truncated = false;        ///< more 2 pi representatives than kMaxIkSolutions: some left out
};

using IkSolutions = FixedVector<IkSolution, static_cast<std::size_t>(kMaxIkSolutions)>;

struct IkResult {
  /// Up to kMaxIkSolutions, in place: the slots not in use are not even initialised.
  IkSolutions solutions;
  IkDiagnostics diagnostics;

  const IkSolution* begin() const { return solutions.begin(); }
  const IkSolution* end() const { return solutions.end(); }
  bool empty() const { return solutions.empty(); }
  /// A sentence: "out of reach by 312.0 mm", "outside the joint limits (joint 2)", ...
  std::string describe() const;
  /// The failure as an error kind: unreachable, limit (OutsideLimits), bad input (InvalidPose).
  ErrorKind errorKind() const;
};

/// How IkSolver solves. The defaults suit every built-in robot.
struct IkOptions {
  bool force_numeric = false;  ///< use the numeric solver even when the analytic one applies
  /// Numeric solver: how many distinct solutions solveAll looks for (random restarts until
  /// found or the restart budget is spent). 1 = stop at the first.
  int numeric_solutions = 1;
  int max_iterations = 100;              ///< numeric: per start
  int max_restarts = 50;                 ///< numeric: random restarts after the reference
  double position_tolerance = 1e-10;     ///< numeric: m
  double orientation_tolerance = 1e-10;  ///< numeric: rad
  std::uint64_t seed = 1;  ///< numeric: restarts are random, but reproducible per call
};

class IkSolver {
 public:
  explicit IkSolver(const RobotModel& model, const IkOptions& options = {});
  IkSolver(const IkSolver& other);
  IkSolver& operator=(const IkSolver& other);
  ~IkSolver();

  bool isAnalytic() const;
  /// Which solver: "opw" (the spherical-wrist closed form), "ur" (the UR-class closed form) or
  /// "numeric" (analytic_ik.hpp).
  const char* solverClass() const;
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
  std::unique_ptr<Impl> impl_;
};

/// Weighted squared joint distance sum_i w_i (a_i - b_i)^2 [rad^2].
double jointDistance(const JointVector& a, const JointVector& b,
                     const JointVector& weights = JointVector::Ones());

/// Selection over a result: nearest within limits, or nullptr.
const IkSolution* nearestSolution(const IkResult& result, const JointVector& reference,
                                  const JointVector& weights = JointVector::Ones());

}  // namespace pickplace
