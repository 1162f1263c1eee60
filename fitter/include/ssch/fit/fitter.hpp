// Fitting one body, end to end (paper Sec. V-B; DESIGN.md, "ssch-fit"):
//   hull vertices (hull_points.hpp) -> their canonical frame (canonical_frame.hpp) -> random
//   initial guesses (initial_guess.hpp) -> SLP (slp_optimizer.hpp) -> back to the body's frame
//   -> exact validation of every vertex, raising r if needed (validation.hpp).
// The search runs in the canonical frame so that its result does not depend on the orientation
// of the mesh (issue 4): a body and a rotated or mirrored copy of it fit to the same volume.
// The paper runs the SLP from the single best random initial guess; here it runs from the
// `slp_starts` best distinct random guesses, from the kContractedStarts best of the same picks
// moved toward the centroid, from a greedy one and from bounding-box ones (initial_guess.hpp)
// and from the best fit at fewer points (for n = 2 the fit at n = 1, the sphere, with its point
// doubled; for n >= 3 the fit at n = 2, the capsule, with the other points on its segment), in
// parallel, and keeps the smallest result (ties: the earlier start), because the problem has
// local minima (slp_starts = 1 without greedy_start, contracted_starts, capsule_start and
// box_starts is the paper's method). The fewer-points start makes
// fit(n >= 3) <= fit(2) <= fit(1) by construction (the optimizers only descend); the tests
// compare fit(2) with an independently computed optimal capsule and fit(1) with CGAL's minimum
// sphere. The best result is then refined by `refine_rounds` rounds of iterated local search
// (refinement.hpp: relocating the least useful point, seeded perturbations), which accepts only
// smaller volumes, so the fit is never larger than without it; the fewer-points starts are the
// unrefined fits there, so the search before the refinement is the same with or without it.
// The inputs are a body's vertices in its frame, wherever they came from (a mesh file now, a
// URDF link's collision geometry later); assembling bodies into a model is separate.
#pragma once

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "ssch/fit/hull_points.hpp"
#include "ssch/fit/nlopt_optimizer.hpp"
#include "ssch/fit/slp_optimizer.hpp"
#include "ssch/model.hpp"

namespace ssch::fit {

inline constexpr int kMaxPoints = 16;

/// The search runs in blocks of this many restarts: the local optimizations from each block's
/// `slp_starts` best random picks and kContractedStarts best contracted ones (and from the starts
/// every block shares: greedy, fewer points, boxes) give that block's best, each block's best is
/// refined, and the fit is the smallest. A block's result does not depend on the total number of
/// restarts, so a fit with more restarts is never larger than one with a multiple of kRestartBlock
/// fewer (fitter.cpp). Keeping only the `slp_starts` best picks of all restarts is not monotone:
/// measured on icub `l_foot` at n = 8, 1000 restarts gave 1.171 x hull and 2000 gave 1.325 (the
/// pick that led to 1.171 was no longer among the best 4). At most kRestartBlock restarts are one
/// block: the search as before.
inline constexpr int kRestartBlock = 1000;
/// --points auto tries n = 1..kAutoMaxPoints.
inline constexpr int kAutoMaxPoints = 8;

/// The local optimizer run from every start: the paper's SLP, or NLopt for comparison.
enum class Optimizer { kSlp, kNloptSlsqp, kNloptMma, kNloptCobyla };

/// "slp", "nlopt-slsqp", "nlopt-mma", "nlopt-cobyla".
std::string optimizerName(Optimizer optimizer);
/// The inverse of optimizerName; throws std::invalid_argument for another name.
Optimizer parseOptimizer(const std::string& name);

struct FitOptions {
  int points = 4;  ///< n, 1..kMaxPoints; ignored with points_auto
  /// --points auto[:TOL]: the smallest n in 1..kAutoMaxPoints whose volume is within
  /// points_tolerance (relative) of the volume at n + 1 (kAutoMaxPoints if none is).
  bool points_auto = false;
  double points_tolerance = 0.05;
  int restarts = 1000;
  std::uint64_t seed = 1;
  int slp_starts = 4;        ///< SLP runs from this many of the best random initial guesses
  bool greedy_start = true;  ///< and from the greedy one (initial_guess.hpp)
  /// and, for n >= 2, from the best fit at fewer points: the sphere for n = 2, the capsule for
  /// n >= 3 (fitter.cpp)
  bool capsule_start = true;
  bool box_starts = true;  ///< and from the bounding-box starts (initial_guess.hpp)
  /// and from the kContractedStarts best contracted picks of each block (initial_guess.hpp)
  bool contracted_starts = true;
  /// then refines the best result by this many rounds of iterated local search
  /// (refinement.hpp); 0: no refinement
  int refine_rounds = 2;
  int threads = 0;  ///< 0: all hardware threads
  Optimizer optimizer = Optimizer::kSlp;
  VolumeMode volume = VolumeMode::kExact;  ///< what the optimizer minimises (fit_objective.hpp)
  SlpOptions slp;
  NloptOptions nlopt;  ///< its algorithm is set from `optimizer`
};

struct FitStats {
  std::string source;        ///< the input file; the model shows bytes that are not UTF-8 as U+FFFD
  std::size_t vertices = 0;  ///< distinct vertices (all validated)
  std::size_t hull_vertices = 0;  ///< extreme points, the p*_j of eq. 33
  int dimension = 0;
  int points = 0;                    ///< n used: min(requested n, hull vertices)
  bool points_auto = false;          ///< n was chosen by --points auto
  double points_tolerance = 0.0;     ///< its TOL
  std::vector<double> auto_volumes;  ///< its volumes at n = 1, 2, ... (the ones it fitted)
  double radius = 0.0;
  double volume = 0.0;
  double hull_volume = 0.0;
  std::optional<double> volume_ratio;  ///< volume / hull_volume; none for a flat body
  double initial_volume = 0.0;         ///< of the best random guess
  std::size_t violations = 0;          ///< vertices the exact validation found outside
  double max_excess = 0.0;             ///< by how much r was raised (validation.hpp)
  /// and by how much more after that: BodyPoints::rounding
  double input_rounding = 0.0;
  int restarts = 0;  ///< 0 when the hull has at most n vertices
  std::uint64_t seed = 0;
  std::string optimizer = "slp";      ///< optimizerName
  std::string volume_mode = "exact";  ///< what it minimised: "exact" or "support-grid"
  int slp_starts = 0;                 ///< local optimizer runs made
  /// The start that won: "random K" (restart K), "greedy", "sphere" (n = 2) or "capsule"
  /// (n >= 3) (the fewer-points start), "box obb" or "box pca".
  std::string best_start;
  int refine_rounds = 0;   ///< FitOptions::refine_rounds (0 when there was no search)
  int refined = 0;         ///< refinement candidates that lowered the volume (refinement.hpp)
  int slp_iterations = 0;  ///< of the run that won
  bool slp_converged = true;
  double seconds = 0.0;
};

struct FittedBody {
  Ssch shape;
  FitStats stats;
};

/// Progress of the body in [0, 1]; called from the fitting threads, never concurrently.
using FitProgress = std::function<void(double fraction)>;

/// The thread count that FitOptions::threads (or fitBodies' `threads`) stands for: itself if > 0,
/// else all hardware threads (at least 1).
int resolvedThreads(int threads);

/// Sets options.points, or points_auto and points_tolerance, from "N", "auto" or "auto:TOL"
/// (TOL a fraction in [0, 1], e.g. 0.05). Throws std::invalid_argument with a one-line message.
void applyPointsSpec(const std::string& spec, FitOptions& options);

/// Fits one body (at options.points, or as options.points_auto chooses). With at most n hull
/// vertices the SSCH is the hull itself (r from eq. 34, 0 up to rounding), without restarts or SLP.
/// The result is validated exactly: it contains every vertex of `body`; then its radius grows by
/// body.rounding, so that it contains every point within that distance of a vertex (the file's
/// own numbers, which the reader rounded). Bit-identical for any `options.threads`.
FittedBody fitBody(const BodyPoints& body, const std::string& source, const FitOptions& options,
                   const FitProgress& progress = {});

/// The body's "fit" block of the JSON model.
nlohmann::json fitJson(const FitStats& stats);

/// `wanted`, or `wanted_2`, `wanted_3`, ... whichever is not in `used` yet; adds it to `used`.
std::string uniqueName(const std::string& wanted, std::set<std::string>& used);

/// `raw` if it is well-formed UTF-8 (as JSON and the model need); otherwise `raw` with each bad
/// byte replaced by U+FFFD, and a warning naming `context` appended to `warnings`. Names from
/// meshes (OBJ objects, COLLADA nodes) and from file names are whatever bytes an exporter wrote.
std::string utf8Name(const std::string& raw, const std::string& context,
                     std::vector<std::string>& warnings);

struct NamedBody {
  std::string name;
  FittedBody body;
};

/// A model of fixed bodies: one root frame "world", every body on it, no joints.
Model fixedBodiesModel(const std::string& name, const std::vector<NamedBody>& bodies);

}  // namespace ssch::fit
