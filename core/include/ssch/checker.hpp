// The swept-volume self-collision checker (paper Sec. I steps 1-4, Sec. III, Sec. IV).
//
// Construction does all allocation: it resolves the kinematic tree, the body pairs and their
// lowest common ancestor (lca) frames (Fig. 3), and lays out one buffer for every swept volume
// V_k^i a pair needs (eq. 12). `cycle` then runs one control cycle without allocating or throwing:
//   1. joint intervals from (q, qd) (eq. 35-37),
//   2. swept volumes of every body, joint by joint from its frame down to the shallowest lca it
//      is checked in (eq. 12, operators eq. 18, 24-28),
//   3. distances of every non-ignored pair in its lca frame:
//      plain:     GJK_r to convergence for every pair (eq. 15-16);
//      real-time: bounds D carried over by eq. 30-31, then GJK_r iterations under a FLOP budget,
//                 first on pairs not proven safe (3c), then round robin (3d),
//   4. brake when some bound is <= the safety distance.
//
// Real-time FLOP budget: before each GJK step the checker compares the step's worst case
// (gjkWorstCaseBeginFlops / gjkWorstCaseIterationFlops in gjk.hpp) with what is left, so a cycle
// never spends more than `budget_flops` on distances.
// The sweep and eq. 30-31 cost at most a fixed amount per cycle that depends only on the model:
// a swept volume whose inputs (the joint intervals on its chain) are bitwise those of the last
// sweep is not swept again, since the sweep would reproduce its points bit for bit; its FLOPs are
// then not spent and not counted.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "ssch/gjk.hpp"
#include "ssch/intervals.hpp"
#include "ssch/kinematics.hpp"
#include "ssch/model.hpp"
#include "ssch/sweep.hpp"

namespace ssch {

enum class CheckMode { kPlain, kRealtime };

struct CheckerSettings {
  IntervalSettings intervals;
  double safety_distance = 0.0;        ///< brake when a distance bound is <= this [m]
  std::uint64_t budget_flops = 55000;  ///< real-time mode: FLOPs per cycle for GJK_r iterations
  GjkSettings gjk;
};

/// A swept volume V_k^i: body i swept into frame k; its points live in the checker's buffer.
struct SweptVolume {
  int body = 0;
  int frame = 0;
  std::uint32_t offset = 0;  ///< first point in the buffer
  std::uint32_t count = 0;
  double radius = 0.0;
  double norm_bound = 0.0;  ///< upper bound on the points' norms (GJK's rounding allowance)
  double change = 0.0;      ///< Delta of eq. 30 against the previous cycle (used volumes only)
  bool used = false;        ///< some pair is checked with this volume
};

struct BodyPair {
  int body_a = 0;
  int body_b = 0;
  int lca = 0;       ///< frame the pair is checked in
  int volume_a = 0;  ///< index of V_lca^a
  int volume_b = 0;
};

struct CycleResult {
  bool brake = true;
  double min_distance = 0.0;  ///< smallest lower bound of all pairs [m]
  int min_pair = -1;          ///< its index in pairs(), -1 if the model has no pairs
  std::uint64_t distance_flops = 0;
  std::uint64_t sweep_flops = 0;
  int gjk_iterations = 0;
  int unproven_pairs = 0;  ///< pairs whose bound is <= the safety distance
};

/// The sizes the paper reports for Justin (Sec. III-F): bodies, points, swept volumes, points.
struct CheckerCounts {
  int bodies = 0;
  int points = 0;
  int swept_volumes = 0;
  int swept_points = 0;
  int pairs = 0;
};

class Checker {
 public:
  /// Throws InputError for a model the checker cannot use (e.g. a joint without a_max or a_B
  /// and no default, or more than kMaxPairs pairs to check), or std::length_error if a swept
  /// volume would exceed 2^31 points.
  Checker(const Model& model, const CheckerSettings& settings);

  /// The most pairs a checker takes: 2,896 bodies with none ignored. A pair's state takes about
  /// 120 bytes (measured: 2,000 bodies, 2.0 M pairs, 0.48 GB), so this is about 0.5 GB, where a
  /// model of 20,000 bodies asked for 24 GB and ended in std::bad_alloc. A robot has tens of
  /// bodies, and a real-time cycle visits every pair.
  static constexpr std::size_t kMaxPairs = std::size_t{1} << 22;

  // Neither copyable nor movable: members point into the object itself (each pair's slot into
  // points_, intervals_ at kinematics_), and a copy or a move would leave them pointing at the
  // source. Keep it in place or behind a std::unique_ptr.
  Checker(const Checker&) = delete;
  Checker& operator=(const Checker&) = delete;

  /// One control cycle for joint positions q and velocities qd (one value per independent
  /// joint, in Kinematics::jointNames() order). No allocation, no exception.
  CycleResult cycle(std::span<const double> q, std::span<const double> qd, CheckMode mode) noexcept;

  /// Forgets the real-time state: all bounds back to 0, GJK states cold (as at construction).
  void reset() noexcept;

  const Kinematics& kinematics() const { return kinematics_; }
  const Model& model() const { return model_; }
  const CheckerSettings& settings() const { return settings_; }
  CheckerCounts counts() const;
  const std::vector<BodyPair>& pairs() const { return pairs_; }
  const std::vector<SweptVolume>& sweptVolumes() const { return volumes_; }
  /// The volume's current points and radius (valid until the next cycle).
  SschView sweptVolume(int index) const;
  /// The current lower bound D of a pair.
  double bound(int pair) const { return bounds_[pair]; }
  /// The joint intervals of the last cycle, per frame.
  std::span<const Interval> frameIntervals() const { return frame_intervals_; }

 private:
  // Sweeps every body's chain; with `measure`, also eq. 30 for every used volume.
  void sweepAll(std::span<const double> q, std::span<const double> qd, bool measure,
                std::uint64_t& flops);
  void runPlain(CycleResult& result);
  void runRealtime(CycleResult& result);
  // One GJK step on a pair within the remaining budget; false when the budget does not allow it.
  bool stepPair(int pair, std::uint64_t& remaining, CycleResult& result);

  Model model_;
  CheckerSettings settings_;
  Kinematics kinematics_;
  JointIntervals intervals_;

  // For every body, the chain of swept volumes from its own frame downward (index into volumes_).
  std::vector<std::vector<int>> body_volumes_;
  std::vector<SweptVolume> volumes_;
  std::vector<Vec3> points_;  // this cycle's swept points (last cycle's until sweepAll)
  bool has_previous_ = false;

  // Every step of the volume chains (input volume, output volume), grouped in batches by the
  // frame swept out of, children before parents; the jobs of one batch, and their volumes.
  struct SweepStep {
    int in = 0;
    int out = 0;
  };
  struct SweepBatch {
    int frame = 0;
    int begin = 0;  ///< range in sweep_steps_
    int end = 0;
  };
  std::vector<SweepStep> sweep_steps_;
  std::vector<SweepBatch> sweep_batches_;
  std::vector<SweepJob> sweep_jobs_;
  std::vector<int> job_volumes_;

  std::vector<Pose> origin_;               // per frame
  std::vector<Interval> frame_intervals_;  // per frame
  std::vector<JointSweep> joint_sweeps_;   // per frame
  // Skipping unchanged sweeps: the interval joint_sweeps_[f] was prepared for, whether it differs
  // from the one before (per frame), whether a volume was swept anew this cycle (per volume), and
  // whether the buffer holds the sweep of those intervals at all (false before the first cycle).
  std::vector<Interval> prepared_;
  std::vector<char> frame_moved_;
  std::vector<char> volume_moved_;
  std::vector<std::uint64_t> volume_swept_;  // per volume: cycle in which it was last swept anew
  bool swept_ = false;

  std::vector<BodyPair> pairs_;
  std::vector<double> bounds_;        // D per pair
  std::vector<GjkState> states_;      // per pair, persistent across cycles
  std::vector<std::uint64_t> begun_;  // cycle number in which the pair's state last began
  // Per pair, what a GJK step needs besides the volumes' radii and bounds (fixed at construction):
  // its volumes, their first points in points_, and gjkWorstCaseBeginFlops and
  // gjkWorstCaseIterationFlops of their point counts.
  struct PairSlot {
    int volume_a = 0;
    int volume_b = 0;
    const Vec3* points_a = nullptr;
    const Vec3* points_b = nullptr;
    std::uint64_t worst_begin = 0;
    std::uint64_t worst_iteration = 0;
  };
  std::vector<PairSlot> slots_;
  std::uint64_t cycle_number_ = 0;
  std::size_t round_robin_ = 0;
};

/// Lower bounds on the distances of the bodies themselves (not swept) at configuration q, one per
/// pair of `checker.pairs()`, to GJK precision. For plots and tests: it allocates.
std::vector<double> stateDistances(const Checker& checker, std::span<const double> q);

}  // namespace ssch
