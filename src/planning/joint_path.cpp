// RRT-Connect from OMPL on the continuous check, then shortening (joint_path.hpp).
#include "pickplace/planning/joint_path.hpp"

#include <fmt/format.h>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include <atomic>
#include <mutex>
#include <random>

#include "planning/joint_space_nearest.hpp"

namespace pickplace {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

JointVector toJoints(const ob::State* state) {
  const auto* s = state->as<ob::RealVectorStateSpace::StateType>();
  JointVector q;
  for (int i = 0; i < kDof; ++i) q[i] = s->values[i];
  return q;
}

/// The library never prints: OMPL's console output off, once.
void silenceOmpl() {
  static std::once_flag once;
  std::call_once(once, [] { ompl::msg::noOutputHandler(); });
}

/// A uniform sampler with its own seed (OMPL's samplers draw theirs from a global generator).
class SeededSampler final : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint32_t seed) : RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

/// RRT-Connect whose own generator is seeded too.
class SeededRrtConnect final : public og::RRTConnect {
 public:
  SeededRrtConnect(const ob::SpaceInformationPtr& si, std::uint32_t seed) : RRTConnect(si) {
    rng_.setLocalSeed(seed);
  }
};

/// The continuous segment check as OMPL's motion validator.
class ContinuousMotionValidator final : public ob::MotionValidator {
 public:
  ContinuousMotionValidator(const ob::SpaceInformationPtr& si,
                            const ConfigurationValidity& validity, const ContinuousCheck& check,
                            std::atomic<int>& queries)
      : MotionValidator(si), validity_(validity), check_(check), queries_(queries) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    int n = 0;
    const bool free = segmentFree(validity_, toJoints(s1), toJoints(s2), check_, &n);
    queries_ += n;
    (free ? valid_ : invalid_)++;
    return free;
  }
  /// RRT-Connect does not ask for the last valid state; the start is a safe answer.
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    if (checkMotion(s1, s2)) return true;
    if (last_valid.first != nullptr) si_->copyState(last_valid.first, s1);
    last_valid.second = 0;
    return false;
  }

 private:
  const ConfigurationValidity& validity_;
  ContinuousCheck check_;
  std::atomic<int>& queries_;
};

/// A deterministic uniform number in [0, 1) (std::uniform_real_distribution is not the same
/// everywhere).
double unit(std::mt19937& rng) {
  return static_cast<double>(rng() >> 8) * 0x1p-24;
}

/// The point at arc length s along the path and the index of the segment it lies on.
JointVector pointAt(const std::vector<JointVector>& path, const std::vector<double>& arc, double s,
                    size_t& segment) {
  segment = 0;
  while (segment + 2 < path.size() && arc[segment + 1] < s) ++segment;
  const double length = arc[segment + 1] - arc[segment];
  const double u = length > 0 ? std::clamp((s - arc[segment]) / length, 0.0, 1.0) : 0.0;
  return path[segment] + u * (path[segment + 1] - path[segment]);
}

std::vector<double> arcLengths(const std::vector<JointVector>& path) {
  std::vector<double> arc(path.size(), 0.0);
  for (size_t i = 1; i < path.size(); ++i) arc[i] = arc[i - 1] + (path[i] - path[i - 1]).norm();
  return arc;
}

tl::unexpected<Error> blocked(const ConfigurationValidity& validity, const JointVector& q,
                              const char* which, const ContinuousCheck& check) {
  const double d = validity.clearance(q, std::numeric_limits<double>::infinity());
  const std::string what = obstacleLabel(validity.closestObstacle(q));
  if (d <= 0)
    return fail(ErrorKind::Collision, fmt::format("the {} collides with {}", which, what));
  return fail(ErrorKind::Collision,
              fmt::format("the {} is {:.1f} mm from {}, closer than the clearance {:.1f} mm", which,
                          d * 1e3, what, check.clearance * 1e3));
}

}  // namespace

double JointPath::length() const {
  double sum = 0;
  for (size_t i = 1; i < waypoints.size(); ++i) sum += (waypoints[i] - waypoints[i - 1]).norm();
  return sum;
}

void shortenJointPath(const ConfigurationValidity& validity, const JointPathOptions& options,
                      std::vector<JointVector>& path, int& queries) {
  std::mt19937 rng(options.seed);
  // Every answer kept: the smoothing passes ask again about the corners they could not move.
  struct Answer {
    JointVector a, b;
    bool free;
  };
  std::vector<Answer> answers;
  auto free = [&](const JointVector& a, const JointVector& b) {
    for (const Answer& known : answers) {
      if (known.a == a && known.b == b) return known.free;
    }
    const bool answer = segmentFree(validity, a, b, options.check, &queries);
    answers.push_back({a, b, answer});
    return answer;
  };
  // Greedy: from every kept point, straight to the farthest waypoint it sees.
  std::vector<JointVector> kept{path.front()};
  for (size_t i = 0; i + 1 < path.size();) {
    size_t j = path.size() - 1;
    while (j > i + 1 && !free(path[i], path[j])) --j;
    kept.push_back(path[j]);
    i = j;
  }
  path = std::move(kept);
  // Shortcuts between random points of the path (not only its corners).
  for (int attempt = 0; attempt < options.shortcut_tries && path.size() > 2; ++attempt) {
    const std::vector<double> arc = arcLengths(path);
    double s0 = unit(rng) * arc.back(), s1 = unit(rng) * arc.back();
    if (s0 > s1) std::swap(s0, s1);
    size_t i = 0, j = 0;
    const JointVector a = pointAt(path, arc, s0, i);
    const JointVector b = pointAt(path, arc, s1, j);
    if (i == j || !free(a, b)) continue;  // on one segment: nothing to gain
    std::vector<JointVector> next(path.begin(), path.begin() + static_cast<long>(i) + 1);
    next.push_back(a);
    next.push_back(b);
    next.insert(next.end(), path.begin() + static_cast<long>(j) + 1, path.end());
    // Drop points that coincide with their neighbour.
    std::vector<JointVector> unique{next.front()};
    for (size_t k = 1; k < next.size(); ++k) {
      if ((next[k] - unique.back()).norm() > 1e-9) unique.push_back(next[k]);
    }
    path = std::move(unique);
  }
  // Smoothing: pull every corner halfway to the midpoint of its neighbours while both of its
  // segments stay free; a corner that lines up with its neighbours goes.
  for (int pass = 0; pass < options.smoothing_passes; ++pass) {
    for (size_t k = 1; k + 1 < path.size(); ++k) {
      if (free(path[k - 1], path[k + 1])) {
        path.erase(path.begin() + static_cast<long>(k));
        --k;
        continue;
      }
      const JointVector pulled = 0.5 * path[k] + 0.25 * (path[k - 1] + path[k + 1]);
      if (free(path[k - 1], pulled) && free(pulled, path[k + 1])) path[k] = pulled;
    }
  }
}

Result<JointPath> planJointPath(const RobotModel& robot, const ConfigurationValidity& validity,
                                const JointVector& from, const JointVector& to,
                                const JointPathOptions& options) {
  JointPath path;
  if (!configurationFree(validity, from, options.check)) {
    return blocked(validity, from, "start", options.check);
  }
  if (!configurationFree(validity, to, options.check)) {
    return blocked(validity, to, "goal", options.check);
  }
  if (segmentFree(validity, from, to, options.check, &path.clearance_queries)) {
    path.waypoints = {from, to};
    path.direct = true;
    return path;
  }

  silenceOmpl();
  auto space = std::make_shared<ob::RealVectorStateSpace>(kDof);
  ob::RealVectorBounds bounds(kDof);
  for (int i = 0; i < kDof; ++i) {
    bounds.setLow(static_cast<unsigned>(i), robot.limits(i).min);
    bounds.setHigh(static_cast<unsigned>(i), robot.limits(i).max);
  }
  space->setBounds(bounds);
  const std::uint32_t seed = options.seed;
  space->setStateSamplerAllocator([seed](const ob::StateSpace* s) -> ob::StateSamplerPtr {
    return std::make_shared<SeededSampler>(s, seed);
  });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  std::atomic<int> queries{0};
  si->setStateValidityChecker([&](const ob::State* s) {
    ++queries;
    return configurationFree(validity, toJoints(s), options.check);
  });
  si->setMotionValidator(
      std::make_shared<ContinuousMotionValidator>(si, validity, options.check, queries));
  si->setup();

  ob::ScopedState<> start(space), goal(space);
  for (int i = 0; i < kDof; ++i) {
    start[static_cast<unsigned>(i)] = from[i];
    goal[static_cast<unsigned>(i)] = to[i];
  }
  auto problem = std::make_shared<ob::ProblemDefinition>(si);
  problem->setStartAndGoalStates(start, goal);
  auto planner = std::make_shared<SeededRrtConnect>(si, seed);
  planner->setProblemDefinition(problem);
  if (options.range > 0) planner->setRange(options.range);
  // A linear scan beats a tree on the few hundred states these searches grow, and draws no
  // random pivots: the plan depends on the seed alone.
  planner->setNearestNeighbors<JointSpaceNearest>();
  const ob::PlannerStatus status =
      planner->solve(ob::timedPlannerTerminationCondition(options.time_limit));
  path.clearance_queries += queries.load();
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    return fail(ErrorKind::Collision,
                fmt::format("no collision-free path found in {:g} s", options.time_limit));
  }
  auto& solution = *problem->getSolutionPath()->as<og::PathGeometric>();
  for (const ob::State* s : solution.getStates()) path.waypoints.push_back(toJoints(s));
  path.waypoints.front() = from;  // exactly, not through the state's copy
  path.waypoints.back() = to;
  shortenJointPath(validity, options, path.waypoints, path.clearance_queries);
  return path;
}

}  // namespace pickplace
