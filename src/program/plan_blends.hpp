#pragma once
// Zones in the planner: which end points are rounded, and the blend of one move into the next
// (motion/blend.hpp) with the stages' times and the report's warning where a zone had to
// shrink. Private to src/program (planner.cpp calls it).
#include <string>
#include <vector>

#include "pickplace/core/error.hpp"
#include "pickplace/program/planner.hpp"

namespace pickplace {

/// The zone radius [m] step `index` ends with as planned: its own zone when it is a move
/// followed by another move, else 0 (a fine point: before a grip, release or wait, and at the
/// last step).
double plannedZone(const std::vector<Step>& steps, size_t index);

/// The moves the blend joins: the stage (and its step) whose end point is rounded, and the
/// stage just planned, whose move is the trajectory's last segment.
struct BlendedPair {
  const Step& previous_step;
  const Step& next_step;
  Stage& previous;
  Stage& next;
  std::string where;  ///< the previous stage for messages: "task 1 (pick cube), stage 'above pick'"
};

/// Blends the trajectory's last segment into the one before it as far as previous.zone_m
/// allows: next.start_s and next.end_s move back by the overlap, previous.blend is set (where no
/// blend is possible previous.zone_m becomes 0: a fine point), and `warnings` gets a
/// sentence where the blend is smaller than the zone (or none is possible: the arm stops).
Result<void> blendLastMove(const RobotModel& model, double dt, Trajectory& trajectory,
                           BlendedPair pair, std::vector<std::string>& warnings);

}  // namespace pickplace
