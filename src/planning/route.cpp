// Path, rounding, timing and the checks (route.hpp).
#include "pickplace/planning/route.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <memory>

namespace pickplace {
namespace {

/// Of the shorter adjacent segment, the most a corner's blend takes on each side: blends of
/// neighbouring corners meet at most.
constexpr double kCornerFraction = 0.5;
/// A blend found in contact is halved at most this many times before the corner is a stop.
constexpr int kShrinks = 8;
/// Corners turning by more than about 170 degrees are stops: the blend would nearly stand still.
constexpr double kReversal = -0.985;

/// The blend of corner k at length l is free by the continuous bound.
bool blendFree(const ConfigurationValidity& validity, const std::vector<JointVector>& w, size_t k,
               double l, const ContinuousCheck& check) {
  auto corner = CornerPath::create({w[k - 1], w[k], w[k + 1]}, {0.0, l, 0.0});
  if (!corner) return false;
  for (const CornerPiece& p : corner->pieces()) {
    if (p.corner < 0) continue;  // the lines: parts of the checked segments
    const double at = firstContact(
        validity, [&](double u) { return corner->at(p.s0 + u).q; }, p.s1 - p.s0, p.speed_bound,
        check);
    if (at >= 0) return false;
  }
  return true;
}

/// The blend length of every waypoint (0: the ends, a stop), each blend checked free.
std::vector<double> cornerBlends(const ConfigurationValidity& validity,
                                 const std::vector<JointVector>& w, const ContinuousCheck& check) {
  const size_t n = w.size();
  std::vector<double> blend(n, 0.0);
  for (size_t k = 1; k + 1 < n; ++k) {
    const JointVector in = w[k] - w[k - 1], out = w[k + 1] - w[k];
    const double len_in = in.norm(), len_out = out.norm();
    if (in.dot(out) < kReversal * len_in * len_out) continue;  // turns back: a stop
    double l = kCornerFraction * std::min(len_in, len_out);
    for (int shrink = 0; shrink <= kShrinks; ++shrink, l *= 0.5) {
      if (blendFree(validity, w, k, l, check)) {
        blend[k] = l;
        break;
      }
    }
  }
  return blend;
}

/// Each stretch between stops rounded and timed as one path.
Result<std::vector<PathMove>> timeAsOnePath(const RobotModel& robot,
                                            const std::vector<JointVector>& w,
                                            const std::vector<double>& blend, double speed) {
  const JointVector v = robot.maxVelocities() * speed;
  const JointVector a = robot.maxAccelerations() * speed * speed;
  std::vector<PathMove> out;
  size_t from = 0;
  for (size_t k = 1; k < w.size(); ++k) {
    if (k + 1 < w.size() && blend[k] > 0) continue;
    std::vector<JointVector> stretch(w.begin() + static_cast<long>(from),
                                     w.begin() + static_cast<long>(k) + 1);
    std::vector<double> lengths(blend.begin() + static_cast<long>(from),
                                blend.begin() + static_cast<long>(k) + 1);
    lengths.front() = lengths.back() = 0;
    PICKPLACE_TRY(auto path, CornerPath::create(stretch, lengths));
    PICKPLACE_TRY(PathMove move,
                  PathMove::create(std::make_shared<const CornerPath>(std::move(path)), v, a));
    out.push_back(std::move(move));
    from = k;
  }
  return out;
}

}  // namespace

double Route::duration() const {
  double sum = 0;
  for (const PathMove& p : paths) sum += p.duration();
  for (const JointMove& m : moves) sum += m.duration;
  return sum;
}

JointState Route::at(double t) const {
  for (const PathMove& p : paths) {
    if (t <= p.duration() || &p == &paths.back()) return p.at(t);
    t -= p.duration();
  }
  for (const JointMove& m : moves) {
    if (t <= m.duration || &m == &moves.back()) return m.at(t);
    t -= m.duration;
  }
  JointState rest;
  rest.q = path.waypoints.empty() ? JointVector::Zero() : path.waypoints.back();
  return rest;
}

double firstContact(const ConfigurationValidity& validity, const JointMove& move,
                    const ContinuousCheck& check) {
  JointVector peak;
  for (int i = 0; i < kDof; ++i) peak[i] = move.joints[static_cast<size_t>(i)].peaks().velocity;
  return firstContact(
      validity, [&](double t) { return move.at(t).q; }, move.duration, peak, check);
}

Result<std::vector<JointMove>> timeRouteBySegments(const RobotModel& robot,
                                                   const ConfigurationValidity& validity,
                                                   const std::vector<JointVector>& waypoints,
                                                   const RouteRequest& request, int* stops) {
  PathTimingRequest timing;
  timing.waypoints = waypoints;
  timing.profile = request.profile;
  timing.speed = request.speed;
  timing.stop_at.assign(timing.waypoints.size(), false);
  timing.stop_at.front() = timing.stop_at.back() = true;
  std::vector<JointMove> moves;
  // Each round stops at the ends of every segment found in contact; with every waypoint a stop
  // the curve is the checked polyline, so this ends.
  for (;;) {
    PICKPLACE_TRY(moves, timeJointPath(robot, timing));
    bool changed = false;
    for (size_t k = 0; k < moves.size(); ++k) {
      if (timing.stop_at[k] && timing.stop_at[k + 1]) continue;  // on the straight line
      if (firstContact(validity, moves[k], request.path.check) < 0) continue;
      timing.stop_at[k] = timing.stop_at[k + 1] = true;
      changed = true;
    }
    if (!changed) break;
  }
  if (stops != nullptr)
    *stops =
        static_cast<int>(std::count(timing.stop_at.begin() + 1, timing.stop_at.end() - 1, true));
  return moves;
}

Result<Route> routeJointMove(const RobotModel& robot, const ConfigurationValidity& validity,
                             const RouteRequest& request) {
  if (!(request.speed > 0 && request.speed <= 1))
    return fail(fmt::format("the speed fraction must lie in (0, 1], got {:g}", request.speed));
  Route route;
  PICKPLACE_TRY(route.path, planJointPath(robot, validity, request.from, request.to, request.path));
  const std::vector<JointVector>& w = route.path.waypoints;
  if (request.profile == ProfileType::SCurve) {
    PICKPLACE_TRY(route.moves, timeRouteBySegments(robot, validity, w, request, &route.stops));
    route.blends.assign(w.size(), 0.0);
    return route;
  }
  route.blends = cornerBlends(validity, w, request.path.check);
  route.stops = static_cast<int>(std::count(route.blends.begin() + 1, route.blends.end() - 1, 0.0));
  PICKPLACE_TRY(route.paths, timeAsOnePath(robot, w, route.blends, request.speed));
  return route;
}

}  // namespace pickplace
