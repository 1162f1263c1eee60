#include "ssch/checker.hpp"

#include "gjk_step.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

#include "ssch/rounding.hpp"

namespace ssch {
namespace {

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();
// Swept volumes beyond this many points are refused at construction: they would not fit a
// real-time cycle anyway, and a model that asks for them most likely uses circ2 (or circS) on
// too many joints of a chain.
constexpr std::uint64_t kMaxVolumePoints = 1u << 20;
constexpr std::uint64_t kNever = std::numeric_limits<std::uint64_t>::max();  // state not begun
constexpr std::uint64_t kFlopsChange = 8;       // eq. 30 per volume, besides applySweep's share
constexpr std::uint64_t kFlopsBoundUpdate = 6;  // eq. 31 with its rounding allowance

bool sameBits(const Interval& a, const Interval& b) {
  return std::bit_cast<std::uint64_t>(a.lo) == std::bit_cast<std::uint64_t>(b.lo) &&
         std::bit_cast<std::uint64_t>(a.hi) == std::bit_cast<std::uint64_t>(b.hi);
}

int stepsToAncestor(const Kinematics& kinematics, int frame, int ancestor) {
  int steps = 0;
  for (int at = frame; at != ancestor; at = kinematics.parent(at)) ++steps;
  return steps;
}

}  // namespace

Checker::Checker(const Model& model, const CheckerSettings& settings)
    : model_(model),
      settings_(settings),
      kinematics_(model_),
      intervals_(kinematics_, settings.intervals) {
  if (!(settings.safety_distance >= 0.0) || !std::isfinite(settings.safety_distance)) {
    throw InputError("safety distance: expected a finite value >= 0 m");
  }
  const int body_count = static_cast<int>(model_.bodies.size());
  std::vector<int> body_frame(body_count);
  for (int i = 0; i < body_count; ++i)
    body_frame[i] = kinematics_.frameIndex(model_.bodies[i].frame);

  std::set<std::pair<std::string, std::string>> ignored;
  for (const IgnorePair& p : model_.ignore_pairs) {
    ignored.insert({p.body_a, p.body_b});
    ignored.insert({p.body_b, p.body_a});
  }
  // Counted before the pairs are made (ignored holds each ignored pair twice).
  const std::uint64_t all_pairs = std::uint64_t(body_count) * (body_count - 1) / 2;
  if (all_pairs - std::min<std::uint64_t>(all_pairs, ignored.size() / 2) > kMaxPairs) {
    throw InputError(std::to_string(body_count) + " bodies make " + std::to_string(all_pairs) +
                     " pairs (" + std::to_string(ignored.size() / 2) +
                     " of them ignored); the checker takes at most " + std::to_string(kMaxPairs));
  }
  std::vector<int> steps_needed(body_count, 0);
  for (int a = 0; a < body_count; ++a) {
    for (int b = a + 1; b < body_count; ++b) {
      if (ignored.count({model_.bodies[a].name, model_.bodies[b].name})) continue;
      BodyPair pair;
      pair.body_a = a;
      pair.body_b = b;
      pair.lca = kinematics_.lowestCommonAncestor(body_frame[a], body_frame[b]);
      steps_needed[a] =
          std::max(steps_needed[a], stepsToAncestor(kinematics_, body_frame[a], pair.lca));
      steps_needed[b] =
          std::max(steps_needed[b], stepsToAncestor(kinematics_, body_frame[b], pair.lca));
      pairs_.push_back(pair);
    }
  }

  // Lay out the chain of swept volumes of every body (eq. 12).
  std::uint64_t total = 0;
  body_volumes_.resize(body_count);
  for (int i = 0; i < body_count; ++i) {
    std::uint64_t count = model_.bodies[i].shape.size();
    int frame = body_frame[i];
    for (int step = 0; step <= steps_needed[i]; ++step) {
      if (step > 0) {
        const auto& joint = kinematics_.frame(frame).joint;
        if (joint) count *= static_cast<std::uint64_t>(sweepMultiplier(joint->sweep));
        frame = kinematics_.parent(frame);
      }
      if (count > kMaxVolumePoints) {
        throw InputError("body '" + model_.bodies[i].name + "': its swept volume in frame '" +
                         kinematics_.frame(frame).name + "' would have " + std::to_string(count) +
                         " points; use circ1 or trans1 on more joints of its chain");
      }
      SweptVolume v;
      v.body = i;
      v.frame = frame;
      v.offset = static_cast<std::uint32_t>(total);
      v.count = static_cast<std::uint32_t>(count);
      v.radius = model_.bodies[i].shape.radius();
      body_volumes_[i].push_back(static_cast<int>(volumes_.size()));
      volumes_.push_back(v);
      total += count;
      if (total > std::numeric_limits<std::uint32_t>::max()) {
        throw std::length_error("swept volumes exceed 2^32 points");
      }
    }
  }
  points_.assign(total, Vec3::Zero());
  // A body in its own frame is the body itself (the first volume of its chain), in both buffers.
  for (int i = 0; i < body_count; ++i) {
    const SweptVolume& own = volumes_[body_volumes_[i][0]];
    std::copy(model_.bodies[i].shape.points().begin(), model_.bodies[i].shape.points().end(),
              points_.begin() + own.offset);
  }
  for (int i = 0; i < body_count; ++i) {
    double max2 = 0.0;
    for (const Vec3& p : model_.bodies[i].shape.points()) max2 = std::max(max2, p.squaredNorm());
    volumes_[body_volumes_[i][0]].norm_bound = (1.0 + 4.0 * kEpsilon) * std::sqrt(max2);
  }
  for (BodyPair& pair : pairs_) {
    pair.volume_a =
        body_volumes_[pair.body_a][stepsToAncestor(kinematics_, body_frame[pair.body_a], pair.lca)];
    pair.volume_b =
        body_volumes_[pair.body_b][stepsToAncestor(kinematics_, body_frame[pair.body_b], pair.lca)];
    volumes_[pair.volume_a].used = true;
    volumes_[pair.volume_b].used = true;
  }

  // The sweep steps grouped by the frame they sweep out of, deepest frames first: a volume's
  // input lies in a child frame of its own, so its step comes after the step that made the input.
  std::vector<std::vector<SweepStep>> by_frame(kinematics_.frameCount());
  for (const std::vector<int>& chain : body_volumes_) {
    for (std::size_t k = 1; k < chain.size(); ++k)
      by_frame[volumes_[chain[k - 1]].frame].push_back({chain[k - 1], chain[k]});
  }
  std::size_t largest = 0;
  const std::vector<int>& order = kinematics_.topologicalOrder();
  for (auto f = order.rbegin(); f != order.rend(); ++f) {
    if (by_frame[*f].empty()) continue;
    const int begin = static_cast<int>(sweep_steps_.size());
    sweep_steps_.insert(sweep_steps_.end(), by_frame[*f].begin(), by_frame[*f].end());
    sweep_batches_.push_back({*f, begin, static_cast<int>(sweep_steps_.size())});
    largest = std::max(largest, by_frame[*f].size());
  }
  sweep_jobs_.resize(largest);
  job_volumes_.resize(largest);

  origin_.reserve(kinematics_.frameCount());
  for (int f = 0; f < kinematics_.frameCount(); ++f)
    origin_.push_back(originPose(kinematics_.frame(f).origin));
  frame_intervals_.assign(kinematics_.frameCount(), Interval{});
  joint_sweeps_.reserve(kinematics_.frameCount());
  for (int f = 0; f < kinematics_.frameCount(); ++f)
    joint_sweeps_.push_back(prepareFixed(origin_[f]));
  prepared_.assign(kinematics_.frameCount(), Interval{});
  frame_moved_.assign(kinematics_.frameCount(), 1);
  volume_moved_.assign(volumes_.size(), 0);  // a body in its own frame never moves
  volume_swept_.assign(volumes_.size(), 0);
  bounds_.assign(pairs_.size(), 0.0);
  states_.assign(pairs_.size(), GjkState{});
  begun_.assign(pairs_.size(), kNever);
  for (const BodyPair& pair : pairs_) {
    const SweptVolume& a = volumes_[pair.volume_a];
    const SweptVolume& b = volumes_[pair.volume_b];
    slots_.push_back({pair.volume_a, pair.volume_b, points_.data() + a.offset,
                      points_.data() + b.offset, gjkWorstCaseBeginFlops(a.count, b.count),
                      gjkWorstCaseIterationFlops(a.count, b.count)});
  }
}

CheckerCounts Checker::counts() const {
  CheckerCounts c;
  c.bodies = static_cast<int>(model_.bodies.size());
  for (const Body& body : model_.bodies) c.points += static_cast<int>(body.shape.size());
  c.swept_volumes = static_cast<int>(volumes_.size());
  c.swept_points = static_cast<int>(points_.size());
  c.pairs = static_cast<int>(pairs_.size());
  return c;
}

SschView Checker::sweptVolume(int index) const {
  const SweptVolume& v = volumes_[index];
  return {std::span<const Vec3>(points_.data() + v.offset, v.count), v.radius};
}

void Checker::reset() noexcept {
  std::fill(bounds_.begin(), bounds_.end(), 0.0);
  std::fill(states_.begin(), states_.end(), GjkState{});
  std::fill(begun_.begin(), begun_.end(), kNever);
  has_previous_ = false;
  round_robin_ = 0;
}

void Checker::sweepAll(std::span<const double> q, std::span<const double> qd, bool measure,
                       std::uint64_t& flops) {
  intervals_.compute(q, qd, frame_intervals_);
  // prepareJointSweep and applySweep are deterministic functions of their inputs, so a joint whose
  // interval has the same bits as at its last preparation yields the same maps, and a volume whose
  // input volume and joint are both unchanged would be swept into the same points, radius and norm
  // bound: those are kept instead of recomputed. Bitwise, not ==, since -0.0 == 0.0.
  for (int f = 0; f < kinematics_.frameCount(); ++f) {
    const auto& joint = kinematics_.frame(f).joint;
    frame_moved_[f] = !swept_ || (joint && !sameBits(frame_intervals_[f], prepared_[f]));
    if (joint && frame_moved_[f]) {
      prepareJointSweep(*joint, frame_intervals_[f], origin_[f], flops, joint_sweeps_[f]);
      prepared_[f] = frame_intervals_[f];
    }
  }
  // One batch per frame, children before parents, so every input volume is final before its
  // batch (see the constructor).
  for (const SweepBatch& batch : sweep_batches_) {
    std::size_t jobs = 0;
    for (int i = batch.begin; i < batch.end; ++i) {
      const SweepStep& step = sweep_steps_[i];
      const SweptVolume& in = volumes_[step.in];
      SweptVolume& out = volumes_[step.out];
      const bool change = measure && out.used;
      volume_moved_[step.out] = frame_moved_[batch.frame] || volume_moved_[step.in];
      if (!volume_moved_[step.out]) {
        // The same points as last cycle: eq. 30 with no move, exactly what measuring gives.
        if (change) {
          out.change = rounding::sweepChange(0.0, out.radius, out.radius);
          flops += kFlopsChange;
        }
        continue;
      }
      volume_swept_[step.out] = cycle_number_;
      // The step from in.frame to its parent (= out.frame): its joint, then its origin. The
      // output overwrites last cycle's points of the volume in place; where eq. 30 is needed,
      // applySweeps measures their moves on the way.
      SweepJob& job = sweep_jobs_[jobs];
      job.points = std::span<const Vec3>(points_.data() + in.offset, in.count);
      job.radius = in.radius;
      job.norm_bound = in.norm_bound;
      job.out = std::span<Vec3>(points_.data() + out.offset, out.count);
      job.measure = change;
      job_volumes_[jobs++] = step.out;
    }
    applySweeps(joint_sweeps_[batch.frame], std::span<SweepJob>(sweep_jobs_.data(), jobs), flops);
    for (std::size_t j = 0; j < jobs; ++j) {
      const SweepJob& job = sweep_jobs_[j];
      SweptVolume& out = volumes_[job_volumes_[j]];
      if (job.measure) {
        // eq. 30 with its rounding allowance (rounding.hpp).
        out.change = rounding::sweepChange(job.max_move, job.result.radius, out.radius);
        flops += kFlopsChange;
      }
      out.radius = job.result.radius;
      out.norm_bound = job.result.norm_bound;
    }
  }
  swept_ = true;
}

// Inlined into runRealtime's two loops, with the GJK step's common path (gjk_step.hpp): it runs a
// few hundred times per cycle, and a call of its own cost about a fifth of its instructions
// (callgrind). Everything it needs of the pair is in one PairSlot, since the calls that remain
// (the support scans, gjk.cpp's rare cases) make the compiler reload every member it uses.
[[gnu::always_inline]] inline bool Checker::stepPair(int p, std::uint64_t& remaining,
                                                     CycleResult& result) {
  const PairSlot& slot = slots_[p];
  GjkState& state = states_[p];
  const bool begun = begun_[p] == cycle_number_;
  // The step's worst case must fit what is left of the budget.
  if ((begun ? slot.worst_iteration : slot.worst_begin) > remaining) return false;
  const SweptVolume& va = volumes_[slot.volume_a];
  const SweptVolume& vb = volumes_[slot.volume_b];
  const SschView a = {std::span<const Vec3>(slot.points_a, va.count), va.radius};
  const SschView b = {std::span<const Vec3>(slot.points_b, vb.count), vb.radius};
  if (!begun) {
    detail::gjkBeginStep(state, a, b, va.norm_bound, vb.norm_bound);
    begun_[p] = cycle_number_;
    remaining -= state.flops;
    result.distance_flops += state.flops;
    // gjkBegin starts the hull's lower bound at 0, whose eq. 15-16 bound is 0, and D >= 0 (every
    // D is clamped at 0): max(D, 0) is D, so D is left as it is.
    return true;
  }
  const std::uint64_t before = state.flops;
  detail::gjkIterateStep(state, a, b, settings_.gjk);
  ++result.gjk_iterations;
  const std::uint64_t spent = state.flops - before;
  remaining -= spent;
  result.distance_flops += spent;
  // Footnote 4: an iteration whose own bound is lower never lowers D.
  bounds_[p] = std::max(bounds_[p], gjkLowerBound(state, a.radius + b.radius));
  return true;
}

void Checker::runPlain(CycleResult& result) {
  for (std::size_t p = 0; p < pairs_.size(); ++p) {
    const SschView a = sweptVolume(pairs_[p].volume_a);
    const SschView b = sweptVolume(pairs_[p].volume_b);
    GjkState& state = states_[p];
    detail::gjkBeginStep(state, a, b, volumes_[pairs_[p].volume_a].norm_bound,
                         volumes_[pairs_[p].volume_b].norm_bound);
    while (!detail::gjkIterateStep(state, a, b, settings_.gjk)) ++result.gjk_iterations;
    begun_[p] = cycle_number_;
    result.distance_flops += state.flops;
    bounds_[p] = gjkLowerBound(state, a.radius + b.radius);
  }
}

void Checker::runRealtime(CycleResult& result) {
  const std::size_t count = pairs_.size();  // a local: the loops call into gjk.cpp
  if (!has_previous_) {
    std::fill(bounds_.begin(), bounds_.end(), 0.0);  // no valid bound yet (paper Fig. 10)
  } else {
    for (std::size_t p = 0; p < count; ++p) {  // eq. 31
      const BodyPair& pair = pairs_[p];
      const double shrink = volumes_[pair.volume_a].change + volumes_[pair.volume_b].change;
      // eq. 31 with its rounding allowance (rounding.hpp).
      bounds_[p] = rounding::shrinkBound(bounds_[p], shrink);
      // Neither volume was swept anew since the pair's state began: its geometry is bitwise the
      // one the state was computed on, so the state carries on as the warm start itself (its
      // bounds hold for this geometry), and gjkBegin, which would restart from its simplex and
      // lose its lower bound, is not needed.
      if (begun_[p] != kNever &&
          begun_[p] >= std::max(volume_swept_[pair.volume_a], volume_swept_[pair.volume_b])) {
        begun_[p] = cycle_number_;
      }
    }
    result.sweep_flops += kFlopsBoundUpdate * count;
  }
  std::uint64_t remaining = settings_.budget_flops;
  const double safe = settings_.safety_distance;
  const auto converged = [&](std::size_t p) {
    return begun_[p] == cycle_number_ && states_[p].converged;
  };
  // 3c: pairs not proven safe first, each until proven, converged, or out of budget.
  for (std::size_t p = 0; p < count; ++p) {
    while (bounds_[p] <= safe && !converged(p)) {
      if (!stepPair(static_cast<int>(p), remaining, result)) return;
    }
  }
  // 3d: one step per pair, round robin, while the budget lasts and some pair can improve.
  std::size_t idle = 0;
  std::size_t next = round_robin_;  // a local (the member would be stored every step)
  while (idle < count) {
    const std::size_t p = next;
    next = p + 1 == count ? 0 : p + 1;
    if (converged(p)) {
      ++idle;
      continue;
    }
    if (!stepPair(static_cast<int>(p), remaining, result)) break;
    idle = 0;
  }
  round_robin_ = next;
}

CycleResult Checker::cycle(std::span<const double> q, std::span<const double> qd,
                           CheckMode mode) noexcept {
  CycleResult result;
  ++cycle_number_;
  sweepAll(q, qd, mode == CheckMode::kRealtime && has_previous_, result.sweep_flops);
  if (mode == CheckMode::kRealtime) {
    runRealtime(result);
    has_previous_ = true;
  } else {
    runPlain(result);
    has_previous_ = false;  // plain cycles do not maintain the previous geometry
  }
  result.min_distance = std::numeric_limits<double>::infinity();
  for (std::size_t p = 0; p < pairs_.size(); ++p) {
    if (bounds_[p] < result.min_distance) {
      result.min_distance = bounds_[p];
      result.min_pair = static_cast<int>(p);
    }
    if (bounds_[p] <= settings_.safety_distance) ++result.unproven_pairs;
  }
  result.brake = result.unproven_pairs > 0;
  return result;
}

std::vector<double> stateDistances(const Checker& checker, std::span<const double> q) {
  const Kinematics& kinematics = checker.kinematics();
  const Model& model = checker.model();
  std::vector<Pose> world(kinematics.frameCount());
  kinematics.worldPoses(q, world);
  std::vector<std::vector<Vec3>> placed;
  for (const Body& body : model.bodies) {
    const Pose& pose = world[kinematics.frameIndex(body.frame)];
    std::vector<Vec3> points;
    for (const Vec3& p : body.shape.points()) points.push_back(pose * p);
    placed.push_back(std::move(points));
  }
  std::vector<double> distances;
  for (const BodyPair& pair : checker.pairs()) {
    distances.push_back(gjkDistance({placed[pair.body_a], model.bodies[pair.body_a].shape.radius()},
                                    {placed[pair.body_b], model.bodies[pair.body_b].shape.radius()})
                            .lower);
  }
  return distances;
}

}  // namespace ssch
