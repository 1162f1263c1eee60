// Sweep operators: the effect of one joint moving through an interval on an SSCH (paper
// Sec. III-E to III-G). Each maps V(r; P) in the joint's frame C_i to an SSCH in the parent frame
// C_j that contains the input for every joint value in the interval:
//   first the joint motion in the auxiliary frame C_i' (eq. 22-28), then the fixed origin (eq. 18).
//
// Points are split into their axial part h = (p . a) a and their radial part u = p - h, whose
// length rho is the radius of the circle the point travels on. The paper writes |p_l| for rho
// (an upper bound) and writes eq. 25 and 26 with the whole position vector p_{1/2}; in 3D only
// the radial part may be scaled or added, otherwise points off the rotation plane through the
// origin leave the bound (a point on the axis would be moved along it). This code uses the
// radial part; see README, "Sweep operators".
//
// Intervals wider than the operator's formula allows (circ1, circ2: 2 phi >= pi; circS:N:
// Delta alpha > pi / 3) use a bound of the full circle instead: the circle's centre h with radius
// rho for circ1 and circ2, a circumscribed regular (N+2)-gon for circS:N. The number of output
// points never depends on the interval, so eq. 30 can pair points from cycle to cycle.
//
// Rounding: each step adds the budget of rounding.hpp (a bound on the rounding of the rotation
// matrices, the angles, the point transforms and the radius formula, derived per operator), so
// the output contains the exact swept volume of the double inputs.
#pragma once

#include <cstdint>
#include <span>

#include "ssch/intervals.hpp"
#include "ssch/kinematics.hpp"
#include "ssch/model.hpp"
#include "ssch/rounding.hpp"

namespace ssch {

/// Output points per input point: circ1 1, circ2 2, circS:N N+2, trans1 1, trans2 2.
int sweepMultiplier(const SweepOperator& op);

/// Largest N of circS:N.
inline constexpr int kMaxCircSegments = 8;

/// One joint's sweep for one cycle, with the frame's fixed origin folded in. Every operator maps
/// each input point p to `count` output points that are affine in p (the axial part (p . a) a is
/// linear in p), so the per-point work is `count` 3x3 transforms; the output radius is
///   r' = r + radius_per_rho * max rho + radius_offset   (+ the rounding budget).
struct JointSweep {
  int count = 1;  ///< sweepMultiplier of the operator
  Eigen::Matrix3d linear[kMaxCircSegments + 2];
  Vec3 translation[kMaxCircSegments + 2];
  Vec3 axis = Vec3::UnitZ();      ///< unit axis in the joint's frame, for rho
  double radius_per_rho = 0.0;    ///< circ1: sin phi (eq. 24); circ2: (1 - cos phi) / 2 (eq. 25)
  double radius_offset = 0.0;     ///< trans1: |d1 - d0| / 2 (eq. 27)
  double translation_norm = 0.0;  ///< largest |translation|, for the rounding budget
  double linear_norm = 0.0;       ///< bound on the maps' operator norm (rounding::mapGainBound)
  bool full_circle = false;       ///< the interval is too wide for the operator's own formula
  rounding::SweepBudget budget;   ///< the rounding budget of this step (rounding.hpp)
};

/// Prepares a moving joint's sweep over `interval`, followed by the fixed transform `origin`.
JointSweep prepareJointSweep(const Joint& joint, const Interval& interval, const Pose& origin,
                             std::uint64_t& flops);
/// The same, written into `sweep` (the checker's per-frame sweeps are prepared in place: a
/// JointSweep holds ten maps, and copying one cost about as much as preparing a circ1 joint).
void prepareJointSweep(const Joint& joint, const Interval& interval, const Pose& origin,
                       std::uint64_t& flops, JointSweep& sweep);

/// A fixed frame (eq. 18) as a sweep with one affine map.
JointSweep prepareFixed(const Pose& origin);

/// Radius of a swept SSCH, and an upper bound on the norms of its points.
struct SweepOutput {
  double radius = 0.0;
  double norm_bound = 0.0;
};

/// Applies the sweep to (points, radius), whose largest point norm is at most `norm_bound`.
/// `out` must hold sweep.count * points.size() points; output k of point l is out[l * count + k].
/// If `max_move` is given, `out` must hold the previous cycle's output of the same sweep, and
/// *max_move receives max_l |p_l - p_l'| over the overwritten points (eq. 30, without the radius
/// term), rounded to nearest: the caller adds the allowance for its rounding (relative, a few eps).
SweepOutput applySweep(const JointSweep& sweep, std::span<const Vec3> points, double radius,
                       double norm_bound, std::span<Vec3> out, std::uint64_t& flops,
                       double* max_move = nullptr);

/// One volume of a batch for applySweeps: applySweep's arguments and results.
struct SweepJob {
  std::span<const Vec3> points;  ///< input points, largest norm at most `norm_bound`
  double radius = 0.0;
  double norm_bound = 0.0;
  std::span<Vec3> out;    ///< sweep.count * points.size() points, as for applySweep
  bool measure = false;   ///< eq. 30: `out` holds the previous output, max_move receives the move
  SweepOutput result;     ///< set by applySweeps
  double max_move = 0.0;  ///< set by applySweeps when `measure`, as applySweep's *max_move
};

/// applySweep for several volumes swept by the same joint sweep (disjoint inputs and outputs):
/// results bit for bit those of one applySweep per job, and the same FLOPs, but the sweep's maps
/// are set up once for all jobs.
void applySweeps(const JointSweep& sweep, std::span<SweepJob> jobs, std::uint64_t& flops);

namespace detail {
/// One job of applySweeps as its point loop sees it: n input points at `in`, the outputs at `out`;
/// the loop writes max rho^2 and, with `measure`, eq. 30's max squared move.
/// (No default member initializers: applySweeps keeps a chunk of them on the stack, which would
/// then be zeroed on every call.)
struct SweepTask {
  const double* in;
  std::size_t n;
  double* out;
  bool measure;
  double rho2;
  double move2;
};
/// The point loop of applySweeps in its two implementations; sweepTasksAvx2 must only be called
/// when detail::hasAvx2().
void sweepTasksBaseline(const JointSweep& sweep, SweepTask* tasks, std::size_t count);
void sweepTasksAvx2(const JointSweep& sweep, SweepTask* tasks, std::size_t count);
/// applySweep's point loop in its two implementations (exposed for the test that compares them;
/// see detail::supportIndexBaseline in ssch.hpp): rho^2 and eq. 30's squared move, maximised.
/// sweepPointsAvx2 must only be called when detail::hasAvx2().
void sweepPointsBaseline(const JointSweep& sweep, const double* in, std::size_t n, double* out,
                         bool measure, double& max_rho2, double& max_move2);
void sweepPointsAvx2(const JointSweep& sweep, const double* in, std::size_t n, double* out,
                     bool measure, double& max_rho2, double& max_move2);
}  // namespace detail

}  // namespace ssch
