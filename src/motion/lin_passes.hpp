#pragma once
// The passes of the line planner, in the order planCartesianMove (cartesian_move.cpp) runs them,
// one file each:
//   lin_request.cpp        the request check, and the IK branch of the start kept along the line
//   lin_timing.cpp         the nominal path profile sigma(t) under the TCP limits
//   lin_knots.cpp          knot sampling: IK along the line on that branch, each knot the 2 pi
//                          representative nearest to the one before, intervals that jump
//                          bisected, the place where the line becomes impossible located
//   lin_derivatives.cpp    dq/dsigma (Jacobian) and d2q/dsigma2 (differences) at the knots
//   lin_refine.cpp         refinement: knots added where the interpolated TCP leaves the line
//                          (and, for the re-timing grid, where dq/dsigma bends)
//   lin_retime.cpp         the joint limits under the nominal timing; where they are over, the
//                          line sampled again on a grid by its path (sampleGridKnots) and
//                          re-timed over it by TOPP-RA (motion/path_parameterization.hpp)
//   lin_between_knots.cpp  the final check between the knots (CartesianMove::checkBetweenKnots)
// Internal to src/motion.
#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "pickplace/core/error.hpp"
#include "pickplace/core/types.hpp"
#include "pickplace/kinematics/analytic_ik.hpp"
#include "pickplace/kinematics/ik.hpp"
#include "pickplace/motion/cartesian_move.hpp"
#include "pickplace/motion/path_parameterization.hpp"
#include "pickplace/motion/profiles.hpp"
#include "pickplace/robot/robot_model.hpp"

namespace pickplace::detail {

inline constexpr double kMinSigmaStep = 1e-12;  ///< bisection floor of the knot intervals

/// Whether a line slowed from `nominal` to `longer` seconds is worth a warning: by more than
/// 0.1 % and 1 us, so that the two durations printed to the microsecond differ (a 60 mm tool
/// slows every line by a few hundredths of a percent: noise).
inline bool slowdownWorthSaying(double longer, double nominal) {
  return longer - nominal > std::max(1e-6, 1e-3 * nominal);
}

using LinKnots = std::vector<LinKnot>;
using Twist = Eigen::Matrix<double, 6, 1>;  ///< [v; omega]

/// The error of a line that cannot be planned, at sigma: "lin fails at 42.000 mm of 100.000 mm
/// along the line (42.0 %): why", also in the caller's CartesianFailure when given.
class LinFailure {
 public:
  LinFailure(double length, CartesianFailure* out) : length_(length), out_(out) {}
  tl::unexpected<Error> at(double sigma, const std::string& why, ErrorKind kind) const;

 private:
  double length_;  ///< m
  CartesianFailure* out_;
};

// --- the request (lin_request.cpp) ---

/// The poses, profile, limits, fraction and period, and the start configuration at `from`.
Result<void> checkLinRequest(const RobotModel& model, const CartesianMoveRequest& r);
/// The branch of the analytic solution at `from` that is the start configuration (the default
/// branch for a numeric solver, whose solutions have none).
Result<Branch> startBranch(const IkSolver& ik, const CartesianMoveRequest& r);

// --- nominal timing (lin_timing.cpp) ---

struct NominalTiming {
  Profile profile;      ///< sigma(t), rest to rest from 0 to 1
  ProfileLimits path;   ///< the TCP limits as limits of sigma [1/s, 1/s^2, 1/s^3]
  double duration = 0;  ///< s
};

Result<NominalTiming> nominalTiming(const LinLine& line, const CartesianLimits& limits,
                                    ProfileType type);
/// The nominal time at which sigma is reached, by bisection in [lo, hi] (sigma(t) increases).
double nominalTime(const Profile& nominal, double sigma, double lo, double hi);

// --- knot sampling (lin_knots.cpp) ---

/// IK along the line on one branch. The hot path: the closed-form solver for that branch, the
/// 2 pi representative nearest to the previous knot; anything unusual (no solution, limits)
/// goes through the IkSolver facade, which also words the reason.
class LineIk {
 public:
  LineIk(const RobotModel& model, const IkSolver& ik, const LinLine& line, const Branch& branch,
         const LinFailure& failure);

  /// The configuration at sigma nearest to `reference` (the previous knot) of the two wrist
  /// solutions of the branch's shoulder and elbow, or why there is none: a joint limit, the
  /// workspace, the branch.
  Result<IkSolution> solveAt(double sigma, const JointVector& reference);
  /// Where IK starts failing between a good sigma and a failing one, by bisection; the reason
  /// of the sample that failed first (it says by how much).
  tl::unexpected<Error> locateFailure(double good, JointVector q_good, double bad,
                                      const Error& why);
  /// Where the wrist label flips from `wrist` between sigma `before` (joints q_before) and
  /// `after`, by bisection to 1e-9.
  double locateWristFlip(double before, JointVector q_before, double after, Wrist wrist);
  /// IK solutions computed so far.
  int solves() const { return solves_; }
  const Branch& branch() const { return branch_; }
  bool analytic() const { return ik_.isAnalytic(); }

 private:
  const IkSolver& ik_;
  const LinLine& line_;
  const LinFailure& failure_;
  Branch branch_;
  std::optional<AnalyticIk> raw_;
  Pose X_BW, X_TF;
  int branch_index_ = 0;
  JointVector q_min_, q_max_;
  AnalyticIkSolutions scratch_;
  int solves_ = 0;
};

/// The knots from `start` at sigma = 0 to the end: one per sample period of the nominal
/// timing, bisected where the joints move more than kMaxKnotStep between two. `wrist_flips`
/// receives the sigma of every passage through the wrist singularity (the wrist label flips
/// there while the joints go on continuously).
Result<void> sampleKnots(LineIk& ik, const NominalTiming& timing, const JointVector& start,
                         double sample_period, const LinFailure& failure, LinKnots& knots,
                         std::vector<double>& wrist_flips);
/// The grid of a line that the joints limit, for its re-timing: by the path, not by the
/// nominal time (a faster nominal profile would leave fewer knots): one knot per kGridSpacing of
/// TCP travel or kGridAngle of rotation, at least kMinGridKnots, bisected where the joints move
/// more than kGridJointStep between two (where the joint path bends); the same grid for every
/// TCP limit.
Result<void> sampleGridKnots(LineIk& ik, const LinLine& line, const NominalTiming& timing,
                             const JointVector& start, const LinFailure& failure, LinKnots& knots);

// --- differentiation (lin_derivatives.cpp) ---

/// The line's twist per unit sigma, constant in the world frame.
Twist lineTwist(const LinLine& line);
/// dq/dsigma and d2q/dsigma2 of every knot.
void differentiateKnots(const RobotModel& model, const Twist& twist, LinKnots& knots);

// --- refinement (lin_refine.cpp) ---

/// Knots added (and the derivatives redone) where the TCP of the interpolated joints leaves the
/// line at an interval's midpoint, up to 8 passes; `nominal` times the new knots.
Result<void> refineOnLine(const RobotModel& model, const LinLine& line, const Twist& twist,
                          const Profile& nominal, LineIk& ik, const LinFailure& failure,
                          LinKnots& knots);

/// Knots added (and the derivatives redone) where dq/dsigma changes by more than kBendChange of
/// its size between two knots, up to 16 passes: the re-timing holds each interval's path
/// acceleration to the limits at both its ends, so an interval over which dq/dsigma grows (next
/// to a singularity) would be held to its worst end.
Result<void> refineBends(const RobotModel& model, const Twist& twist, const Profile& nominal,
                         LineIk& ik, LinKnots& knots);

// --- re-timing (lin_retime.cpp) ---

/// Some joint over kRetimeMargin of its limit [rad/s, rad/s^2] at a knot under the nominal
/// timing.
bool overLimitsAtNominal(const LinKnots& knots, const Profile& nominal, const JointVector& v_max,
                         const JointVector& a_max);

/// The re-timed law: piecewise constant path acceleration over the knots.
struct Retiming {
  std::vector<double> time_knots;              ///< t at each knot [s]
  std::vector<double> rate_knots;              ///< dsigma/dt at each knot [1/s]
  std::vector<unsigned char> follows_nominal;  ///< per interval: 1 where not slowed
  double duration = 0;                         ///< s
  double slow_from = 0, slow_to = 1;           ///< sigma where it was slowed down
  std::vector<PathBindingSpan> bindings;       ///< which limit binds where (s = sigma)
};

/// sigma re-timed under every joint's limits [rad/s, rad/s^2] and the TCP limits; an error
/// where the line would have to be slower than kSlowestFraction of its speed.
Result<Retiming> retime(const LinKnots& knots, const NominalTiming& timing,
                        const JointVector& v_max, const JointVector& a_max,
                        const LinFailure& failure);

}  // namespace pickplace::detail
