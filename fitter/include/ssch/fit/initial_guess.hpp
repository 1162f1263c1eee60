// The initial guess of Sec. V-B: "randomly choosing points from the input model and computing the
// radius by (34). This is repeated (1000x) and the smallest volume chosen."
//
// Restart k picks n distinct hull vertices with a seeded std::mt19937_64 (all picks are drawn
// up front, in restart order, from raw generator bits, so they do not depend on the standard
// library's distributions nor on threads; each pick is sorted, so equal sets are equal picks).
// Restarts run in fixed chunks on std::threads. The result is the `keep` best picks with distinct
// point sets, ordered by volume, ties broken by the lowest restart index, so it is bit-identical
// for any thread count. A restart is abandoned as soon as its volume provably exceeds the
// keep-th best volume found so far (the volume is nondecreasing in r, and the running maximum of
// eq. 34 only grows), which never changes the result.
//
// Keeping more than one start is an extension of the paper: the fitting problem has several
// local minima, and the best initial volume does not predict the best final one, so the fitter
// runs the SLP from the few best starts (fitter.hpp).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <random>
#include <span>
#include <vector>

#include "ssch/fit/fit_objective.hpp"

namespace ssch::fit {

/// Uniform integer in [0, k), k >= 1, by rejection from raw 64-bit generator output (unbiased).
std::uint64_t uniformBelow(std::mt19937_64& engine, std::uint64_t k);

/// `restarts` picks of `n` distinct indices in [0, m) (n <= m), each sorted ascending,
/// concatenated: restart k uses entries [k n, k n + n).
std::vector<std::uint32_t> randomPicks(std::size_t m, int n, int restarts, std::uint64_t seed);

struct InitialGuessOptions {
  int points = 4;  ///< n, at most the number of targets
  int restarts = 1000;
  /// Only restarts first_restart .. restarts - 1 are evaluated (a block of the fitter's search,
  /// fitter.hpp). Restart k's pick does not depend on `restarts` (randomPicks draws in restart
  /// order), so a block's picks are the same whatever the total.
  int first_restart = 0;
  std::uint64_t seed = 1;
  int threads = 1;  ///< worker threads (>= 1)
  int keep = 1;     ///< how many of the best distinct picks to return (>= 1)
  /// Each pick's points are moved toward the targets' centroid c: c + contraction (q - c). 1 (the
  /// paper's start) keeps the hull vertices themselves; the fitter's contracted starts
  /// (searchPoints, fitter.cpp) use kContraction.
  double contraction = 1.0;
};

/// The contraction of the fitter's contracted starts (an extension of the paper). Picks of hull
/// vertices span conv P out to the body's surface, so their eq. 34 radius is small and their
/// conv P large; on some bodies the optimum has its points well inside and a large r, and the SLP
/// from the picks does not move all points inward at once. An independent search
/// (fit_second_opinion --links: multistart COBYLA from random points in the bounding box) found
/// such minima: baxter's torso at n = 4 at 1.498 x the hull from 40 of 50 starts, where the fitter
/// ended at 1.577. Probed with 8 SLP runs from the best of 1000 contracted picks: at 0.6 the
/// torso reaches 1.498; at 0.3 nothing is found. Measured on the 84 robot links against the
/// fitter without them (fit_bench --threads 1 --points 4 8, both run side by side): smaller on 3
/// (the torso -5.0 % at n = 4, panda's hand -1.4 % and icub's l_upper_arm -0.5 % at n = 8), larger
/// on none by more than 1e-9, for 1.11 x (n = 4) and 1.12 x (n = 8) the CPU time (medians of
/// per-link ratios).
inline constexpr double kContraction = 0.6;
/// How many of the best contracted picks of each block the fitter runs the SLP from. On those
/// three links the best 2 found every gain the best 4 did, at half the extra time.
inline constexpr int kContractedStarts = 2;

/// InitialGuess::restart of the starts that are not random picks.
inline constexpr int kGreedyStart = -1;
inline constexpr int kCapsuleStart = -2;  ///< the best fit at fewer points (fitter.hpp)
/// Box starts (boxStarts): kBoxStart - f for frame f (0 CGAL's optimal OBB, 1 the targets' own
/// axes, which are the canonical frame's, i.e. the principal axes, when the fitter calls it).
inline constexpr int kBoxStart = -3;
inline constexpr int kBoxFrames = 2;
/// Frustum starts (boxStarts, n = 4 and n >= 8): kFrustumStart - 3 f - a for height axis a of frame
/// f (the first of boxFrames: f = 0 for CGAL's OBB, or 1 for the targets' own axes without it).
inline constexpr int kFrustumStart = kBoxStart - kBoxFrames;

struct InitialGuess {
  std::vector<Vec3> points;
  double radius = 0.0;       ///< r(P) of eq. 34
  double volume = 0.0;       ///< vol V(r; P)
  int restart = 0;           ///< index of the winning restart, or kGreedyStart, kCapsuleStart
  double contraction = 1.0;  ///< of the random pick (InitialGuessOptions::contraction)
};

/// Called after each finished chunk with the number of restarts done so far (from any thread,
/// never concurrently).
using RestartProgress = std::function<void(int done, int total)>;

/// A deterministic start (an extension of the paper): greedy insertion for eq. 34. The first
/// point is the target farthest from the targets' centroid, each next one the target farthest
/// from the hull of the points so far (among near ties, within 1e-9 relative, the one farthest
/// from the centroid; then the lowest index). On polytope-like bodies this finds the corners,
/// which random picks rarely all hit; `restart` is kGreedyStart.
InitialGuess greedyInitialGuess(const FitObjective& objective, int points);

/// Deterministic starts from bounding boxes of the targets (an extension of the paper), one per
/// frame: CGAL's optimal oriented bounding box (oriented_bounding_box, fixed seed) and the
/// targets' own axes (the fitter passes targets in their canonical frame, canonical_frame.hpp, so
/// these are the principal axes; the CAD frame's axes are not used, since the fit must not depend
/// on them: on mirror-image links they gave different volumes, issue 4). In
/// each frame, with half-extents a >= b >= c about the box's centre: for n >= 8 the box's 8
/// corners (conv P is the box, which contains every target: r = 0 by eq. 34); for 4 <= n < 8 the
/// 4 corners of the mid-section spanned by the two largest axes (a rounded slab, r about c); for
/// n = 2, 3 the box's long mid-axis (a capsule); for n = 1 its centre. Points beyond those are
/// exact copies (so conv P is exactly the box, the rectangle or the segment). Random picks lie on
/// the body, so they rarely give a box-like conv P: on prisms the SLP from them ended in different
/// minima on mirror-image links. Starts equal to an earlier one are left out; r and the volume are
/// those of eq. 34. `frames` are boxFrames(objective.targets()).
///
/// For n >= 8 also up to three frustum starts, in the first frame only (CGAL's OBB; the targets'
/// axes without it), one per axis as the height: the bounding rectangle (in the other two axes)
/// of the top face's targets (those within 1e-3 of the extent of the top plane), at the top, and
/// the bottom face's, at the bottom; left out where both are the whole bounding rectangle (then
/// it is the box start). At n = 4 the same with each rectangle's mid-segment along its longer
/// side. Flanges and the two offset boxes of baxter's gripper fingers are wide at one end and
/// narrow at the other: there the SLP from the box and the random picks ended at 1.22 x the hull
/// at n = 8 and 1.46 at n = 4, from the frustum at 1.05 and 1.32 (issue 4). Measured on 84 robot
/// links: the OBB frame found all of the gains, the second frame none, so it is not used; at
/// n = 5..7 the segment frustum moved 2 or 3 links by 0.1 to 2 % either way for 1.14 to 1.23 x the
/// time, so it is not used there.
std::vector<InitialGuess> boxStarts(const FitObjective& objective, int points,
                                    std::span<const Eigen::Matrix3d> frames);

/// The frames of boxStarts, rows the axes: CGAL's optimal oriented bounding box of `targets` (if
/// there are at least 4; fixed seed, so deterministic, and given the targets in canonical order
/// and frame, the same for a body in any orientation up to rounding), and the identity. They
/// do not depend on n, so a fit computes them once for its searches at n and at fewer points
/// (fitter.cpp; at n >= 3 those are three searches): CGAL's OBB search alone takes 0.4 to 0.9 s on
/// baxter's 2562-corner links (fit_bench's obb rows, at load 4 to 6).
std::vector<Eigen::Matrix3d> boxFrames(std::span<const Vec3> targets);

/// The best `options.keep` picks among restarts first_restart .. restarts - 1 (fewer if there are
/// fewer distinct ones), best first. `progress` counts the restarts of that range.
std::vector<InitialGuess> randomInitialGuesses(const FitObjective& objective,
                                               const InitialGuessOptions& options,
                                               const RestartProgress& progress = {});

}  // namespace ssch::fit
