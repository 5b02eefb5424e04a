#pragma once
// The closed-form solver for arms of the class of seed6r and puma560: six revolute joints, axis 1
// perpendicular to the parallel axes 2 and 3, a spherical wrist (axes 4, 5, 6 meet in one point),
// with any shoulder offset, elbow offset, joint offsets and joint signs.
//
// The geometry is read from the model at q = 0 (product of exponentials): every joint axis as a
// line in the base frame, the wrist centre and the flange. Nothing in the robot file says that a
// model is of the class; AnalyticIk::create checks it and says which condition fails.
//
// Works in the base frame B and the flange frame F (the last DH frame); IkSolver adds the base
// and tool frames, the joint limits and the 2 pi representatives.
#include <array>

#include "pickplace/core/error.hpp"
#include "pickplace/core/types.hpp"
#include "pickplace/kinematics/ik.hpp"
#include "pickplace/robot/robot_model.hpp"

namespace pickplace {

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

/// The 8 branches of a regular pose joint by joint, a structure of arrays for vector code:
/// lane 4 wrist + arm holds branch 2 arm + wrist (arm = 2 shoulder + elbow), so the four noflip
/// branches come first. Scratch: left uninitialised until solved.
struct AnalyticIkLanes {
  alignas(32) std::array<std::array<double, kIkBranches>, kDof> q;  ///< [joint][lane], rad
  alignas(32) std::array<double, kIkBranches> wrist;  ///< SingularityDistances::wrist per lane
  alignas(32) std::array<double, kIkBranches> elbow;  ///< SingularityDistances::elbow per lane
  double shoulder;                                    ///< SingularityDistances::shoulder [m]
  int valid;  ///< bit lane: that branch has a solution (its arm reaches)
};
constexpr int laneOfBranch(int branch) {
  return (branch & 1) * 4 + branch / 2;
}

/// From one layout to the other (invalid branches: zero in the lanes, untouched in the
/// solutions).
void lanesToSolutions(const AnalyticIkLanes& lanes, AnalyticIkSolutions& out);
void solutionsToLanes(const AnalyticIkSolutions& solutions, AnalyticIkLanes& out);

struct AnalyticIkGeometry;
namespace detail {
struct IkLaneInput;
/// The regular case of the closed form, four arm solutions at once (analytic_ik_lanes.hpp);
/// false when a lane that reaches is singular.
using IkLaneKernel = bool (*)(const AnalyticIkGeometry&, const IkLaneInput&, AnalyticIkLanes&);
}  // namespace detail

/// Geometry of the class, in the base frame at q = 0 (all unit vectors; lengths in m).
struct AnalyticIkGeometry {
  Vector3 z1, o1;           ///< axis 1: direction and a point
  Vector3 u;                ///< direction of axis 2 (axis 3 is parallel: sign s3)
  double s3 = 1;            ///< +1 when axis 3 points the way of axis 2, -1 when opposite
  Vector3 f;                ///< z1 x u: with z1 it spans the plane the arm moves in
  double forward_sign = 1;  ///< +1 when frame 1's x axis points along f (front = that side)
  double beta = 0;          ///< u . (c0 - o1): the shoulder offset along axis 2 [m]
  double shoulder_x = 0, shoulder_y = 0;  ///< axis 2 in the arm plane (f, z1), relative to o1
  double a_x = 0, a_y = 0;                ///< axis 2 -> axis 3 in the arm plane
  double b_x = 0, b_y = 0;                ///< axis 3 -> wrist centre in the arm plane
  double upper_arm = 0;                   ///< |a| [m]
  double forearm = 0;                     ///< |b| [m]
  double cos_psi = 1, sin_psi = 0;        ///< angle from a to b at q = 0
  double psi = 0;                         ///< that angle [rad]
  Vector3 c0;                             ///< wrist centre at q = 0 (base frame)
  Vector3 c_F;                            ///< wrist centre in the flange frame
  Rotation R_home;                        ///< flange rotation at q = 0 (base frame)
  Vector3 w4, w5, w6;                     ///< wrist axis directions at q = 0
  Vector3 w5_x_w6;
  double w5_dot_w6 = 0;
  double wrist_a = 1, wrist_b = 0, wrist_c = 0;  ///< w4 . exp(w5 q5) w6 = a cos + b sin + c
  double wrist_m = 1;                            ///< hypot(a, b)
  double cos_psi5 = 1, sin_psi5 = 0;             ///< q5 where axes 4 and 6 align (psi5)
  double psi5 = 0;                               ///< rad
  double noflip_sign = 1;           ///< noflip: q5 = psi5 + noflip_sign * gamma, gamma in [0, pi]
  bool perpendicular_wrist = true;  ///< w4 _|_ w5 _|_ w6: the flip is (q4+pi, 2 psi5-q5, q6+pi)
  Vector3 x4, x6;                   ///< unit vectors perpendicular to w4 and w6
  /// The fast path of a perpendicular wrist: with Z = [u, z1 x u, z1] (turns about z1 and u are
  /// Rz and Rx in Z), E = [w5, w4 x w5, w4] (turns about w4 and w5 are Rz and Rx in E) and
  /// K = Rx(-psi5) (turns w4 onto w6), the wrist rotation in E is the ZXZ Euler product
  /// N = Ct Rx(-(q2 + s3 q3)) Rz(-q1) Q = Rz(q4) Rx(q5 - psi5) Rz(q6), Q = Zt R_BF H.
  bool zxz_wrist = false;
  Rotation Zt, Ct, H;  ///< Z^T, E^T Z, R_home^T E K
};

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
  /// A regular pose of a ZXZ wrist is solved four arm solutions at a time in the lanes of one
  /// vector (AVX2 where the processor has it); anything else takes solveGeneral.
  void solve(const Pose& X_BF, const JointVector& reference, AnalyticIkSolutions& out,
             int only_branch = -1) const;
  /// The same answer one branch after the other, for every pose (singular, out of reach, any
  /// spherical wrist).
  void solveGeneral(const Pose& X_BF, const JointVector& reference, AnalyticIkSolutions& out,
                    int only_branch = -1) const;
  /// A regular pose of a ZXZ wrist (at least one arm solution, none singular) solved in lanes;
  /// false for anything else, which solve() gives. No heap allocation.
  bool solveLanes(const Pose& X_BF, AnalyticIkLanes& out) const;
  /// solve with a given lane kernel (tests compare the baseline and the AVX2 one; nullptr: the
  /// general path only). solve() passes this processor's kernel.
  void solveWith(detail::IkLaneKernel kernel, const Pose& X_BF, const JointVector& reference,
                 AnalyticIkSolutions& out, int only_branch = -1) const;

  const AnalyticIkGeometry& geometry() const { return g_; }

 private:
  AnalyticIk() = default;
  /// q4, q5, q6 of one wrist branch (flip or not) from the ZXZ matrix N (zxz_wrist only).
  void solveWristZxz(const Rotation& N, double q1, double q2, double q3,
                     const JointVector& reference, IkSolution& sol, bool flip = false) const;
  AnalyticIkGeometry g_;
  detail::IkLaneKernel lane_kernel_ = nullptr;  ///< nullptr: no lane path for this geometry
};

}  // namespace pickplace
