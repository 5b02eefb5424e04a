#pragma once
// What the closed form needs to know about an arm of its class, read once from the model at
// q = 0 (analytic_ik_geometry.cpp), and the lane kernel this processor solves it with.
#include "pickplace/core/error.hpp"
#include "pickplace/core/types.hpp"
#include "pickplace/kinematics/analytic_ik.hpp"
#include "pickplace/robot/robot_model.hpp"

namespace pickplace {

struct AnalyticIkLanes;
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

  /// Not geometry: the kernel that solves a regular pose of this arm in lanes on this
  /// processor (the AVX2 one where it has AVX2 and FMA); nullptr without a ZXZ wrist.
  detail::IkLaneKernel lane_kernel = nullptr;
};

/// The geometry of a model of the class, or an error naming the first condition that fails.
Result<AnalyticIkGeometry> readAnalyticIkGeometry(const RobotModel& model);

}  // namespace pickplace
