// Path, timing and the check of the timed curve (route.hpp).
#include "pickplace/planning/route.hpp"

#include <algorithm>

namespace pickplace {

double Route::duration() const {
  double sum = 0;
  for (const JointMove& m : moves) sum += m.duration;
  return sum;
}

double firstContact(const ConfigurationValidity& validity, const JointMove& move,
                    const ContinuousCheck& check) {
  JointVector peak;
  for (int i = 0; i < kDof; ++i) peak[i] = move.joints[static_cast<size_t>(i)].peaks().velocity;
  return firstContact(
      validity, [&](double t) { return move.at(t).q; }, move.duration, peak, check);
}

Result<Route> routeJointMove(const RobotModel& robot, const ConfigurationValidity& validity,
                             const RouteRequest& request) {
  Route route;
  PICKPLACE_TRY(route.path, planJointPath(robot, validity, request.from, request.to, request.path));
  PathTimingRequest timing;
  timing.waypoints = route.path.waypoints;
  timing.profile = request.profile;
  timing.speed = request.speed;
  timing.stop_at.assign(timing.waypoints.size(), false);
  timing.stop_at.front() = timing.stop_at.back() = true;
  // Each round stops at the ends of every segment found in contact; with every waypoint a stop
  // the curve is the checked polyline, so this ends.
  for (;;) {
    PICKPLACE_TRY(route.moves, timeJointPath(robot, timing));
    bool changed = false;
    for (size_t k = 0; k < route.moves.size(); ++k) {
      if (timing.stop_at[k] && timing.stop_at[k + 1]) continue;  // on the straight line
      if (firstContact(validity, route.moves[k], request.path.check) < 0) continue;
      timing.stop_at[k] = timing.stop_at[k + 1] = true;
      changed = true;
    }
    if (!changed) break;
  }
  route.stops =
      static_cast<int>(std::count(timing.stop_at.begin() + 1, timing.stop_at.end() - 1, true));
  return route;
}

}  // namespace pickplace
