// Checker benchmark (issue 3, performance): one control cycle of ssch::Checker on the sample
// humanoid (data/humanoid), against what a user of FCL 0.7 would run per control cycle instead: a
// discrete distance check of the same body pairs at configurations sampled in the same joint
// intervals. Everything on identical inputs in the same run, on two trajectories:
//   hands-approach  hands-approach.csv: 6 of the 19 joints move (and rest at both ends), so the
//                   checker keeps most swept volumes and many GJK states from cycle to cycle;
//   all-joints      all-joints.csv (scripts/generate_trajectory.py): every joint moves in every
//                   cycle, so every volume is swept anew and every pair's state restarts (the
//                   checker's worst case).
//
// Parameters as in the paper: a_max = a_B from the model (20 rad/s^2 for every joint of the
// sample), t_L = 10 ms, real-time budget 55,000 FLOPs, safety distance 0.
//
// One benchmark iteration = one control cycle, i.e. the next sample of trajectory TRAJ:
//   TRAJ/ssch_realtime  Checker::cycle(q, qd, CheckMode::kRealtime)
//   TRAJ/ssch_plain     Checker::cycle(q, qd, CheckMode::kPlain)
//       Each checker (one per mode and trajectory) persists across iterations and repetitions, as
//       in a control loop, and replays the trajectory cyclically (both trajectories are periodic,
//       so the replay is one continuous motion). Every checker is warmed up over its whole
//       trajectory once before anything is timed.
//   TRAJ/fcl_<geometry>_<solver>/configs:<n>
//       geometry convex: fcl::Convex of the CGAL convex hull of each body's mesh;
//       geometry mesh:   fcl::BVHModel<fcl::OBBRSS> of each body's full triangle mesh;
//       solver: DistanceRequest::gjk_solver_type GST_LIBCCD or GST_INDEP (FCL computes
//       mesh-mesh distances with its BVH traversal and triangle distance, not with GJK, so for
//       the mesh geometry the solver is set but unused).
//       Per cycle: the joint intervals of eq. 35-37 (ssch::JointIntervals, the checker's own code
//       and settings; the setup verifies they equal Checker::frameIntervals()), n configurations
//       q_k = lo + k / (n - 1) (hi - lo), k = 0 .. n-1, on the diagonal of the box of the
//       independent joints' intervals (n = 2: its two corners; mimic joints follow their master
//       inside Kinematics::worldPoses), forward kinematics (Kinematics::worldPoses) and one
//       fcl::distance per non-ignored pair (Checker::pairs()) per configuration, with a default
//       DistanceRequest (only the solver set) and a fresh DistanceResult per query. The discrete
//       check has no state, so its cycles visit the trajectory with a stride coprime to its
//       length: the few iterations of a slow case still sample the whole motion.
//
// Counters (per run; the aggregates over repetitions give their medians):
//   us_median, us_p90, us_max   time per cycle [us] over the run's cycles. ssch: wall time
//       (steady_clock around each cycle). A cycle is far shorter than a scheduler time slice, so
//       most cycles run unpreempted and the median is their CPU time; the thread CPU clock cannot
//       be used there, as reading it is a system call costing microseconds on virtual machines.
//       FCL: thread CPU time (CLOCK_THREAD_CPUTIME_ID) around each cycle, since a cycle of
//       milliseconds is preempted on a loaded machine; its read costs are negligible there.
//       (Google Benchmark's own cpu_time, the mean CPU time per iteration, is reported as well.)
//   fcl only:  us_median_wall  median wall time per cycle, for comparison with us_median
//   ssch only: dist_flops_mean/_max, sweep_flops_mean/_max (CycleResult FLOP counts per cycle),
//              gjk_iters_mean, brake_frac (fraction of cycles that brake)
//   fcl only:  queries (fcl::distance calls per cycle), min_dist (smallest distance seen)
//
// The setup also checks, over one pass of each trajectory, that every plain-mode lower bound is at
// most FCL's convex-hull distance (GST_LIBCCD) of the same pair at both interval corners, plus
// FCL's tolerance: the swept SSCH contains the body's mesh at every configuration of the box, so
// it contains the mesh's hull too. The results are in the context entries "sanity_TRAJ".
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <ctime>
#include <filesystem>
#include <limits>
#include <memory>
#include <numeric>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/bench_main.hpp"
#include "bench/bench_support.hpp"
#include "bench/checker_bench_support.hpp"
#include "fcl/geometry/bvh/BVH_model.h"
#include "fcl/geometry/shape/convex.h"
#include "fcl/math/bv/OBBRSS.h"
#include "fcl/narrowphase/distance.h"
#include "ssch/checker.hpp"
#include "ssch/intervals.hpp"
#include "ssch/kinematics.hpp"
#include "ssch/model_json.hpp"
#include "ssch/trajectory.hpp"

namespace ssch::bench {
namespace {

using Clock = std::chrono::steady_clock;

// CPU time of the calling thread [us].
double threadCpuMicroseconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e6 + static_cast<double>(t.tv_nsec) * 1e-3;
}

using Geometry = std::shared_ptr<const fcl::CollisionGeometryd>;

// FCL's default DistanceRequest::distance_tolerance is 1e-6; a margin of that size for the
// sanity comparison of ssch's bounds with FCL's (approximate) distances.
constexpr double kFclTolerance = 1e-6;

// The trajectories in data/humanoid (without ".csv"), each benchmarked with every case.
constexpr const char* kTrajectories[] = {"hands-approach", "all-joints"};

std::filesystem::path humanoidDir() {
  return std::filesystem::path(SSCH_SOURCE_DIR) / "data" / "humanoid";
}

Geometry meshGeometry(const TriangleSoup& mesh) {
  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  std::vector<fcl::Vector3d> vertices(mesh.vertices.begin(), mesh.vertices.end());
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) triangles.emplace_back(t[0], t[1], t[2]);
  if (model->beginModel(static_cast<int>(triangles.size()), static_cast<int>(vertices.size())) !=
          fcl::BVH_OK ||
      model->addSubModel(vertices, triangles) != fcl::BVH_OK || model->endModel() != fcl::BVH_OK) {
    throw std::runtime_error("fcl::BVHModel: cannot build the mesh");
  }
  model->computeLocalAABB();
  return model;
}

// Everything a cycle of the FCL check needs besides the geometry; allocated once.
struct Workspace {
  std::vector<Interval> frame_intervals;
  std::vector<double> q;
  std::vector<Pose> world;
};

// One trajectory with its own checkers (their warm starts belong to the trajectory).
struct Replay {
  std::string name;  // file name without ".csv"
  Trajectory trajectory;
  std::unique_ptr<Checker> realtime;
  std::unique_ptr<Checker> plain;
  std::size_t realtime_next = 0;
  std::size_t plain_next = 0;
  std::size_t stride = 1;  // FCL cases' step through the trajectory
};

struct Scenario {
  std::string error;  // non-empty: the scenario could not be built
  Model model;
  CheckerSettings settings;
  std::unique_ptr<Checker> realtime;          // its kinematics and pairs serve every case
  std::unique_ptr<JointIntervals> intervals;  // for the FCL cases
  std::vector<Replay> replays;
  std::vector<int> body_frame;   // per body
  std::vector<Geometry> convex;  // per body
  std::vector<Geometry> mesh;    // per body
};

Workspace makeWorkspace(const Scenario& s) {
  const Kinematics& kinematics = s.realtime->kinematics();
  Workspace w;
  w.frame_intervals.assign(kinematics.frameCount(), Interval{});
  w.q.assign(kinematics.jointCount(), 0.0);
  w.world.assign(kinematics.frameCount(), Pose::Identity());
  return w;
}

fcl::DistanceRequestd fclRequest(fcl::GJKSolverType solver) {
  fcl::DistanceRequestd request;  // defaults: rel_err 0, abs_err 0, distance_tolerance 1e-6
  request.gjk_solver_type = solver;
  return request;
}

double fclDistance(const Geometry& a, const Pose& pose_a, const Geometry& b, const Pose& pose_b,
                   const fcl::DistanceRequestd& request) {
  fcl::DistanceResultd result;
  return fcl::distance(a.get(), pose_a, b.get(), pose_b, request, result);
}

// Configuration k of n on the diagonal of the interval box, into w.q.
void sampleConfiguration(const Kinematics& kinematics, int k, int n, Workspace& w) {
  const double t = n > 1 ? static_cast<double>(k) / (n - 1) : 0.0;
  for (int j = 0; j < kinematics.jointCount(); ++j) {
    const Interval& iv = w.frame_intervals[kinematics.jointFrame(j)];
    w.q[j] = k == n - 1 && n > 1 ? iv.hi : iv.lo + t * (iv.hi - iv.lo);
  }
}

// One cycle of the discrete FCL check: intervals, n configurations, kinematics, all pairs.
// Returns the smallest distance found.
double fclCycle(const Scenario& s, const Trajectory& trajectory,
                const std::vector<Geometry>& geometry, const fcl::DistanceRequestd& request,
                int configs, std::size_t sample, Workspace& w) {
  const Kinematics& kinematics = s.realtime->kinematics();
  s.intervals->compute(trajectory.position[sample], trajectory.velocity[sample], w.frame_intervals);
  double smallest = std::numeric_limits<double>::infinity();
  for (int k = 0; k < configs; ++k) {
    sampleConfiguration(kinematics, k, configs, w);
    kinematics.worldPoses(w.q, w.world);
    for (const BodyPair& pair : s.realtime->pairs()) {
      const double d =
          fclDistance(geometry[pair.body_a], w.world[s.body_frame[pair.body_a]],
                      geometry[pair.body_b], w.world[s.body_frame[pair.body_b]], request);
      smallest = std::min(smallest, d);
    }
  }
  return smallest;
}

std::string number(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

// Runs the replay's plain checker over its whole trajectory once (its warm-up) and compares every
// bound with FCL's convex-hull distances at the two interval corners. Returns the context text.
std::string warmUpPlainAndCheck(const Scenario& s, Replay& r) {
  const Kinematics& kinematics = r.plain->kinematics();
  const std::vector<BodyPair>& pairs = r.plain->pairs();
  const fcl::DistanceRequestd request = fclRequest(fcl::GST_LIBCCD);
  Workspace w = makeWorkspace(s);
  std::size_t interval_mismatch = 0;
  std::size_t violations = 0;
  std::size_t checked = 0;
  double worst_excess = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < r.trajectory.time.size(); ++i) {
    r.plain->cycle(r.trajectory.position[i], r.trajectory.velocity[i], CheckMode::kPlain);
    s.intervals->compute(r.trajectory.position[i], r.trajectory.velocity[i], w.frame_intervals);
    const std::span<const Interval> used = r.plain->frameIntervals();
    for (std::size_t f = 0; f < used.size(); ++f) {
      if (used[f].lo != w.frame_intervals[f].lo || used[f].hi != w.frame_intervals[f].hi)
        ++interval_mismatch;
    }
    std::vector<double> fcl_min(pairs.size(), std::numeric_limits<double>::infinity());
    for (int k = 0; k < 2; ++k) {
      sampleConfiguration(kinematics, k, 2, w);
      kinematics.worldPoses(w.q, w.world);
      for (std::size_t p = 0; p < pairs.size(); ++p) {
        const double d =
            fclDistance(s.convex[pairs[p].body_a], w.world[s.body_frame[pairs[p].body_a]],
                        s.convex[pairs[p].body_b], w.world[s.body_frame[pairs[p].body_b]], request);
        fcl_min[p] = std::min(fcl_min[p], std::max(d, 0.0));
      }
    }
    for (std::size_t p = 0; p < pairs.size(); ++p) {
      const double excess = r.plain->bound(static_cast<int>(p)) - fcl_min[p];
      worst_excess = std::max(worst_excess, excess);
      violations += excess > kFclTolerance ? 1 : 0;
      ++checked;
    }
  }
  r.plain_next = 0;
  return std::to_string(checked) + " (cycle, pair) plain bounds vs FCL convex-hull distance at " +
         "both interval corners: " + std::to_string(violations) + " bounds above FCL + " +
         number(kFclTolerance) + " m (max bound - FCL " + number(worst_excess) + " m); " +
         std::to_string(interval_mismatch) + " frame intervals differ from the checker's";
}

Scenario buildScenario() {
  Scenario s;
  const std::filesystem::path dir = humanoidDir();
  try {
    s.model = readModel(dir / "model.json");
    s.settings = CheckerSettings{};  // t_L 10 ms, budget 55,000 FLOPs, safety distance 0
    s.realtime = std::make_unique<Checker>(s.model, s.settings);
    const Kinematics& kinematics = s.realtime->kinematics();
    s.intervals = std::make_unique<JointIntervals>(kinematics, s.settings.intervals);
    for (const char* name : kTrajectories) {
      Replay r;
      r.name = name;
      r.trajectory = readTrajectory(dir / (r.name + ".csv"), kinematics);
      const std::size_t n = r.trajectory.time.size();
      if (n == 0) throw std::runtime_error(r.name + ".csv: the trajectory is empty");
      r.realtime = std::make_unique<Checker>(s.model, s.settings);
      r.plain = std::make_unique<Checker>(s.model, s.settings);
      r.stride = static_cast<std::size_t>(std::lround(0.381966 * static_cast<double>(n)));
      r.stride = std::max<std::size_t>(r.stride, 1);
      while (std::gcd(r.stride, n) != 1) ++r.stride;
      s.replays.push_back(std::move(r));
    }

    for (const Body& body : s.model.bodies)
      s.body_frame.push_back(kinematics.frameIndex(body.frame));
    const std::vector<TriangleSoup> meshes = loadBodyMeshes(s.model, dir);
    std::size_t hull_min = std::numeric_limits<std::size_t>::max();
    std::size_t hull_max = 0;
    std::size_t hull_total = 0;
    std::size_t triangles = 0;
    for (const TriangleSoup& mesh : meshes) {
      const HullMesh hull = convexHull(mesh.vertices);
      hull_min = std::min(hull_min, hull.vertices.size());
      hull_max = std::max(hull_max, hull.vertices.size());
      hull_total += hull.vertices.size();
      triangles += mesh.triangles.size();
      s.convex.push_back(fclConvex(hull));
      s.mesh.push_back(meshGeometry(mesh));
    }

    // Warm-up: one pass over its trajectory for each checker.
    for (Replay& r : s.replays) {
      for (std::size_t i = 0; i < r.trajectory.time.size(); ++i) {
        r.realtime->cycle(r.trajectory.position[i], r.trajectory.velocity[i], CheckMode::kRealtime);
      }
      r.realtime_next = 0;
      benchmark::AddCustomContext("sanity_" + r.name, warmUpPlainAndCheck(s, r));
      benchmark::AddCustomContext("trajectory_" + r.name,
                                  r.name + ".csv: " + std::to_string(r.trajectory.time.size()) +
                                      " cycles, replayed cyclically; FCL cases step through it " +
                                      "with stride " + std::to_string(r.stride));
    }

    double a_lo = std::numeric_limits<double>::infinity();
    double a_hi = -a_lo;
    for (int j = 0; j < kinematics.jointCount(); ++j) {
      a_lo = std::min({a_lo, s.intervals->acceleration(j), s.intervals->deceleration(j)});
      a_hi = std::max({a_hi, s.intervals->acceleration(j), s.intervals->deceleration(j)});
    }
    const CheckerCounts c = s.realtime->counts();
    benchmark::AddCustomContext(
        "model", s.model.name + ": " + std::to_string(c.bodies) + " bodies, " +
                     std::to_string(c.points) + " points, " + std::to_string(c.swept_volumes) +
                     " swept volumes with " + std::to_string(c.swept_points) + " points, " +
                     std::to_string(c.pairs) + " pairs, " +
                     std::to_string(kinematics.jointCount()) + " independent joints");
    benchmark::AddCustomContext(
        "settings", "t_L " + number(s.settings.intervals.latency) + " s, a_max and a_B in [" +
                        number(a_lo) + ", " + number(a_hi) + "] rad/s^2 (model), budget " +
                        std::to_string(s.settings.budget_flops) + " FLOPs, safety distance " +
                        number(s.settings.safety_distance) + " m");
    benchmark::AddCustomContext(
        "fcl_geometry", "convex hulls of the body meshes: " + std::to_string(hull_min) + " to " +
                            std::to_string(hull_max) + " vertices (" + std::to_string(hull_total) +
                            " in all); meshes: " + std::to_string(triangles) +
                            " triangles in all (BVHModel<OBBRSS>)");
  } catch (const std::exception& e) {
    s.error = e.what();
  }
  return s;
}

Scenario& scenario() {
  static Scenario s = buildScenario();
  return s;
}

double median(std::vector<double> values) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const std::size_t m = values.size() / 2;
  return values.size() % 2 == 1 ? values[m] : 0.5 * (values[m - 1] + values[m]);
}

// Per-cycle times [us] of a run: median, 90th percentile, maximum.
void setTimeCounters(benchmark::State& state, std::vector<double> times) {
  if (times.empty()) return;
  std::sort(times.begin(), times.end());
  const auto index = static_cast<std::size_t>(0.9 * static_cast<double>(times.size() - 1));
  state.counters["us_p90"] = times[index];
  state.counters["us_max"] = times.back();
  state.counters["us_median"] = median(std::move(times));
}

void benchSsch(benchmark::State& state, std::size_t replay, CheckMode mode) {
  Scenario& s = scenario();
  if (!s.error.empty()) {
    state.SkipWithError(s.error.c_str());
    return;
  }
  Replay& r = s.replays[replay];
  const bool realtime = mode == CheckMode::kRealtime;
  Checker& checker = realtime ? *r.realtime : *r.plain;
  std::size_t& next = realtime ? r.realtime_next : r.plain_next;
  const Trajectory& trajectory = r.trajectory;
  const std::size_t n = trajectory.time.size();
  std::vector<double> times;
  times.reserve(static_cast<std::size_t>(state.max_iterations));
  double dist_sum = 0.0;
  double sweep_sum = 0.0;
  double iters_sum = 0.0;
  std::uint64_t dist_max = 0;
  std::uint64_t sweep_max = 0;
  std::int64_t brakes = 0;
  for (auto _ : state) {
    const Clock::time_point start = Clock::now();
    const CycleResult c = checker.cycle(trajectory.position[next], trajectory.velocity[next], mode);
    const Clock::time_point stop = Clock::now();
    benchmark::DoNotOptimize(c.min_distance);
    times.push_back(std::chrono::duration<double, std::micro>(stop - start).count());
    dist_sum += static_cast<double>(c.distance_flops);
    sweep_sum += static_cast<double>(c.sweep_flops);
    iters_sum += c.gjk_iterations;
    dist_max = std::max(dist_max, c.distance_flops);
    sweep_max = std::max(sweep_max, c.sweep_flops);
    brakes += c.brake ? 1 : 0;
    next = next + 1 == n ? 0 : next + 1;
  }
  const auto cycles = static_cast<double>(state.iterations());
  state.counters["dist_flops_mean"] = dist_sum / cycles;
  state.counters["dist_flops_max"] = static_cast<double>(dist_max);
  state.counters["sweep_flops_mean"] = sweep_sum / cycles;
  state.counters["sweep_flops_max"] = static_cast<double>(sweep_max);
  state.counters["gjk_iters_mean"] = iters_sum / cycles;
  state.counters["brake_frac"] = static_cast<double>(brakes) / cycles;
  setTimeCounters(state, std::move(times));
}

struct FclCase {
  std::size_t replay = 0;  // index into Scenario::replays
  bool mesh = false;
  fcl::GJKSolverType solver = fcl::GST_LIBCCD;
  int configs = 2;
  std::size_t next = 0;  // this case's position in the trajectory
};

void benchFcl(benchmark::State& state, FclCase* c) {
  Scenario& s = scenario();
  if (!s.error.empty()) {
    state.SkipWithError(s.error.c_str());
    return;
  }
  const Replay& r = s.replays[c->replay];
  const std::vector<Geometry>& geometry = c->mesh ? s.mesh : s.convex;
  const fcl::DistanceRequestd request = fclRequest(c->solver);
  const std::size_t n = r.trajectory.time.size();
  Workspace w = makeWorkspace(s);
  std::vector<double> times;
  std::vector<double> wall;
  times.reserve(static_cast<std::size_t>(state.max_iterations));
  wall.reserve(static_cast<std::size_t>(state.max_iterations));
  double smallest = std::numeric_limits<double>::infinity();
  for (auto _ : state) {
    const Clock::time_point start = Clock::now();
    const double cpu_start = threadCpuMicroseconds();
    const double d = fclCycle(s, r.trajectory, geometry, request, c->configs, c->next, w);
    const double cpu_stop = threadCpuMicroseconds();
    const Clock::time_point stop = Clock::now();
    benchmark::DoNotOptimize(d);
    times.push_back(cpu_stop - cpu_start);
    wall.push_back(std::chrono::duration<double, std::micro>(stop - start).count());
    smallest = std::min(smallest, d);
    c->next = (c->next + r.stride) % n;
  }
  state.counters["queries"] = static_cast<double>(c->configs * s.realtime->pairs().size());
  state.counters["min_dist"] = smallest;
  state.counters["us_median_wall"] = median(std::move(wall));
  setTimeCounters(state, std::move(times));
}

}  // namespace

void registerAll() {
  scenario();  // built here (untimed), so its description lands in the run's context
  static std::vector<std::unique_ptr<FclCase>> cases;
  struct Variant {
    const char* name;
    bool mesh;
    fcl::GJKSolverType solver;
  };
  const Variant variants[] = {{"fcl_convex_libccd", false, fcl::GST_LIBCCD},
                              {"fcl_convex_indep", false, fcl::GST_INDEP},
                              {"fcl_mesh_libccd", true, fcl::GST_LIBCCD}};
  for (std::size_t replay = 0; replay < std::size(kTrajectories); ++replay) {
    const std::string prefix = std::string(kTrajectories[replay]) + "/";
    benchmark::RegisterBenchmark((prefix + "ssch_realtime").c_str(), benchSsch, replay,
                                 CheckMode::kRealtime)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark((prefix + "ssch_plain").c_str(), benchSsch, replay,
                                 CheckMode::kPlain)
        ->Unit(benchmark::kMicrosecond);
    for (const Variant& v : variants) {
      for (int configs : {2, 10}) {
        auto c = std::make_unique<FclCase>();
        c->replay = replay;
        c->mesh = v.mesh;
        c->solver = v.solver;
        c->configs = configs;
        const std::string name = prefix + v.name + "/configs:" + std::to_string(configs);
        benchmark::RegisterBenchmark(name.c_str(), benchFcl, c.get())
            ->Unit(benchmark::kMicrosecond);
        cases.push_back(std::move(c));
      }
    }
  }
}

}  // namespace ssch::bench
