// The closed-form solver: the geometry read once (analytic_ik_geometry.cpp), a regular pose of
// a ZXZ wrist solved four arm solutions at a time in the lanes of one vector
// (analytic_ik_lanes.cpp), everything else one branch after the other (analytic_ik_general.cpp).
// Here: the choice between the two and the layouts they answer in.
#include "pickplace/kinematics/analytic_ik.hpp"

#include <cmath>
#include <utility>

#include "kinematics/analytic_ik_general.hpp"
#include "kinematics/analytic_ik_geometry.hpp"
#include "kinematics/analytic_ik_lanes.hpp"
#include "kinematics/analytic_ik_ur.hpp"

namespace pickplace {
namespace {

/// The lane path: false when the pose is not regular, for solveGeneral.
bool solveRegular(const AnalyticIkGeometry& g, detail::IkLaneKernel kernel, const Pose& X_BF,
                  AnalyticIkLanes& out) {
  const Rotation R = X_BF.linear();
  const Vector3 r = X_BF.translation() + R * g.c_F - g.o1;
  detail::IkLaneInput in;
  in.alpha1 = g.u.dot(r);
  in.alpha2 = g.f.dot(r);
  in.h = g.z1.dot(r);
  const double rho2 = in.alpha1 * in.alpha1 + in.alpha2 * in.alpha2;
  if (rho2 < kShoulderSingularTolerance * kShoulderSingularTolerance) return false;
  const double rho = std::sqrt(rho2);
  const double S2 = (rho - std::abs(g.beta)) * (rho + std::abs(g.beta));
  if (S2 < 0) return false;
  in.S = std::sqrt(S2);
  in.inv_rho2 = 1 / rho2;
  const Vector3 q0 = g.Zt * (R * g.H.col(0)), q2 = g.Zt * (R * g.H.col(2));
  in.Q_col0 = {q0.x(), q0.y(), q0.z()};
  in.Q_col2 = {q2.x(), q2.y(), q2.z()};
  return kernel(g, in, out) && out.valid != 0;
}

}  // namespace

const char* analyticIkClassName(AnalyticIkClass ik_class) {
  return ik_class == AnalyticIkClass::UrWrist ? "ur" : "opw";
}

int branchIndex(const Branch& branch) {
  return (branch.shoulder == Shoulder::Back ? 4 : 0) + (branch.elbow == Elbow::Down ? 2 : 0) +
         (branch.wrist == Wrist::Flip ? 1 : 0);
}

AnalyticIk::AnalyticIk(std::shared_ptr<const AnalyticIkGeometry> geometry)
    : geometry_(std::move(geometry)) {}

Result<AnalyticIk> AnalyticIk::create(const RobotModel& model) {
  PICKPLACE_TRY(AnalyticIkGeometry g, readAnalyticIkGeometry(model));
  return AnalyticIk(std::make_shared<const AnalyticIkGeometry>(std::move(g)));
}

AnalyticIkClass AnalyticIk::ikClass() const {
  return geometry_->ik_class;
}

double AnalyticIk::wristCentreReach() const {
  const AnalyticIkGeometry& g = *geometry_;
  // The planar arm turns freely about axis 2: the farthest the wrist centre gets along f is the
  // shoulder's own distance plus the stretched arm (plus, for the UR class, axis 4 to the
  // wrist centre); across the arm plane it keeps the shoulder offset.
  double arm = g.upper_arm + g.forearm;
  if (g.ik_class == AnalyticIkClass::UrWrist) arm += std::hypot(g.ur.c_x, g.ur.c_y);
  return std::hypot(std::abs(g.shoulder_x) + arm, g.beta);
}

void AnalyticIk::solve(const Pose& X_BF, const JointVector& reference, AnalyticIkSolutions& out,
                       int only_branch) const {
  solveWith(geometry_->lane_kernel, *geometry_, X_BF, reference, out, only_branch);
}

void lanesToSolutions(const AnalyticIkLanes& lanes, AnalyticIkSolutions& out) {
  out.valid_count = 0;
  out.failure = IkFailure::None;
  out.reach_bound = ReachBound::None;
  out.out_of_reach_by = 0;
  for (int b = 0; b < kIkBranches; ++b) {
    const auto bi = static_cast<size_t>(b), l = static_cast<size_t>(laneOfBranch(b));
    out.valid[bi] = (lanes.valid >> l & 1) != 0;
    if (!out.valid[bi]) continue;
    ++out.valid_count;
    IkSolution& sol = out.solutions[bi];
    for (size_t j = 0; j < static_cast<size_t>(kDof); ++j) {
      sol.q[static_cast<Eigen::Index>(j)] = lanes.q[j][l];
    }
    sol.branch = branchFromIndex(b);
    sol.within_limits = false;
    sol.has_branch = true;
    sol.singularity = {lanes.wrist[l], lanes.shoulder, lanes.elbow[l]};
  }
}

void solutionsToLanes(const AnalyticIkSolutions& solutions, AnalyticIkLanes& out) {
  out.valid = 0;
  out.shoulder = 0;
  for (int b = 0; b < kIkBranches; ++b) {
    const auto bi = static_cast<size_t>(b), l = static_cast<size_t>(laneOfBranch(b));
    const bool valid = solutions.valid[bi];
    const IkSolution& sol = solutions.solutions[bi];
    for (size_t j = 0; j < static_cast<size_t>(kDof); ++j) {
      out.q[j][l] = valid ? sol.q[static_cast<Eigen::Index>(j)] : 0.0;
    }
    out.wrist[l] = valid ? sol.singularity.wrist : 0.0;
    out.elbow[l] = valid ? sol.singularity.elbow : 0.0;
    if (!valid) continue;
    out.valid |= 1 << l;
    out.shoulder = sol.singularity.shoulder;
  }
}

bool solveLanes(const AnalyticIkGeometry& g, const Pose& X_BF, AnalyticIkLanes& out) {
  if (g.ik_class == AnalyticIkClass::UrWrist) {
    return g.ur.lane_kernel != nullptr && g.ur.lane_kernel(g, X_BF, out);
  }
  return g.lane_kernel != nullptr && solveRegular(g, g.lane_kernel, X_BF, out);
}

void solveWith(detail::IkLaneKernel kernel, const AnalyticIkGeometry& g, const Pose& X_BF,
               const JointVector& reference, AnalyticIkSolutions& out, int only_branch) {
  if (g.ik_class == AnalyticIkClass::UrWrist) {
    // `kernel` is the spherical wrist's (nullptr here); the UR class has its own, g.ur's
    // (nullptr where no vector code is built: solveUr only).
    AnalyticIkLanes lanes;
    if (g.ur.lane_kernel != nullptr && g.ur.lane_kernel(g, X_BF, lanes)) {
      if (only_branch >= 0 && only_branch < kIkBranches) {
        const int arm = only_branch / 2;
        lanes.valid &= 1 << arm | 1 << (4 + arm);
      }
      if (lanes.valid != 0) {
        lanesToSolutions(lanes, out);
        return;
      }
    }
    solveUr(g, X_BF, reference, out, only_branch);
    return;
  }
  AnalyticIkLanes lanes;
  if (kernel != nullptr && g.zxz_wrist && solveRegular(g, kernel, X_BF, lanes)) {
    // One branch wanted: the lanes solve all four arm solutions at the cost of about one, so
    // keep the two of its shoulder and elbow (the same numbers as the full solve).
    if (only_branch >= 0 && only_branch < kIkBranches) {
      const int arm = only_branch / 2;
      lanes.valid &= 1 << arm | 1 << (4 + arm);
    }
    if (lanes.valid != 0) {
      lanesToSolutions(lanes, out);
      return;
    }
  }
  solveGeneral(g, X_BF, reference, out, only_branch);
}

}  // namespace pickplace
