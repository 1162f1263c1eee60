// What fitting a body is expected to cost, for weighing a progress bar: a fit of many bodies (a
// URDF) or of many n (--points auto) gives each part its share of the bar by its expected time,
// not an equal share. Baxter's URDF at n = 4 is the case that needs it: its first 6 of 37 links
// (5 with 2,562 hull corners) take half the time, so with equal shares the bar stood at 15 to
// 18 % at half time and its ETA was 4 to 5 x the time left (measured, README).
#pragma once

#include <cstddef>
#include <vector>

#include "ssch/fit/fitter.hpp"

namespace ssch::fit {

/// The expected CPU seconds of fitBody at `n` fixed points on a body with `hull_vertices` hull
/// corners h, at the default options (1000 restarts, one thread, the benchmark machine of
/// docs/fit-benchmark.md): 0.0012 s x (n h^0.7 + n^3). The first term is the random picks, whose
/// eq. 34 scans grow with n and, thanks to their early stops, less than linearly with h; the
/// second the local optimizations, which hardly grow with h (the SLP measures only the targets
/// near r) but steeply with n. Fitted to the 84 robot links of that benchmark at n = 1..8: a
/// body may take 1.4 x its estimate either way (log residual sd 0.31). Only the ratios between
/// bodies and between n are meant to be used. A hull of at most n corners needs no search, only
/// the validation, which the law neglects: it gets a small floor, so that a bar still advances.
double expectedFitSeconds(std::size_t hull_vertices, int n);

/// The same for a fit with `options`: with points_auto, the sum over n = 1..kAutoMaxPoints (an
/// upper bound: the search may stop at a smaller n); otherwise at options.points.
double expectedFitSeconds(std::size_t hull_vertices, const FitOptions& options);

/// One progress bar over parts done one after another, each given the share of the bar its
/// expected seconds are of their sum.
class ProgressShares {
 public:
  /// `expected_seconds`: one entry per part, in the order they run; each > 0.
  explicit ProgressShares(const std::vector<double>& expected_seconds);

  /// The fraction of the whole bar when part `part` is `fraction` (0..1) done.
  double at(std::size_t part, double fraction) const;

 private:
  std::vector<double> before_;  ///< [i]: the expected seconds of parts 0..i-1; back(): the sum
};

}  // namespace ssch::fit
