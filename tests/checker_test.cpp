// The checker on the sample humanoid: structure, the real-time algorithm against the plain one,
// the FLOP budget, determinism, no allocation in a cycle, and motion safety against densely
// sampled true braking motions.
#include "ssch/checker.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <type_traits>
#include <vector>

#include "ssch/model_json.hpp"
#include "ssch/trajectory.hpp"
#include "support/braking_motion.hpp"
#include "support/input_error.hpp"
#include "support/source_dir.hpp"

// Counts every malloc of this process while `g_counting` is set (operator new uses malloc).
// AddressSanitizer owns malloc itself, so the count is only taken in normal builds.
namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace
#ifndef __SANITIZE_ADDRESS__
#define SSCH_COUNT_ALLOCATIONS 1
extern "C" void* __libc_malloc(std::size_t size);
extern "C" void* __libc_calloc(std::size_t count, std::size_t size);
extern "C" void* __libc_realloc(void* pointer, std::size_t size);
extern "C" void* malloc(std::size_t size) noexcept {
  if (g_counting) ++g_allocations;
  return __libc_malloc(size);
}
extern "C" void* calloc(std::size_t count, std::size_t size) noexcept {
  if (g_counting) ++g_allocations;
  return __libc_calloc(count, size);
}
extern "C" void* realloc(void* pointer, std::size_t size) noexcept {
  if (g_counting) ++g_allocations;
  return __libc_realloc(pointer, size);
}
#endif

namespace ssch {
namespace {

std::filesystem::path dataDir() {
  return ssch::test::sourceDir() / "data" / "humanoid";
}

const Model& humanoid() {
  static const Model model = readModel(dataDir() / "model.json");
  return model;
}

CheckerSettings paperSettings() {
  CheckerSettings s;  // a_max = a_B = 20 rad/s^2 come from the model, t_L = 10 ms
  s.intervals.latency = 0.01;
  s.budget_flops = 55000;
  return s;
}

int pairIndex(const Checker& checker, const std::string& a, const std::string& b) {
  for (std::size_t p = 0; p < checker.pairs().size(); ++p) {
    const BodyPair& pair = checker.pairs()[p];
    const std::string& x = checker.model().bodies[pair.body_a].name;
    const std::string& y = checker.model().bodies[pair.body_b].name;
    if ((x == a && y == b) || (x == b && y == a)) return static_cast<int>(p);
  }
  return -1;
}

using test::RandomMotion;

TEST(Checker, CountsAndLcaFramesOfTheHumanoid) {
  const Checker checker(humanoid(), paperSettings());
  const CheckerCounts c = checker.counts();
  EXPECT_EQ(c.bodies, 26);
  EXPECT_EQ(c.points, 104);
  EXPECT_EQ(c.pairs, 26 * 25 / 2 - 44);
  EXPECT_EQ(c.swept_volumes, 192);
  EXPECT_EQ(c.swept_points, 2752);
  const int hands = pairIndex(checker, "lHand", "rHand");
  ASSERT_GE(hands, 0);
  const BodyPair& pair = checker.pairs()[hands];
  EXPECT_EQ(checker.kinematics().frame(pair.lca).name, "torso3");
  EXPECT_EQ(checker.sweptVolumes()[pair.volume_a].frame, pair.lca);
  EXPECT_EQ(checker.sweptVolumes()[pair.volume_b].frame, pair.lca);
  // Hand: 8 points, circ1 on Arm6..Arm3, circ2 on Arm2..Arm0 -> 64 points in torso3.
  EXPECT_EQ(checker.sweptVolumes()[pair.volume_a].count, 64u);
}

TEST(Checker, FirstRealtimeCycleStartsAllBoundsAtZero) {
  Checker checker(humanoid(), paperSettings());
  const std::vector<double> q(checker.kinematics().jointCount(), 0.0);
  const CycleResult first = checker.cycle(q, q, CheckMode::kRealtime);
  EXPECT_TRUE(first.brake);
  EXPECT_LE(first.distance_flops, 55000u);
  int proven = 0;
  for (int p = 0; p < static_cast<int>(checker.pairs().size()); ++p) proven += checker.bound(p) > 0;
  EXPECT_LT(proven, static_cast<int>(checker.pairs().size()));
  // At standstill the bounds are proven within a few cycles.
  CycleResult later;
  for (int cycle = 0; cycle < 40; ++cycle) later = checker.cycle(q, q, CheckMode::kRealtime);
  EXPECT_FALSE(later.brake);
}

TEST(Checker, RealtimeBoundNeverExceedsThePlainDistance) {
  const Model& model = humanoid();
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    for (std::uint64_t budget : {10000u, 55000u, 200000u}) {
      CheckerSettings settings = paperSettings();
      settings.budget_flops = budget;
      Checker plain(model, settings);
      Checker realtime(model, settings);
      const RandomMotion motion(plain.kinematics(), seed);
      std::vector<double> q(plain.kinematics().jointCount());
      std::vector<double> qd(q.size());
      for (int cycle = 0; cycle < 300; ++cycle) {
        motion.at(0.01 * cycle, q, qd);
        const CycleResult p = plain.cycle(q, qd, CheckMode::kPlain);
        const CycleResult r = realtime.cycle(q, qd, CheckMode::kRealtime);
        ASSERT_LE(r.distance_flops, budget);
        ASSERT_LE(r.min_distance, p.min_distance + 1e-12);
        ASSERT_TRUE(!p.brake || r.brake) << "cycle " << cycle;
        for (int k = 0; k < static_cast<int>(plain.pairs().size()); ++k) {
          // The plain bound is within 1e-13 relative of the swept-volume distance.
          ASSERT_LE(realtime.bound(k), plain.bound(k) * (1 + 1e-12) + 1e-12)
              << "seed " << seed << " budget " << budget << " cycle " << cycle << " pair " << k;
        }
      }
    }
  }
}

// hands-approach.csv moves 6 of the 19 joints and rests at both ends, so most swept volumes and
// many pairs keep their inputs from cycle to cycle: the checker then keeps them instead of
// recomputing them. Oracles: a fresh checker, which sweeps everything, at the same state (its
// volumes must match bit for bit), eq. 30 recomputed from two consecutive cycles' points, and
// the plain algorithm's bounds.
TEST(Checker, KeptSweepsAndStatesOnAPartlyStaticMotion) {
  Checker realtime(humanoid(), paperSettings());
  Checker plain(humanoid(), paperSettings());
  const Trajectory trajectory =
      readTrajectory(dataDir() / "hands-approach.csv", realtime.kinematics());
  const std::size_t volumes = realtime.sweptVolumes().size();
  std::vector<std::vector<Vec3>> previous(volumes);
  std::vector<double> previous_radius(volumes);
  int fresh_checks = 0;
  for (std::size_t i = 0; i < trajectory.time.size(); ++i) {
    const auto& q = trajectory.position[i];
    const auto& qd = trajectory.velocity[i];
    realtime.cycle(q, qd, CheckMode::kRealtime);
    plain.cycle(q, qd, CheckMode::kPlain);
    for (std::size_t k = 0; k < realtime.pairs().size(); ++k) {
      const int p = static_cast<int>(k);
      ASSERT_LE(realtime.bound(p), plain.bound(p) * (1 + 1e-12) + 1e-12)
          << "cycle " << i << " pair " << k;
    }
    for (std::size_t v = 0; v < volumes; ++v) {
      const SweptVolume& volume = realtime.sweptVolumes()[v];
      const SschView now = realtime.sweptVolume(static_cast<int>(v));
      if (i > 0 && volume.used) {  // eq. 30: Delta >= max |p - p'| + r - r'
        double move = 0.0;
        for (std::size_t l = 0; l < now.points.size(); ++l)
          move = std::max(move, (now.points[l] - previous[v][l]).norm());
        ASSERT_GE(volume.change, move + (now.radius - previous_radius[v]))
            << "cycle " << i << " volume " << v;
      }
      previous[v].assign(now.points.begin(), now.points.end());
      previous_radius[v] = now.radius;
    }
    if (i % 25 == 0 || i + 1 == trajectory.time.size()) {
      Checker fresh(humanoid(), paperSettings());
      fresh.cycle(q, qd, CheckMode::kRealtime);
      for (std::size_t v = 0; v < volumes; ++v) {
        const SschView kept = realtime.sweptVolume(static_cast<int>(v));
        const SschView swept = fresh.sweptVolume(static_cast<int>(v));
        ASSERT_EQ(kept.radius, swept.radius) << "cycle " << i << " volume " << v;
        ASSERT_EQ(realtime.sweptVolumes()[v].norm_bound, fresh.sweptVolumes()[v].norm_bound);
        for (std::size_t l = 0; l < kept.points.size(); ++l)
          ASSERT_EQ(kept.points[l], swept.points[l]) << "cycle " << i << " volume " << v;
      }
      ++fresh_checks;
    }
  }
  EXPECT_GE(fresh_checks, 20);
}

TEST(Checker, RunsAreDeterministic) {
  Checker a(humanoid(), paperSettings());
  Checker b(humanoid(), paperSettings());
  const RandomMotion motion(a.kinematics(), 9);
  std::vector<double> q(a.kinematics().jointCount());
  std::vector<double> qd(q.size());
  for (int cycle = 0; cycle < 100; ++cycle) {
    motion.at(0.01 * cycle, q, qd);
    const CycleResult x = a.cycle(q, qd, CheckMode::kRealtime);
    const CycleResult y = b.cycle(q, qd, CheckMode::kRealtime);
    ASSERT_EQ(x.distance_flops, y.distance_flops);
    ASSERT_EQ(x.min_distance, y.min_distance);
    ASSERT_EQ(x.min_pair, y.min_pair);
  }
}

// A Checker holds pointers into its own members, so a copy or a move would read the source's.
static_assert(!std::is_copy_constructible_v<Checker> && !std::is_copy_assignable_v<Checker> &&
              !std::is_move_constructible_v<Checker> && !std::is_move_assignable_v<Checker>);

TEST(Checker, ACycleAllocatesNothing) {
#ifndef SSCH_COUNT_ALLOCATIONS
  GTEST_SKIP() << "allocations are not counted under AddressSanitizer";
#endif
  // The counter itself works: one vector is one allocation.
  g_allocations = 0;
  g_counting = true;
  const std::vector<int>* probe = new std::vector<int>(10);
  g_counting = false;
  delete probe;
  ASSERT_EQ(g_allocations.load(), 2);  // the vector object and its buffer
  for (const CheckMode mode : {CheckMode::kPlain, CheckMode::kRealtime}) {
    Checker checker(humanoid(), paperSettings());
    const RandomMotion motion(checker.kinematics(), 4);
    std::vector<double> q(checker.kinematics().jointCount());
    std::vector<double> qd(q.size());
    g_allocations = 0;
    for (int cycle = 0; cycle < 200; ++cycle) {
      motion.at(0.01 * cycle, q, qd);
      g_counting = true;
      const CycleResult r = checker.cycle(q, qd, mode);
      g_counting = false;
      ASSERT_GE(r.min_distance, 0.0);
    }
    EXPECT_EQ(g_allocations.load(), 0) << (mode == CheckMode::kPlain ? "plain" : "realtime");
  }
}

TEST(Checker, MissingAccelerationIsAClearErrorUnlessDefaulted) {
  Model model = humanoid();
  const int frame = Kinematics(model).frameIndex("lArm3");
  Joint& elbow = *model.frames[frame].joint;
  elbow.acceleration.reset();
  try {
    Checker checker(model, paperSettings());
    FAIL();
  } catch (const InputError& e) {
    std::string expected = "/frames/";  // appended: GCC 12 warns falsely on "..." + to_string
    expected += std::to_string(frame) +
                "/joint: joint 'lArm3' has no acceleration (a_max); give one or pass "
                "--acceleration";
    EXPECT_EQ(std::string(e.what()), expected);
  }
  CheckerSettings settings = paperSettings();
  settings.intervals.default_acceleration = 20.0;
  EXPECT_NO_THROW(Checker(model, settings));
}

// A model of 20,000 bodies asked for 24 GB of pairs and ended in std::bad_alloc; past kMaxPairs
// it is an InputError, found before any pair is made.
TEST(Checker, TooManyPairsAreAClearErrorBeforeAnyIsMade) {
  Model model = humanoid();
  const Body body = model.bodies.front();
  model.ignore_pairs.clear();
  model.bodies.clear();
  for (int k = 0; k < 2897; ++k) {  // 2,897 x 2,896 / 2 = 4,194,856 pairs > 2^22
    model.bodies.push_back(body);
    model.bodies.back().name = std::to_string(k);
  }
  model.ignore_pairs.push_back({"0", "1", "adjacent"});
  EXPECT_EQ(test::inputErrorOf([&] { Checker checker(model, paperSettings()); }),
            "2897 bodies make 4194856 pairs (1 of them ignored); the checker takes at most "
            "4194304");
}

// Returns the number of approved cycles.
int expectNoMissedCollision(const Trajectory& trajectory, double safety, CheckMode mode) {
  CheckerSettings settings = paperSettings();
  settings.safety_distance = safety;
  Checker checker(humanoid(), settings);
  const JointIntervals intervals(checker.kinematics(), settings.intervals);
  int approved = 0;
  int samples = 0;
  double closest = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < trajectory.time.size(); ++k) {
    const CycleResult r = checker.cycle(trajectory.position[k], trajectory.velocity[k], mode);
    if (r.brake) continue;
    ++approved;
    const std::vector<std::vector<double>> motion = test::brakingMotion(trajectory, k, intervals);
    samples += static_cast<int>(motion.size());
    const double min = test::closestAlong(checker, motion);
    closest = std::min(closest, min);
    EXPECT_GT(min, safety) << "cycle " << k << " approved a motion that comes within " << min;
  }
  std::printf("%s, safety %.3f m: approved %d of %zu cycles, %d braking samples, closest %.4f m\n",
              mode == CheckMode::kPlain ? "plain" : "realtime", safety, approved,
              trajectory.time.size(), samples, closest);
  return approved;
}

TEST(Checker, MotionSafetyOnTheHandsApproach) {
  const Checker probe(humanoid(), paperSettings());
  const Trajectory trajectory =
      readTrajectory(dataDir() / "hands-approach.csv", probe.kinematics());
  // The wrist links Arm4 and Arm6 are 9.8 mm apart in every pose, so 5 mm is the largest
  // safety distance that still lets this robot move.
  for (const double safety : {0.0, 0.005}) {
    EXPECT_GT(expectNoMissedCollision(trajectory, safety, CheckMode::kPlain), 300);
    EXPECT_GT(expectNoMissedCollision(trajectory, safety, CheckMode::kRealtime), 300);
  }
}

TEST(Checker, MotionSafetyOnRandomMotions) {
  const Checker probe(humanoid(), paperSettings());
  int approved = 0;
  for (std::uint64_t seed : {21u, 22u, 23u, 24u}) {
    const RandomMotion motion(probe.kinematics(), seed);
    Trajectory trajectory;
    std::vector<double> q(probe.kinematics().jointCount());
    std::vector<double> qd(q.size());
    for (int k = 0; k < 300; ++k) {
      motion.at(0.01 * k, q, qd);
      trajectory.time.push_back(0.01 * k);
      trajectory.position.push_back(q);
      trajectory.velocity.push_back(qd);
    }
    approved += expectNoMissedCollision(trajectory, 0.0, CheckMode::kRealtime);
  }
  EXPECT_GT(approved, 100);
}

}  // namespace
}  // namespace ssch
