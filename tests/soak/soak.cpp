// The soak test (issue 5, sec. 6; run by scripts/soak, not in ctest): the real-time checker on
// the sample humanoid for many cycles of random motion, against dense-sampling ground truth.
//
// Motion: segments of `--segment` cycles (10 ms each), each a new seeded smooth random motion of
// all 19 joints (test::RandomMotion, amplitudes up to --amplitude of each joint's range,
// accelerations below a_max) about a centre configuration with --clearance between all checked
// pairs; the checker also sees the jump from one segment to the next. The motion runs open loop:
// brake decisions are counted, the robot does not stop. Ground truth (test::brakingMotion, as
// checker_test's MotionSafety tests): the true braking motion a cycle approves, sampled at 11
// points over the latency and every 1 ms while braking, and the bodies' distance (stateDistances,
// GJK to convergence) at every sample. It costs about a thousand times a cycle, so it is computed
// on a deterministic subset: every cycle whose index is a multiple of `--truth-every`, and every
// approved cycle whose distance bound is below
// `--near` (where a miss would be). Reported:
//   missed collisions: approved cycles whose braking motion comes within the safety distance
//                      (must be 0);
//   false alarms:      brake cycles of the subset whose braking motion stays clear of it;
//   max FLOPs:         distance FLOPs per cycle (must be <= the budget) and the sweep's FLOPs;
//   memory:            resident set size after the first segment and at the end (must be flat).
#include <sys/resource.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "ssch/checker.hpp"
#include "ssch/model_json.hpp"
#include "support/braking_motion.hpp"

namespace {

using namespace ssch;

long residentKib() {
  std::ifstream statm("/proc/self/statm");
  long size = 0;
  long resident = 0;
  statm >> size >> resident;
  return resident * (::sysconf(_SC_PAGESIZE) / 1024);
}

long peakKib() {
  rusage usage{};
  ::getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

struct Options {
  std::string model = "data/humanoid/model.json";
  std::uint64_t cycles = 10'000'000;
  int segment = 1000;
  std::uint64_t truth_every = 331;
  double near = 0.001;
  double safety = 0.0;
  std::uint64_t budget = 55000;
  std::uint64_t seed = 1;
  double amplitude = 0.1;
  double clearance = 0.005;
};

struct Counts {
  std::uint64_t cycles = 0;
  std::uint64_t brakes = 0;
  std::uint64_t truth_cycles = 0;    // cycles with ground truth
  std::uint64_t truth_approved = 0;  // of them approved
  std::uint64_t truth_near = 0;      // of them chosen for a bound below --near
  std::uint64_t truth_brakes = 0;    // of them brake cycles
  std::uint64_t truth_samples = 0;   // braking-motion samples
  std::uint64_t missed = 0;          // approved, but the braking motion comes within safety
  std::uint64_t false_alarms = 0;    // brake, but the braking motion stays clear
  std::uint64_t max_distance_flops = 0;
  std::uint64_t max_sweep_flops = 0;
  double closest_truth = std::numeric_limits<double>::infinity();  // over approved cycles
  double min_bound = std::numeric_limits<double>::infinity();
};

// The segment's motion: the first of its seeded random motions whose centre configuration keeps
// every checked pair more than --clearance apart (most random centres of the humanoid put an arm
// through the torso, and a soak that brakes all the time would test little). The default 5 mm:
// the humanoid's wrist links Arm4 and Arm6 are 9.8 mm apart in every pose.
test::RandomMotion clearMotion(const Checker& checker, const Options& o, std::uint64_t segment) {
  for (std::uint64_t attempt = 0;; ++attempt) {
    test::RandomMotion motion(checker.kinematics(), (o.seed * 1'000'003 + segment) * 1024 + attempt,
                              o.amplitude);
    const std::vector<double> d = stateDistances(checker, motion.centre);
    if (attempt == 1023 || *std::min_element(d.begin(), d.end()) > o.clearance) return motion;
  }
}

int run(const Options& o) {
  CheckerSettings settings;  // a_max = a_B = 20 rad/s^2 from the model, t_L = 10 ms
  settings.intervals.latency = 0.01;
  settings.budget_flops = o.budget;
  settings.safety_distance = o.safety;
  const Model model = readModel(o.model);
  Checker checker(model, settings);
  const Kinematics& kinematics = checker.kinematics();
  const JointIntervals intervals(kinematics, settings.intervals);
  const std::size_t joints = static_cast<std::size_t>(kinematics.jointCount());

  Trajectory pair;  // samples k and k+1 of the current motion, for the ground truth
  pair.time = {0.0, 0.01};
  pair.position.assign(2, std::vector<double>(joints));
  pair.velocity.assign(2, std::vector<double>(joints));
  std::vector<double> q(joints);
  std::vector<double> qd(joints);

  Counts c;
  long rss_start = 0;
  const auto start = std::chrono::steady_clock::now();
  std::printf("soak: %llu cycles, segments of %d, truth every %llu and below %.4f m, budget %llu\n",
              static_cast<unsigned long long>(o.cycles), o.segment,
              static_cast<unsigned long long>(o.truth_every), o.near,
              static_cast<unsigned long long>(o.budget));
  std::fflush(stdout);
  for (std::uint64_t first = 0, segment = 0; first < o.cycles; first += o.segment, ++segment) {
    const test::RandomMotion motion = clearMotion(checker, o, segment);
    const std::uint64_t steps = std::min<std::uint64_t>(o.segment, o.cycles - first);
    for (std::uint64_t i = 0; i < steps; ++i) {
      const std::uint64_t k = first + i;
      const double t = 0.01 * static_cast<double>(i);
      motion.at(t, q, qd);
      const CycleResult r = checker.cycle(q, qd, CheckMode::kRealtime);
      ++c.cycles;
      c.brakes += r.brake ? 1 : 0;
      c.max_distance_flops = std::max(c.max_distance_flops, r.distance_flops);
      c.max_sweep_flops = std::max(c.max_sweep_flops, r.sweep_flops);
      c.min_bound = std::min(c.min_bound, r.min_distance);
      const bool near = !r.brake && r.min_distance < o.near;
      if (k % o.truth_every == 0 || near) {
        pair.position[0] = q;
        pair.velocity[0] = qd;
        motion.at(t + 0.01, pair.position[1], pair.velocity[1]);
        const auto samples = test::brakingMotion(pair, 0, intervals);
        const double closest = test::closestAlong(checker, samples);
        ++c.truth_cycles;
        c.truth_samples += samples.size();
        c.truth_near += near && k % o.truth_every != 0 ? 1 : 0;
        if (r.brake) {
          ++c.truth_brakes;
          c.false_alarms += closest > o.safety ? 1 : 0;
        } else {
          ++c.truth_approved;
          c.closest_truth = std::min(c.closest_truth, closest);
          if (closest <= o.safety) {
            ++c.missed;
            std::printf("MISSED: cycle %llu approved, braking motion comes within %.9f m\n",
                        static_cast<unsigned long long>(k), closest);
          }
        }
      }
      if (k + 1 == static_cast<std::uint64_t>(o.segment)) rss_start = residentKib();
      if ((k + 1) % 1'000'000 == 0) {
        const double s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::printf(
            "  %llu cycles, %.0f s, %llu brakes, %llu truth cycles, %llu missed, RSS %ld KiB\n",
            static_cast<unsigned long long>(k + 1), s, static_cast<unsigned long long>(c.brakes),
            static_cast<unsigned long long>(c.truth_cycles),
            static_cast<unsigned long long>(c.missed), residentKib());
        std::fflush(stdout);
      }
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const long rss_end = residentKib();
  std::printf("cycles                       %llu\n", static_cast<unsigned long long>(c.cycles));
  std::printf("brake cycles                 %llu (%.2f %%)\n",
              static_cast<unsigned long long>(c.brakes), 100.0 * c.brakes / c.cycles);
  std::printf(
      "ground-truth cycles          %llu (%llu approved, %llu of them for a bound < %g m; "
      "%llu brake), %llu braking samples\n",
      static_cast<unsigned long long>(c.truth_cycles),
      static_cast<unsigned long long>(c.truth_approved),
      static_cast<unsigned long long>(c.truth_near), o.near,
      static_cast<unsigned long long>(c.truth_brakes),
      static_cast<unsigned long long>(c.truth_samples));
  std::printf("missed collisions            %llu (closest approved braking motion %.6f m)\n",
              static_cast<unsigned long long>(c.missed), c.closest_truth);
  std::printf("false alarms                 %llu of %llu sampled brake cycles\n",
              static_cast<unsigned long long>(c.false_alarms),
              static_cast<unsigned long long>(c.truth_brakes));
  std::printf("max distance FLOPs / cycle   %llu (budget %llu)\n",
              static_cast<unsigned long long>(c.max_distance_flops),
              static_cast<unsigned long long>(o.budget));
  std::printf("max sweep + eq. 30 FLOPs     %llu\n",
              static_cast<unsigned long long>(c.max_sweep_flops));
  std::printf("smallest distance bound      %.6f m\n", c.min_bound);
  std::printf("RSS after segment 1 / end    %ld / %ld KiB (peak %ld KiB)\n", rss_start, rss_end,
              peakKib());
  std::printf("wall time                    %.0f s (%.1f us per cycle incl. ground truth)\n",
              seconds, 1e6 * seconds / c.cycles);
  const bool flat = rss_end <= rss_start + 1024;  // within 1 MiB
  const bool ok = c.missed == 0 && c.max_distance_flops <= o.budget && flat;
  std::printf("%s\n", ok ? "SOAK PASSED" : "SOAK FAILED");
  return ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ssch_soak: the real-time checker for many cycles of random motion"};
  Options o;
  app.add_option("--model", o.model, "collision model (the sample humanoid)");
  app.add_option("--cycles", o.cycles, "control cycles");
  app.add_option("--segment", o.segment, "cycles per random motion")->check(CLI::PositiveNumber);
  app.add_option("--truth-every", o.truth_every, "ground truth on every N-th cycle")
      ->check(CLI::PositiveNumber);
  app.add_option("--near", o.near, "and on every approved cycle with a bound below this [m]");
  app.add_option("--safety-distance", o.safety, "brake at or below this distance [m]");
  app.add_option("--budget-flops", o.budget, "real-time FLOP budget per cycle");
  app.add_option("--seed", o.seed, "seed of the random motions");
  app.add_option("--clearance", o.clearance,
                 "every motion's centre keeps the bodies this apart [m]");
  app.add_option("--amplitude", o.amplitude, "largest amplitude, as a fraction of the joint range");
  CLI11_PARSE(app, argc, argv);
  return run(o);
}
