#pragma once
// A collision-free joint move: the path (joint_path.hpp), timed through its waypoints without
// stopping (path_timing.hpp), and the timed curve checked free by the continuous bound; where a
// segment's curve comes too close, its ends are passed at rest (that segment then runs on the
// checked straight line) and the path is timed again.
#include <vector>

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
  std::vector<JointMove> moves;  ///< one per segment, back to back
  JointPath path;                ///< the waypoints the moves pass
  int stops = 0;                 ///< inner waypoints passed at rest
  double duration() const;       ///< s
};

/// The free path, timed and checked. Errors as planJointPath's (ErrorKind::Collision).
Result<Route> routeJointMove(const RobotModel& robot, const ConfigurationValidity& validity,
                             const RouteRequest& request);

/// The first moment a timed move comes closer than the clearance, or a negative number.
double firstContact(const ConfigurationValidity& validity, const JointMove& move,
                    const ContinuousCheck& check);

}  // namespace pickplace
