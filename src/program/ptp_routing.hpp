#pragma once
// The planner's hook for joint moves that would hit something (docs/routing.md): the cell as
// the program has it at each move (objects where the program left them, the one held), the
// check of the plain PTP by the continuous bound, and, only when that move collides and the
// task file avoids collisions, the routed moves that replace it. Lines are never routed.
#include <optional>
#include <string>
#include <vector>

#include "pickplace/core/error.hpp"
#include "pickplace/motion/joint_move.hpp"
#include "pickplace/motion/path_move.hpp"
#include "pickplace/program/task.hpp"
#include "pickplace/program/world.hpp"

namespace pickplace {

/// A PTP replaced by a collision-free path.
struct RoutedPtp {
  /// Back to back, from the PTP's start to its goal: the paths timed as one (every profile
  /// but the scurve), then the per-segment moves (the scurve).
  std::vector<PathMove> paths;
  std::vector<JointMove> moves;
  std::vector<std::string> around;  ///< what the plain move hits: "table", object names
  int waypoints = 0;                ///< inner waypoints of the path
};

class PtpRouting {
 public:
  explicit PtpRouting(const TaskFile& task);

  /// A grip attaches the object at the TCP (the one the step names, if it does), a release
  /// leaves the held object where the TCP puts it.
  void gripperAction(const Step& step, const JointVector& q);

  /// nullopt when `move` keeps clear of everything or the task does not avoid collisions;
  /// otherwise the routed moves, or an ErrorKind::Collision error naming what the move hits
  /// and why no way around it was found.
  Result<std::optional<RoutedPtp>> route(const Step& step, const JointMove& move) const;

 private:
  const TaskFile& task_;
  World world_;
  int held_ = -1;
  Pose X_TG_ = Pose::Identity();  ///< the held object's grasp frame in the TCP frame
};

}  // namespace pickplace
