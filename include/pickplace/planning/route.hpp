#pragma once
// A collision-free joint move: the path (joint_path.hpp), then timed as one path (docs/routing.md).
//
// Every profile but the scurve: the polyline's inner corners are rounded (motion/corner_path.hpp:
// a curvature-continuous blend inside the triangle of the corner and the two points at half the
// shorter adjacent segment), each blend checked free by the continuous bound; a blend found in
// contact is halved, up to 8 times, and then the corner is passed at rest (sharp: the
// straight lines on both sides were checked free by the path search). Each stretch between
// stops is then timed by TOPP-RA under the joint velocity and acceleration limits times the
// speed fraction (v s, a s^2), from rest to rest (motion/path_move.hpp). Jerk is not limited.
//
// The scurve (jerk-limited) keeps the per-segment timing (path_timing.hpp): one quintic
// segment per waypoint pair within velocity, acceleration and jerk, the timed curve checked
// free, and where a segment's curve comes too close, its ends passed at rest.
#include <vector>

#include "pickplace/motion/path_move.hpp"
#include "pickplace/planning/joint_path.hpp"
#include "pickplace/planning/path_timing.hpp"

namespace pickplace {

struct RouteRequest {
  JointVector from = JointVector::Zero();  ///< rad, at rest
  JointVector to = JointVector::Zero();    ///< rad, at rest
  ProfileType profile = ProfileType::Quintic;
  double speed = 1.0;  ///< fraction (0, 1] of the joint limits
  JointPathOptions path;
};

struct Route {
  /// Every profile but the scurve: one timed path per stretch between stops, back to back.
  std::vector<PathMove> paths;
  /// The scurve: one move per segment, back to back (empty otherwise).
  std::vector<JointMove> moves;
  JointPath path;  ///< the waypoints the route passes (or rounds)
  /// rad per waypoint: the blend length each corner got (0 at the ends and at the stops).
  std::vector<double> blends;
  int stops = 0;                  ///< inner waypoints passed at rest
  double duration() const;        ///< s
  JointState at(double t) const;  ///< q, qd, qdd, qddd at t in [0, duration] (held outside)
};

/// The free path, timed and checked. Errors as planJointPath's (ErrorKind::Collision), a speed
/// outside (0, 1].
Result<Route> routeJointMove(const RobotModel& robot, const ConfigurationValidity& validity,
                             const RouteRequest& request);

/// The per-segment timing of a path (the scurve's, and the reference the one-path timing is
/// measured against): timeJointPath through the waypoints, every segment whose timed curve is
/// found in contact stopped at both ends, until none is. `stops` gets the inner waypoints passed
/// at rest.
Result<std::vector<JointMove>> timeRouteBySegments(const RobotModel& robot,
                                                   const ConfigurationValidity& validity,
                                                   const std::vector<JointVector>& waypoints,
                                                   const RouteRequest& request, int* stops);

/// The first moment a timed move comes closer than the clearance, or a negative number.
double firstContact(const ConfigurationValidity& validity, const JointMove& move,
                    const ContinuousCheck& check);

}  // namespace pickplace
