// Brent's method for one-dimensional minimisation (R. P. Brent, "Algorithms for Minimization
// without Derivatives", 1973, ch. 5): golden-section steps, replaced by parabolic interpolation
// through the three best points whenever the parabola's minimum falls well inside the bracket
// and the step shrinks fast enough. Used as the SLP line search (paper Sec. V-B).
#pragma once

#include <functional>

namespace ssch::fit {

struct BrentResult {
  double x = 0.0;
  double value = 0.0;
  int evaluations = 0;
};

struct BrentOptions {
  double relative_tolerance = 1e-6;  ///< on x, relative to |x|
  double absolute_tolerance = 1e-9;  ///< on x
  int max_evaluations = 60;
};

/// Minimises f on [a, b] (a < b), starting from the interior point `start`. Returns the best point
/// evaluated. f is evaluated only strictly inside (a, b).
BrentResult brentMinimize(const std::function<double(double)>& f, double a, double b, double start,
                          const BrentOptions& options = {});

}  // namespace ssch::fit
