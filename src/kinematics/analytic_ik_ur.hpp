#pragma once
// The closed form of the UR class (analytic_ik_ur.cpp): axis 1 perpendicular to the parallel
// axes 2, 3 and 4, axis 5 perpendicular to axis 4, axis 6 perpendicular to axis 5 and meeting
// it in the wrist centre. Universal Robots' arms (UR3/5/10, CB3 and e-series) are of it; so is
// every arm of that geometry, whatever its DH rows say.
#include "kinematics/analytic_ik_geometry.hpp"
#include "pickplace/kinematics/analytic_ik.hpp"

namespace pickplace {

struct AnalyticIkLanes;
/// A regular pose of the UR class in lanes (analytic_ik_ur_lanes.cpp), in the layout IkSolver
/// consumes (analytic_ik_lanes.hpp); false for anything else (singular, the wrist centre at
/// the shoulder offset or on axis 1, nothing in reach), which solveUr gives.
using UrLaneKernel = bool (*)(const AnalyticIkGeometry&, const Pose& X_BF, AnalyticIkLanes&);
/// The AVX2 + FMA kernel where the processor has them, else the baseline one; nullptr where no
/// vector code is built.
UrLaneKernel bestUrLaneKernel();
UrLaneKernel baselineUrLaneKernel();

/// The geometry of the UR class from the axes at q = 0 (checkArmAxes already holds), or the
/// first condition that fails, e.g. "axis 4 is not parallel to axes 2 and 3 (12 deg apart)".
Result<AnalyticIkGeometry> readUrGeometry(const AxesAtZero& axes);

/// All 8 branches (or, with `only_branch` in [0, 8), the two of its shoulder and elbow) for the
/// flange pose in the base frame; `reference` resolves the singularities (joint 1 at the
/// shoulder, joint 6 at the wrist). No heap allocation. @pre X_BF is finite with an
/// orthonormal rotation, g.ik_class is UrWrist.
void solveUr(const AnalyticIkGeometry& g, const Pose& X_BF, const JointVector& reference,
             AnalyticIkSolutions& out, int only_branch = -1);

}  // namespace pickplace
