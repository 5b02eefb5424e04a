#pragma once
// A collision-free path in joint space between two configurations: the straight joint line when
// it is free, otherwise OMPL's RRT-Connect (seeded: the same seed gives the same path) with the
// continuous segment check as its motion validator, then shortened (shortcuts between random
// points of the path, then every corner pulled towards its neighbours while the segments stay
// free). Every segment of the answer is checked free by the continuous bound
// (configuration_validity.hpp), not at a resolution.
#include <cstdint>
#include <vector>

#include "pickplace/core/error.hpp"
#include "pickplace/planning/configuration_validity.hpp"
#include "pickplace/robot/robot_model.hpp"

namespace pickplace {

struct JointPathOptions {
  ContinuousCheck check;   ///< the clearance every configuration of the path keeps
  std::uint32_t seed = 1;  ///< the sampler's and the shortcutter's seed
  double time_limit = 1;   ///< s: RRT-Connect gives up after this long
  /// rad: RRT-Connect's longest step (joint-space length); 0: OMPL's default, a fifth of the
  /// joint space's extent (3.8 rad for seed6r), whose long steps out of a shelf mostly fail.
  /// 1.2 measured best of 0.3-2.4 on the post and shelf cells (docs/routing.md).
  double range = 1.2;
  int shortcut_tries = 24;   ///< random shortcuts tried after the search
  int smoothing_passes = 3;  ///< passes pulling the corners in
};

struct JointPath {
  std::vector<JointVector> waypoints;  ///< from the start to the goal, both included, rad
  bool direct = false;                 ///< the straight line was free
  int clearance_queries = 0;           ///< how many configurations were checked
  double length() const;               ///< rad: the sum of the segments' Euclidean lengths
};

/// A free path from `from` to `to` within the joint limits. Errors (ErrorKind::Collision): the
/// start or the goal in contact (the sentence names what it touches: "the goal collides with
/// 'post'"), or no path within the time limit ("no collision-free path found in 1 s").
Result<JointPath> planJointPath(const RobotModel& robot, const ConfigurationValidity& validity,
                                const JointVector& from, const JointVector& to,
                                const JointPathOptions& options = {});

/// The path shortened in place: random shortcuts, then corners pulled in (as planJointPath).
void shortenJointPath(const ConfigurationValidity& validity, const JointPathOptions& options,
                      std::vector<JointVector>& waypoints, int& clearance_queries);

}  // namespace pickplace
