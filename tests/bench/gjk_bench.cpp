// GJK distance benchmark: ssch::gjkDistance against FCL 0.7 (fcl::distance on two
// fcl::Convex<double>, solvers GST_LIBCCD and GST_INDEP), on identical inputs in the same run.
//
// pair/<solver>/n:<points>/r:<radius>  one distance query per benchmark iteration, cycling
//     through a fixed, seeded pool of kPoolSize separated hull pairs (so neither caches nor branch
//     predictors see one pair). Both hulls have n points, every one a hull vertex. The SSCH
//     distance is GJK_r: hull distance minus both radii, clamped at 0; FCL computes the hull
//     distance and the radii are subtracted (and clamped) the same way.
// robot/<solver>/panda  all pairs i < j of the panda's collision hulls at the zero configuration,
//     one pass over all pairs per benchmark iteration.
//
// Counters (computed once at setup, outside the timed loop, against the exact CGAL oracle):
//   max_err    max over the pool of |reported - exact| (ssch: of both bounds, lower and upper)
//   max_over   max over the pool of (reported - exact, 0): clearance claimed that is not there
//              (ssch: of its lower bound, which must never exceed the exact distance)
//   bound_viol ssch only: pairs where lower > exact or upper < exact (decided exactly)
//   iters_mean, iters_max  ssch only: GJK iterations per query
//   neg        FCL only: queries where FCL returned a negative distance (reported collision)
//
// FCL is called as its users call it: the hulls are given in world coordinates with identity
// transforms (the same doubles ssch sees), a default DistanceRequest<double> (only
// gjk_solver_type set) and a fresh DistanceResult per query.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "bench/bench_main.hpp"
#include "bench/bench_support.hpp"
#include "fcl/geometry/shape/convex.h"
#include "fcl/narrowphase/distance.h"
#include "oracle/exact_distance.hpp"
#include "ssch/gjk.hpp"
#include "test_random.hpp"

namespace ssch::bench {
namespace {

constexpr int kPoolSize = 256;
constexpr std::array<int, 4> kSizes = {4, 8, 16, 32};
constexpr std::array<double, 2> kRadii = {0.0, 0.05};
constexpr std::uint64_t kSeed = 20240611;

enum class Solver { kSsch, kFclLibccd, kFclIndep };

const char* solverName(Solver s) {
  switch (s) {
    case Solver::kSsch:
      return "ssch";
    case Solver::kFclLibccd:
      return "fcl_libccd";
    case Solver::kFclIndep:
      return "fcl_indep";
  }
  return "?";
}

// One distance problem, in every solver's representation.
struct Problem {
  HullMesh a;
  HullMesh b;
  double radius = 0.0;
  std::shared_ptr<const fcl::Convexd> fcl_a;
  std::shared_ptr<const fcl::Convexd> fcl_b;
  oracle::HullDistance exact;  // exact hull distance (radii not subtracted)

  SschView viewA() const { return {a.vertices, radius}; }
  SschView viewB() const { return {b.vertices, radius}; }
};

Problem makeProblem(HullMesh a, HullMesh b, double radius) {
  Problem p;
  p.a = std::move(a);
  p.b = std::move(b);
  p.radius = radius;
  p.fcl_a = fclConvex(p.a);
  p.fcl_b = fclConvex(p.b);
  p.exact = oracle::exactHullDistanceDetail(p.a.vertices, p.b.vertices);
  return p;
}

// The exact GJK_r distance max(d - 2r, 0), rounded (error ~1 ulp; irrelevant at 1e-9).
double exactValue(const Problem& p) {
  return std::max(p.exact.nearest - 2.0 * p.radius, 0.0);
}

double fclDistance(const Problem& p, const fcl::DistanceRequestd& request) {
  fcl::DistanceResultd result;
  return fcl::distance(p.fcl_a.get(), fcl::Transform3d::Identity(), p.fcl_b.get(),
                       fcl::Transform3d::Identity(), request, result);
}

fcl::DistanceRequestd fclRequest(Solver s) {
  fcl::DistanceRequestd request;  // defaults: rel_err 0, abs_err 0, distance_tolerance 1e-6
  request.gjk_solver_type = s == Solver::kFclLibccd ? fcl::GST_LIBCCD : fcl::GST_INDEP;
  return request;
}

struct Accuracy {
  double max_err = 0.0;
  double max_over = 0.0;  // max(reported - exact, 0): distance claimed beyond the true one
  int bound_violations = 0;
  int negative = 0;
  double iters_mean = 0.0;
  int iters_max = 0;
};

Accuracy measureAccuracy(const std::vector<Problem>& problems, Solver solver) {
  Accuracy acc;
  const fcl::DistanceRequestd request = fclRequest(solver);
  for (const Problem& p : problems) {
    const double exact = exactValue(p);
    const double r = p.radius;
    if (solver == Solver::kSsch) {
      const GjkResult res = gjkDistance(p.viewA(), p.viewB());
      acc.max_err =
          std::max({acc.max_err, std::abs(res.lower - exact), std::abs(res.upper - exact)});
      acc.max_over = std::max(acc.max_over, res.lower - exact);
      // lower <= max(d - 2r, 0) and upper >= max(d - 2r, 0), decided exactly by the oracle.
      const bool lower_ok = res.lower == 0.0 || p.exact.compareSum({res.lower, r, r}) <= 0;
      const bool upper_ok = p.exact.compareSum({res.upper, r, r}) >= 0;
      acc.bound_violations += (lower_ok && upper_ok) ? 0 : 1;
      acc.iters_mean += res.iterations;
      acc.iters_max = std::max(acc.iters_max, res.iterations);
    } else {
      const double d = fclDistance(p, request);
      acc.negative += d < 0.0 ? 1 : 0;
      const double value = std::max(d - 2.0 * r, 0.0);
      acc.max_err = std::max(acc.max_err, std::abs(value - exact));
      acc.max_over = std::max(acc.max_over, value - exact);
    }
  }
  acc.iters_mean /= static_cast<double>(problems.size());
  return acc;
}

void setCounters(benchmark::State& state, const Accuracy& acc, Solver solver) {
  state.counters["max_err"] = acc.max_err;
  state.counters["max_over"] = acc.max_over;
  if (solver == Solver::kSsch) {
    state.counters["bound_viol"] = acc.bound_violations;
    state.counters["iters_mean"] = acc.iters_mean;
    state.counters["iters_max"] = acc.iters_max;
  } else {
    state.counters["neg"] = acc.negative;
  }
}

// ---- pools ------------------------------------------------------------------------------------

struct Pool {
  std::vector<Problem> problems;
  std::map<Solver, Accuracy> accuracy;
  std::string error;  // non-empty: the pool could not be built
};

// Pair i of the (count, radius) pool: the hull shapes depend on (count, i) only, the gap between
// the hulls is 2 radius + g with g log-uniform in [1e-3, 1], so every pair of SSCHs is separated.
Pool& pairPool(int count, double radius) {
  static std::map<std::pair<int, double>, Pool> pools;
  Pool& pool = pools[{count, radius}];
  if (pool.problems.empty()) {
    test::Random gaps(kSeed + static_cast<std::uint64_t>(count));
    for (int i = 0; i < kPoolSize; ++i) {
      const double gap = 2.0 * radius + std::pow(10.0, gaps.uniform(-3.0, 0.0));
      HullPair pair = randomSeparatedPair(
          count, gap, kSeed * 7919 + static_cast<std::uint64_t>(count) * 100003 + i);
      pool.problems.push_back(makeProblem(std::move(pair.a), std::move(pair.b), radius));
    }
  }
  return pool;
}

// ${SSCH_SOURCE_DIR}/../shared/robots, or $SSCH_ROBOTS_DIR when set.
std::filesystem::path pandaUrdf() {
  const char* robots = std::getenv("SSCH_ROBOTS_DIR");
  const std::filesystem::path dir =
      robots ? std::filesystem::path(robots)
             : std::filesystem::path(SSCH_SOURCE_DIR) / ".." / "shared" / "robots";
  return dir / "panda" / "robot.urdf";
}

Pool& robotPool() {
  static Pool pool;
  static bool built = false;
  if (!built) {
    built = true;
    const std::filesystem::path urdf = pandaUrdf();
    if (!std::filesystem::exists(urdf)) {
      pool.error = "robot not found: " + urdf.string();
      return pool;
    }
    try {
      const std::vector<RobotBody> bodies = loadRobotAtZero(urdf);
      for (std::size_t i = 0; i < bodies.size(); ++i) {
        for (std::size_t j = i + 1; j < bodies.size(); ++j)
          pool.problems.push_back(makeProblem(bodies[i].hull, bodies[j].hull, 0.0));
      }
      std::ostringstream info;
      info << bodies.size() << " bodies:";
      for (const RobotBody& b : bodies)
        info << " " << b.link << "(" << b.hull.vertices.size() << ")";
      benchmark::AddCustomContext("panda_hull_vertices", info.str());
    } catch (const std::exception& e) {
      pool.error = std::string("robot: ") + e.what();
      pool.problems.clear();
    }
  }
  return pool;
}

const Accuracy& accuracyOf(Pool& pool, Solver solver) {
  auto it = pool.accuracy.find(solver);
  if (it == pool.accuracy.end())
    it = pool.accuracy.emplace(solver, measureAccuracy(pool.problems, solver)).first;
  return it->second;
}

// ---- timed loops ------------------------------------------------------------------------------

// One query per benchmark iteration, cycling through the pool.
void runPairs(benchmark::State& state, const std::vector<Problem>& problems, Solver solver) {
  const std::size_t n = problems.size();
  std::size_t i = 0;
  if (solver == Solver::kSsch) {
    for (auto _ : state) {
      const Problem& p = problems[i];
      const GjkResult res = gjkDistance(p.viewA(), p.viewB());
      benchmark::DoNotOptimize(res.lower);
      benchmark::DoNotOptimize(res.upper);
      i = i + 1 == n ? 0 : i + 1;
    }
  } else {
    const fcl::DistanceRequestd request = fclRequest(solver);
    for (auto _ : state) {
      const Problem& p = problems[i];
      const double d = std::max(fclDistance(p, request) - 2.0 * p.radius, 0.0);
      benchmark::DoNotOptimize(d);
      i = i + 1 == n ? 0 : i + 1;
    }
  }
}

// One pass over all problems per benchmark iteration.
void runAllPairs(benchmark::State& state, const std::vector<Problem>& problems, Solver solver) {
  if (solver == Solver::kSsch) {
    for (auto _ : state) {
      for (const Problem& p : problems) {
        const GjkResult res = gjkDistance(p.viewA(), p.viewB());
        benchmark::DoNotOptimize(res.lower);
        benchmark::DoNotOptimize(res.upper);
      }
    }
  } else {
    const fcl::DistanceRequestd request = fclRequest(solver);
    for (auto _ : state) {
      for (const Problem& p : problems) {
        const double d = fclDistance(p, request);
        benchmark::DoNotOptimize(d);
      }
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(problems.size()));
}

void benchPair(benchmark::State& state, int count, double radius, Solver solver) {
  Pool& pool = pairPool(count, radius);
  setCounters(state, accuracyOf(pool, solver), solver);
  runPairs(state, pool.problems, solver);
}

void benchRobot(benchmark::State& state, Solver solver) {
  Pool& pool = robotPool();
  if (!pool.error.empty()) {
    state.SkipWithError(pool.error.c_str());
    return;
  }
  setCounters(state, accuracyOf(pool, solver), solver);
  int overlapping = 0;
  for (const Problem& p : pool.problems) overlapping += p.exact.up == 0.0 ? 1 : 0;
  state.counters["pairs"] = static_cast<double>(pool.problems.size());
  state.counters["overlapping"] = overlapping;
  runAllPairs(state, pool.problems, solver);
}

std::string number(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

}  // namespace

void registerAll() {
  constexpr std::array<Solver, 3> kSolvers = {Solver::kSsch, Solver::kFclLibccd, Solver::kFclIndep};
  for (double radius : kRadii) {
    for (int count : kSizes) {
      for (Solver solver : kSolvers) {
        const std::string name = std::string("pair/") + solverName(solver) +
                                 "/n:" + std::to_string(count) + "/r:" + number(radius);
        benchmark::RegisterBenchmark(name.c_str(), benchPair, count, radius, solver)
            ->Unit(benchmark::kNanosecond);
      }
    }
  }
  robotPool();  // built here (untimed) so its description lands in the run's context
  for (Solver solver : kSolvers) {
    const std::string name = std::string("robot/") + solverName(solver) + "/panda";
    benchmark::RegisterBenchmark(name.c_str(), benchRobot, solver)->Unit(benchmark::kMicrosecond);
  }

  const GjkSettings ssch_settings;
  const fcl::DistanceRequestd request;
  const fcl::detail::GJKSolver_libccd<double> libccd;
  const fcl::detail::GJKSolver_indep<double> indep;
  benchmark::AddCustomContext(
      "pool", std::to_string(kPoolSize) + " pairs per (n, r), seed " + std::to_string(kSeed));
  benchmark::AddCustomContext(
      "ssch_settings", "relative_tolerance " + number(ssch_settings.relative_tolerance) +
                           ", max_iterations " + std::to_string(ssch_settings.max_iterations));
  benchmark::AddCustomContext(
      "fcl_request", "rel_err " + number(request.rel_err) + ", abs_err " + number(request.abs_err) +
                         ", distance_tolerance " + number(request.distance_tolerance) +
                         " (fcl::distance copies it into libccd distance_tolerance / indep "
                         "gjk_tolerance)");
  benchmark::AddCustomContext(
      "fcl_libccd_defaults",
      "max_distance_iterations " + std::to_string(libccd.max_distance_iterations));
  benchmark::AddCustomContext("fcl_indep_defaults",
                              "gjk_max_iterations " + number(indep.gjk_max_iterations) +
                                  ", gjk_tolerance (before the request overrides it) " +
                                  number(indep.gjk_tolerance));
}

}  // namespace ssch::bench
