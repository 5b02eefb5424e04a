#pragma once
// The regular case of the closed form, four arm solutions at once: lane l = 2 shoulder + elbow
// solves joints 1-3 of branches 2l and 2l + 1, and the wrist of both (the flip by its exact
// formula), into AnalyticIkLanes (lanes l and 4 + l). AnalyticIk::solve takes this path for a ZXZ
// wrist away from the shoulder singularity and the general one (analytic_ik.cpp) for everything
// else, including every pose where a lane turns out singular at the folded elbow or the wrist.
//
// The same steps, in the same order, as the general path: see analytic_ik.cpp for what each
// means. Compiled twice (for the baseline and for AVX2 and FMA, chosen at run time by
// cpuHasAvx2Fma, core/cpu_features.hpp); nothing but inline code and plain structs inside, so
// no AVX instruction leaks into code that runs on a processor without it.
#include <array>

#include "core/cpu_features.hpp"
#include "pickplace/kinematics/analytic_ik.hpp"

namespace pickplace::detail {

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
/// The best kernel for this processor.
IkLaneKernel bestIkLaneKernel();

}  // namespace pickplace::detail
