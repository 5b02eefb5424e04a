#pragma once
// What the closed form needs to know about an arm of its class, read once from the model at
// q = 0 (analytic_ik_geometry.cpp), and the lane kernel this processor solves it with.
#include <array>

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

struct AnalyticIkGeometry;

/// The UR class's wrist (analytic_ik_ur.cpp): axis 4 parallel to axes 2 and 3, axis 5
/// perpendicular to it, axis 6 perpendicular to axis 5 and meeting it in the wrist centre c0.
struct UrWristGeometry {
  /// R_home^T [w6, w5, w6 x w5]: with Zt, P = Zt R_BF H gives axis 6 (column 0) and the two
  /// directions about it (columns 1, 2) in Z = [u, f, z1].
  Rotation H;
  double w5_f = 0, w5_z = 0;  ///< axis 5 at q = 0 in the arm plane (along f and z1)
  double c_x = 0, c_y = 0;    ///< axis 4 -> wrist centre in the arm plane at q = 0 [m]
  double s4 = 1;              ///< +1 when axis 4 points the way of axis 2, -1 when opposite
  /// The lane kernel for regular poses on this processor (analytic_ik_ur.hpp), nullptr where no
  /// vector code is built.
  bool (*lane_kernel)(const AnalyticIkGeometry&, const Pose&, AnalyticIkLanes&) = nullptr;
};

/// Geometry of the class, in the base frame at q = 0 (all unit vectors; lengths in m). The UR
/// class shares the arm (joint 1 and the planar arm of joints 2 and 3, whose forearm then ends
/// on axis 4, not at the wrist centre) and psi5, noflip_sign; its wrist is `ur`.
struct AnalyticIkGeometry {
  AnalyticIkClass ik_class = AnalyticIkClass::SphericalWrist;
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

  UrWristGeometry ur;  ///< the UR class only
};

/// Every joint axis at q = 0 in the base frame (joint i turns about axis i), and the tolerances
/// of the class conditions for an arm of this size.
struct AxesAtZero {
  std::array<Vector3, kDof> p, w;  ///< a point on each axis and its direction
  Vector3 x1;                      ///< frame 1's x axis: the shoulder's front
  Pose flange;                     ///< X_BF at q = 0
  double tol_angle = 1e-9;         ///< |sin| or |cos| of an angle [-]
  double tol_length = 1e-9;        ///< m, relative to the arm's size
};
AxesAtZero axesAtZero(const RobotModel& model);

/// Joint 1 and the planar arm of joints 2 and 3 from axis 2 to `forearm_end` (the wrist centre
/// c0 of a spherical wrist; a point of axis 4 for the UR class), with c0 the point whose
/// distance along axis 2 from axis 1 is the shoulder offset.
Result<void> readArm(const AxesAtZero& a, const Vector3& c0, const Vector3& forearm_end,
                     AnalyticIkGeometry& g);
/// Axis 1 perpendicular to axis 2, axes 2 and 3 parallel: the arm of both classes.
Result<void> checkArmAxes(const AxesAtZero& a);
/// The angle [deg] whose sine is |s|, for the messages.
double degreesOfSine(double s);

/// The geometry of a model of the class, or an error naming the first condition that fails.
Result<AnalyticIkGeometry> readAnalyticIkGeometry(const RobotModel& model);

}  // namespace pickplace
