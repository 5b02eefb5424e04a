#pragma once
// The regular case of the closed form, four arm solutions at once: lane l = 2 shoulder + elbow
// solves joints 1-3 of branches 2l and 2l + 1, and the wrist of both (the flip by its exact
// formula), into AnalyticIkLanes (lanes l and 4 + l). AnalyticIk::solve takes this path for a ZXZ
// wrist away from the shoulder singularity and the general one (analytic_ik_general.cpp) for
// everything else, including every pose where a lane turns out singular at the folded elbow or
// the wrist.
//
// The same steps, in the same order, as the general path: see analytic_ik_general.cpp for what
// each means. The kernel (analytic_ik_lanes.cpp) is compiled twice (for the baseline and for
// AVX2 and FMA, chosen at run time by cpuHasAvx2Fma, core/cpu_features.hpp); nothing but inline
// code and plain structs inside, so no AVX instruction leaks into code that runs on a processor
// without it.
#include <array>

#include "core/cpu_features.hpp"
#include "kinematics/analytic_ik_geometry.hpp"
#include "pickplace/kinematics/analytic_ik.hpp"

namespace pickplace {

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

/// A regular pose of a ZXZ wrist (at least one arm solution, none singular) solved in lanes by
/// g.lane_kernel; false for anything else, which solveGeneral gives. No heap allocation.
bool solveLanes(const AnalyticIkGeometry& g, const Pose& X_BF, AnalyticIkLanes& out);
/// AnalyticIk::solve with a given lane kernel (tests compare the baseline and the AVX2 one;
/// nullptr: the general path only). AnalyticIk::solve passes g.lane_kernel.
void solveWith(detail::IkLaneKernel kernel, const AnalyticIkGeometry& g, const Pose& X_BF,
               const JointVector& reference, AnalyticIkSolutions& out, int only_branch = -1);

namespace detail {

inline constexpr int kIkLanes = 4;

/// One pose, as the general path has it before joint 1.
struct IkLaneInput {
  double alpha1 = 0, alpha2 = 0, h = 0;      ///< wrist centre along u, f, z1 from axis 1 [m]
  double S = 0;                              ///< sqrt(rho^2 - beta^2) [m]
  double inv_rho2 = 0;                       ///< 1 / rho^2 [1/m^2]
  std::array<double, 3> Q_col0{}, Q_col2{};  ///< columns 0 and 2 of Q = Zt R_BF H
};

/// The kernel for the baseline instruction set (SSE2 on x86-64).
bool solveIkLanesBaseline(const AnalyticIkGeometry& g, const IkLaneInput& in, AnalyticIkLanes& out);
/// The kernel compiled for AVX2 and FMA, or nullptr where it is not built; call it only when
/// cpuHasAvx2Fma().
extern const IkLaneKernel solveIkLanesAvx2;
/// The best kernel for this processor; nullptr where no vector code is built.
IkLaneKernel bestIkLaneKernel();

}  // namespace detail
}  // namespace pickplace
