#pragma once
// The closed form one branch after the other (analytic_ik_general.cpp): every pose, singular or
// out of reach, and every spherical wrist, perpendicular or oblique. AnalyticIk::solve takes it
// where the lanes (analytic_ik_lanes.hpp) do not apply; both give the same answer where they do.
#include "kinematics/analytic_ik_geometry.hpp"
#include "pickplace/kinematics/analytic_ik.hpp"

namespace pickplace {

/// All 8 branches (or, with `only_branch` in [0, 8), the two of its shoulder and elbow) for the
/// flange pose in the base frame; `reference` resolves the singularities. No heap allocation.
/// @pre X_BF is finite with an orthonormal rotation.
void solveGeneral(const AnalyticIkGeometry& g, const Pose& X_BF, const JointVector& reference,
                  AnalyticIkSolutions& out, int only_branch = -1);

}  // namespace pickplace
