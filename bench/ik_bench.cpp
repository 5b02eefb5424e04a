// Inverse kinematics: pickplace's analytic solver (all solutions), nearest-solution selection and
// numeric solver, side by side with orocos-kdl's ChainIkSolverPos_LMA and ChainIkSolverPos_NR_JL
// on the same seeded poses and the same random seeds, in the same run.
//
// Counters: success = the solver says so AND the pose is met to 1e-5 m and 1e-4 rad (checked by
// our FK); solver_ok = the solver says so (KDL: return code >= 0); median_us = median time per
// call, measured per call. BM_Ik_SideBySide gives the
// ratios in one place (kdl_lma_over_analytic, kdl_lma_over_numeric).
#include <benchmark/benchmark.h>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "kdl_chain.hpp"
#include "kinematics/analytic_ik_general.hpp"
#include "kinematics/analytic_ik_lanes.hpp"
#include "pickplace/core/rotation.hpp"
#include "pickplace/formats/robot_file.hpp"
#include "pickplace/kinematics/analytic_ik.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"
#include "pickplace/kinematics/ik.hpp"
#include "pickplace/kinematics/numeric_ik.hpp"

namespace pickplace::bench {
namespace {

constexpr size_t kPoses = 1024;

struct Problem {
  RobotModel model;
  std::vector<JointVector> q;      ///< generating configurations
  std::vector<Pose> poses;         ///< their TCP poses
  std::vector<JointVector> seeds;  ///< random starts, the same for every numeric solver
};

const Problem& problem(const std::string& name) {
  static std::map<std::string, Problem> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return it->second;
  Problem p{*loadRobot(name), {}, {}, {}};
  std::mt19937_64 rng(42);
  const auto random = [&] {
    JointVector q;
    for (int i = 0; i < kDof; ++i) {
      std::uniform_real_distribution<double> u(std::max(p.model.limits(i).min, -3.14159),
                                               std::min(p.model.limits(i).max, 3.14159));
      q[i] = u(rng);
    }
    return q;
  };
  for (size_t i = 0; i < kPoses; ++i) {
    p.q.push_back(random());
    p.poses.push_back(forwardKinematics(p.model, p.q.back()));
    p.seeds.push_back(random());
  }
  return cache.emplace(name, std::move(p)).first->second;
}

bool meets(const RobotModel& model, const JointVector& q, const Pose& X) {
  const Pose Y = forwardKinematics(model, q);
  return (Y.translation() - X.translation()).norm() < 1e-5 &&
         rotationAngleBetween(Y.linear(), X.linear()) < 1e-4;
}

JointVector fromKdl(const KDL::JntArray& q) {
  JointVector v;
  for (int i = 0; i < kDof; ++i) v[i] = q(static_cast<unsigned>(i));
  return v;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

using Clock = std::chrono::steady_clock;
double microseconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::micro>(b - a).count();
}

void BM_Ik_Analytic_All(benchmark::State& state, const std::string& robot) {
  const Problem& p = problem(robot);
  const IkSolver solver(p.model);
  size_t i = 0;
  long solutions = 0;
  for (auto _ : state) {
    const IkResult r = solver.solveAll(p.poses[i % kPoses], p.seeds[i % kPoses]);
    solutions += static_cast<long>(r.solutions.size());
    benchmark::DoNotOptimize(r);
    ++i;
  }
  state.counters["solutions_per_call"] =
      static_cast<double>(solutions) / static_cast<double>(state.iterations());
}
BENCHMARK_CAPTURE(BM_Ik_Analytic_All, seed6r, std::string("seed6r"));
BENCHMARK_CAPTURE(BM_Ik_Analytic_All, puma560, std::string("puma560"));
// +-360 deg on every joint: 64 combinations of representatives per branch, cut at 32 solutions.
BENCHMARK_CAPTURE(BM_Ik_Analytic_All, ur5e, std::string("ur5e"));
BENCHMARK_CAPTURE(BM_Ik_Analytic_All, abb_irb120, std::string("abb_irb120"));

/// The raw closed form: 8 branches, no frames, limits or 2 pi representatives. `path`: what
/// solve() picks on this processor, the lane kernel for the baseline instruction set (SSE2, as
/// without AVX2 and FMA), or the general path alone (which singular poses take).
enum class RawPath { Best, BaselineKernel, General };
void BM_Ik_Analytic_Branches(benchmark::State& state, const std::string& robot, RawPath path) {
  const Problem& p = problem(robot);
  const AnalyticIk solver = *AnalyticIk::create(p.model);
  AnalyticIkSolutions out;
  size_t i = 0;
  for (auto _ : state) {
    const Pose& X = p.poses[i % kPoses];
    const JointVector& reference = p.seeds[i % kPoses];
    switch (path) {
      case RawPath::Best:
        solver.solve(X, reference, out);
        break;
      case RawPath::BaselineKernel:
        solveWith(&detail::solveIkLanesBaseline, solver.geometry(), X, reference, out);
        break;
      case RawPath::General:
        solveGeneral(solver.geometry(), X, reference, out);
        break;
    }
    benchmark::DoNotOptimize(out);
    ++i;
  }
}
BENCHMARK_CAPTURE(BM_Ik_Analytic_Branches, seed6r, std::string("seed6r"), RawPath::Best);
BENCHMARK_CAPTURE(BM_Ik_Analytic_Branches, puma560, std::string("puma560"), RawPath::Best);
BENCHMARK_CAPTURE(BM_Ik_Analytic_Branches, baseline_seed6r, std::string("seed6r"),
                  RawPath::BaselineKernel);
BENCHMARK_CAPTURE(BM_Ik_Analytic_Branches, baseline_puma560, std::string("puma560"),
                  RawPath::BaselineKernel);
BENCHMARK_CAPTURE(BM_Ik_Analytic_Branches, general_seed6r, std::string("seed6r"), RawPath::General);
// The UR class (one path: analytic_ik_ur.cpp) and the library's spherical-wrist arms.
BENCHMARK_CAPTURE(BM_Ik_Analytic_Branches, ur5e, std::string("ur5e"), RawPath::Best);
BENCHMARK_CAPTURE(BM_Ik_Analytic_Branches, ur10e, std::string("ur10e"), RawPath::Best);
BENCHMARK_CAPTURE(BM_Ik_Analytic_Branches, abb_irb120, std::string("abb_irb120"), RawPath::Best);
BENCHMARK_CAPTURE(BM_Ik_Analytic_Branches, kuka_kr6_r900, std::string("kuka_kr6_r900"),
                  RawPath::Best);

/// What the empty IkResult that solveAll starts from costs: its kMaxIkSolutions slots are left
/// uninitialised until used. The peer: the same slots default-constructed, as a std::array of
/// solutions would have them.
void BM_IkResult_Empty(benchmark::State& state) {
  for (auto _ : state) {
    IkResult r;
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_IkResult_Empty);
void BM_IkResult_EverySlotInitialised(benchmark::State& state) {
  for (auto _ : state) {
    std::array<IkSolution, kMaxIkSolutions> slots;
    IkDiagnostics diagnostics;
    benchmark::DoNotOptimize(slots);
    benchmark::DoNotOptimize(diagnostics);
  }
}
BENCHMARK(BM_IkResult_EverySlotInitialised);

void BM_Ik_Nearest(benchmark::State& state, const std::string& robot) {
  const Problem& p = problem(robot);
  const IkSolver solver(p.model);
  size_t i = 0, found = 0;
  for (auto _ : state) {
    auto s = solver.solveNearest(p.poses[i % kPoses], p.seeds[i % kPoses]);
    found += s ? 1 : 0;
    benchmark::DoNotOptimize(s);
    ++i;
  }
  state.counters["found"] = static_cast<double>(found) / static_cast<double>(state.iterations());
}
BENCHMARK_CAPTURE(BM_Ik_Nearest, seed6r, std::string("seed6r"));
BENCHMARK_CAPTURE(BM_Ik_Nearest, puma560, std::string("puma560"));

/// Numeric solvers from the random seeds. kind: 0 pickplace (1e-10), 1 pickplace at KDL's
/// accuracy (1e-5), 2 KDL LMA, 3 KDL NR_JL.
void BM_Ik_Numeric(benchmark::State& state, const std::string& robot, int kind) {
  const Problem& p = problem(robot);
  const KDL::Chain chain = kdlChain(p.model);
  KDL::ChainIkSolverPos_LMA lma(chain);
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainIkSolverVel_pinv vel(chain);
  KDL::JntArray qmin(kDof), qmax(kDof), seed(kDof), out(kDof);
  for (unsigned i = 0; i < kDof; ++i) {
    qmin(i) = p.model.limits(static_cast<int>(i)).min;
    qmax(i) = p.model.limits(static_cast<int>(i)).max;
  }
  KDL::ChainIkSolverPos_NR_JL nrjl(chain, qmin, qmax, fk, vel);
  NumericIkOptions options;
  if (kind == 1) options.position_tolerance = options.orientation_tolerance = 1e-5;
  std::vector<double> times;
  size_t i = 0, success = 0, says_ok = 0;
  long iterations = 0;
  for (auto _ : state) {
    const size_t k = i % kPoses;
    const Pose& X = p.poses[k];
    bool ok = false;
    const auto t0 = Clock::now();
    if (kind <= 1) {
      options.seed = k + 1;
      const NumericIkResult r = solveNumericIk(p.model, X, p.seeds[k], options);
      const auto t1 = Clock::now();
      times.push_back(microseconds(t0, t1));
      ok = r.success && meets(p.model, r.q, X);
      says_ok += r.success ? 1 : 0;
      iterations += r.iterations;
    } else {
      for (unsigned j = 0; j < kDof; ++j) seed(j) = p.seeds[k][static_cast<int>(j)];
      const KDL::Frame F = toKdl(X);
      const int rc = kind == 2 ? lma.CartToJnt(seed, F, out) : nrjl.CartToJnt(seed, F, out);
      const auto t1 = Clock::now();
      times.push_back(microseconds(t0, t1));
      ok = rc >= 0 && meets(p.model, fromKdl(out), X);
      says_ok += rc >= 0 ? 1 : 0;
    }
    success += ok ? 1 : 0;
    ++i;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["success"] = static_cast<double>(success) / n;
  state.counters["solver_ok"] = static_cast<double>(says_ok) / n;  // by its own criterion
  state.counters["median_us"] = median(times);
  if (kind <= 1) state.counters["iterations"] = static_cast<double>(iterations) / n;
}
BENCHMARK_CAPTURE(BM_Ik_Numeric, pickplace_seed6r, std::string("seed6r"), 0)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Ik_Numeric, pickplace_loose_seed6r, std::string("seed6r"), 1)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Ik_Numeric, kdl_lma_seed6r, std::string("seed6r"), 2)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Ik_Numeric, kdl_nrjl_seed6r, std::string("seed6r"), 3)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Ik_Numeric, pickplace_ur5, std::string("ur5"), 0)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Ik_Numeric, pickplace_loose_ur5, std::string("ur5"), 1)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Ik_Numeric, kdl_lma_ur5, std::string("ur5"), 2)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Ik_Numeric, kdl_nrjl_ur5, std::string("ur5"), 3)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Ik_Numeric, pickplace_ur5e, std::string("ur5e"), 0)
    ->Unit(benchmark::kMicrosecond);

/// The UR closed form beside its peers in one pass over the same poses, timed per call: the 8
/// raw UR branches (ur5e), the numeric solver on the same ur5e poses from the same random seeds
/// (one solution), and the spherical-wrist closed form's 8 raw branches on abb_irb120's poses.
/// Medians of per-call timings (each includes a clock read of a few tens of ns).
void BM_Ik_UrSideBySide(benchmark::State& state) {
  const Problem& ur = problem("ur5e");
  const Problem& opw = problem("abb_irb120");
  const AnalyticIk ur_ik = *AnalyticIk::create(ur.model);
  const AnalyticIk opw_ik = *AnalyticIk::create(opw.model);
  AnalyticIkSolutions out;
  std::vector<double> ur_times, numeric_times, opw_times;
  size_t i = 0, numeric_ok = 0;
  for (auto _ : state) {
    const size_t k = i % kPoses;
    auto t0 = Clock::now();
    ur_ik.solve(ur.poses[k], ur.seeds[k], out);
    auto t1 = Clock::now();
    benchmark::DoNotOptimize(out);
    ur_times.push_back(microseconds(t0, t1));
    NumericIkOptions options;
    options.seed = k + 1;
    t0 = Clock::now();
    const NumericIkResult n = solveNumericIk(ur.model, ur.poses[k], ur.seeds[k], options);
    t1 = Clock::now();
    benchmark::DoNotOptimize(n);
    numeric_ok += n.success ? 1 : 0;
    numeric_times.push_back(microseconds(t0, t1));
    t0 = Clock::now();
    opw_ik.solve(opw.poses[k], opw.seeds[k], out);
    t1 = Clock::now();
    benchmark::DoNotOptimize(out);
    opw_times.push_back(microseconds(t0, t1));
    ++i;
  }
  const double u = median(ur_times), nu = median(numeric_times), o = median(opw_times);
  state.counters["ur_8_branches_us"] = u;
  state.counters["numeric_1_solution_us"] = nu;
  state.counters["opw_8_branches_us"] = o;
  state.counters["numeric_over_ur"] = nu / u;
  state.counters["ur_over_opw"] = u / o;
  state.counters["numeric_success"] =
      static_cast<double>(numeric_ok) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_Ik_UrSideBySide)->Unit(benchmark::kMicrosecond)->Iterations(4096);

/// One pass over the poses with every solver, timed per call: the ratios in one row.
void BM_Ik_SideBySide(benchmark::State& state, const std::string& robot) {
  const Problem& p = problem(robot);
  const IkSolver solver(p.model);
  const KDL::Chain chain = kdlChain(p.model);
  KDL::ChainIkSolverPos_LMA lma(chain);
  KDL::JntArray seed(kDof), out(kDof);
  std::vector<double> analytic, numeric, kdl;
  size_t i = 0;
  for (auto _ : state) {
    const size_t k = i % kPoses;
    const Pose& X = p.poses[k];
    auto t0 = Clock::now();
    const IkResult r = solver.solveAll(X, p.seeds[k]);
    auto t1 = Clock::now();
    benchmark::DoNotOptimize(r);
    analytic.push_back(microseconds(t0, t1));
    NumericIkOptions options;
    options.seed = k + 1;
    t0 = Clock::now();
    const NumericIkResult n = solveNumericIk(p.model, X, p.seeds[k], options);
    t1 = Clock::now();
    benchmark::DoNotOptimize(n);
    numeric.push_back(microseconds(t0, t1));
    for (unsigned j = 0; j < kDof; ++j) seed(j) = p.seeds[k][static_cast<int>(j)];
    t0 = Clock::now();
    lma.CartToJnt(seed, toKdl(X), out);
    t1 = Clock::now();
    kdl.push_back(microseconds(t0, t1));
    ++i;
  }
  const double a = median(analytic), nu = median(numeric), l = median(kdl);
  state.counters["analytic_us"] = a;
  state.counters["numeric_us"] = nu;
  state.counters["kdl_lma_us"] = l;
  state.counters["kdl_lma_over_analytic"] = l / a;
  state.counters["kdl_lma_over_numeric"] = l / nu;
}
BENCHMARK_CAPTURE(BM_Ik_SideBySide, seed6r, std::string("seed6r"))
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(2048);

}  // namespace
}  // namespace pickplace::bench
