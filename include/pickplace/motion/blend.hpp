#pragma once
// Blending two moves through a zone (ABB's zones, KUKA's C_DIS, UR's blend radius): the next
// move starts before the previous one ends, and over the overlap both run at once with their
// joint velocities added (velocity superposition, as KUKA and MoveIt Pilz blend). It works for
// every pair of rest-to-rest moves a trajectory holds: PTP and LIN in any order.
//
// The overlap is the longest that keeps the blend where the zone allows it and the joints
// within their limits:
// - the path leaves the previous move only inside the sphere of radius R around its end point
//   (the corner) and joins the next one inside it: the overlap is at most the time the previous
//   move spends inside the sphere before its end and the time the next one spends inside it
//   after its start;
// - at most half of each move (so a move blended at both ends keeps a part of its own);
// - every sample of the blended part (at half the sample period) within the joint position
//   limits, the (programmed) velocity and the acceleration limits (and the jerk limits when
//   asked), and its TCP
//   within R of the corner; where a candidate is over, the overlap shrinks by a fifth and is
//   checked again.
// The result says what bound it: the zone, half a move, or the limits (a blend smaller than the
// zone allows, which the planner reports).
#include <string>

#include "pickplace/core/error.hpp"
#include "pickplace/motion/trajectory.hpp"
#include "pickplace/robot/robot_model.hpp"

namespace pickplace {

struct BlendRequest {
  double radius = 0;            ///< m, > 0: the zone around the previous move's end point
  double sample_period = 1e-3;  ///< s, > 0: the blend is checked at half of it
  /// Fraction (0, 1] of the joint velocity limits the blend keeps (the faster move's speed
  /// override: the arm never runs faster than programmed). Accelerations and jerks are held to
  /// the robot's own limits: turning the corner takes both moves' accelerations at once.
  double velocity_fraction = 1;
  bool check_jerk = false;  ///< also keep |qddd| within the (scaled) jerk limits
};

/// What bounds a blend's overlap.
enum class BlendBound : std::uint8_t {
  Zone,         ///< the sphere of radius R: the blend is as long as the zone allows
  HalfMove,     ///< half of one of the two moves: the zone is larger than the moves allow
  JointLimits,  ///< the superposed motion would exceed a joint limit or leave the sphere
};

struct Blend {
  double overlap = 0;       ///< s the next move starts before the previous one ends; 0: a stop
  double reach = 0;         ///< m: the farthest the blended TCP path comes from the corner
  double zone_overlap = 0;  ///< s the zone alone would allow
  BlendBound bound = BlendBound::Zone;
  std::string why;  ///< empty when bound is Zone, else why the blend is smaller (a phrase)
};

/// The blend of `previous` into `next` (two rest-to-rest segments meeting at the corner, in
/// that order; `previous` may itself be blended into the one before it). Errors for a radius
/// or sample period <= 0 or a fraction outside (0, 1].
Result<Blend> planBlend(const RobotModel& model, const Segment& previous, const Segment& next,
                        const BlendRequest& request);

}  // namespace pickplace
