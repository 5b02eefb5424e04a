#pragma once
// The closed-form solver for two classes of arms, each with any shoulder offset, elbow offset,
// joint offsets and joint signs (docs/inverse-kinematics.md):
// - the class of seed6r, puma560 and most industrial arms (ABB, KUKA, Fanuc, Staubli): six
//   revolute joints, axis 1 perpendicular to the parallel axes 2 and 3, a spherical wrist (axes
//   4, 5, 6 meet in one point) -- the "ortho-parallel basis and spherical wrist" (OPW) class;
// - the class of the Universal Robots arms: axis 1 perpendicular to the parallel axes 2, 3 and
//   4, axis 5 perpendicular to axis 4, axis 6 perpendicular to axis 5 and meeting it.
//
// The geometry is read from the model at q = 0 (product of exponentials): every joint axis as a
// line in the base frame, the wrist centre and the flange. Nothing in the robot file says that a
// model is of the class; AnalyticIk::create checks it and says which condition fails.
//
// Works in the base frame B and the flange frame F (the last DH frame); IkSolver (ik.hpp) adds
// the base and tool frames, the joint limits and the 2 pi representatives, and is what most
// code wants. How the solver works inside (the geometry it reads, the general path, the vector
// lanes) is private to the library: src/kinematics/analytic_ik_*.hpp.
#include <array>
#include <cstdint>
#include <memory>

#include "pickplace/core/error.hpp"
#include "pickplace/core/types.hpp"
#include "pickplace/kinematics/ik.hpp"
#include "pickplace/robot/robot_model.hpp"

namespace pickplace {

/// Which closed form an arm gets.
enum class AnalyticIkClass : std::uint8_t {
  SphericalWrist,  ///< axis 1 _|_ axes 2 || 3, axes 4, 5, 6 meet in the wrist centre ("opw")
  UrWrist,         ///< axis 1 _|_ axes 2 || 3 || 4, axis 5 _|_ 4, axis 6 _|_ 5 meeting it ("ur")
};
/// "opw" or "ur": the name `pickplace robot list` and `ik --json` print.
const char* analyticIkClassName(AnalyticIkClass ik_class);

/// The 8 branches in their fixed order: index = 4 shoulder + 2 elbow + wrist.
inline constexpr int kIkBranches = 8;
constexpr Branch branchFromIndex(int index) {
  return {(index & 4) != 0 ? Shoulder::Back : Shoulder::Front,
          (index & 2) != 0 ? Elbow::Down : Elbow::Up,
          (index & 1) != 0 ? Wrist::Flip : Wrist::NoFlip};
}
int branchIndex(const Branch& branch);

/// The raw closed-form answer: one solution per branch, angles in [-pi, pi].
struct AnalyticIkSolutions {
  std::array<IkSolution, kIkBranches> solutions{};
  std::array<bool, kIkBranches> valid{};  ///< false where that branch has no solution
  int valid_count = 0;
  IkFailure failure = IkFailure::None;  ///< None, OutOfReach or OrientationUnreachable
  ReachBound reach_bound = ReachBound::None;
  double out_of_reach_by = 0;  ///< m: the smallest excess over the branches tried
};

/// What AnalyticIk::create reads from the model (src/kinematics/analytic_ik_geometry.hpp).
struct AnalyticIkGeometry;

class AnalyticIk {
 public:
  /// The solver for a model of the class, or an error naming the condition that fails, e.g.
  /// "axes 2 and 3 are not parallel (angle 12.0 deg)".
  static Result<AnalyticIk> create(const RobotModel& model);

  /// All 8 branches for the flange pose in the base frame. `reference` resolves the
  /// singularities (joint 1 at the shoulder, the split of joints 4 and 6 at the wrist).
  /// No heap allocation. @pre X_BF is finite with an orthonormal rotation.
  /// With `only_branch` in [0, 8) only the two branches of its shoulder and elbow are solved
  /// (the other six stay invalid): the LIN planner follows one branch and needs a quarter of
  /// the work.
  void solve(const Pose& X_BF, const JointVector& reference, AnalyticIkSolutions& out,
             int only_branch = -1) const;

  AnalyticIkClass ikClass() const;
  /// The largest distance of the wrist centre (spherical wrist: where axes 4, 5, 6 meet; UR
  /// class: where axes 5 and 6 meet) from axis 1 over all joint angles, limits ignored [m].
  double wristCentreReach() const;

  /// For the library's own solvers and its tests; copies of a solver share it (it is immutable).
  const AnalyticIkGeometry& geometry() const { return *geometry_; }

 private:
  explicit AnalyticIk(std::shared_ptr<const AnalyticIkGeometry> geometry);
  std::shared_ptr<const AnalyticIkGeometry> geometry_;
};

}  // namespace pickplace
