#include "ssch/fit/line_search.hpp"

#include <cmath>

namespace ssch::fit {

BrentResult brentMinimize(const std::function<double(double)>& f, double a, double b, double start,
                          const BrentOptions& options) {
  constexpr double kGolden = 0.3819660112501051;  // (3 - sqrt 5) / 2
  // x: best point so far; w: second best; v: the previous w. d: last step, e: the one before.
  double x = start;
  double w = start;
  double v = start;
  double fx = f(x);
  double fw = fx;
  double fv = fx;
  int evaluations = 1;
  double d = 0.0;
  double e = 0.0;
  while (evaluations < options.max_evaluations) {
    const double middle = 0.5 * (a + b);
    const double tol = options.relative_tolerance * std::abs(x) + options.absolute_tolerance;
    const double tol2 = 2.0 * tol;
    if (std::abs(x - middle) <= tol2 - 0.5 * (b - a)) break;  // bracket small enough around x

    bool golden = true;
    if (std::abs(e) > tol) {
      // Parabola through (x, fx), (w, fw), (v, fv); its vertex is x + p / q.
      const double r = (x - w) * (fx - fv);
      double q = (x - v) * (fx - fw);
      double p = (x - v) * q - (x - w) * r;
      q = 2.0 * (q - r);
      if (q > 0.0) {
        p = -p;
      } else {
        q = -q;
      }
      // Accept it if it lies inside the bracket and the step is less than half the step before
      // last (so the steps shrink at least geometrically).
      if (std::abs(p) < std::abs(0.5 * q * e) && p > q * (a - x) && p < q * (b - x)) {
        e = d;
        d = p / q;
        const double u = x + d;
        if (u - a < tol2 || b - u < tol2) d = x < middle ? tol : -tol;
        golden = false;
      }
    }
    if (golden) {
      e = x < middle ? b - x : a - x;  // into the larger part of the bracket
      d = kGolden * e;
    }
    const double u = x + (std::abs(d) >= tol ? d : (d > 0.0 ? tol : -tol));
    const double fu = f(u);
    ++evaluations;
    if (fu <= fx) {
      (u < x ? b : a) = x;
      v = w;
      fv = fw;
      w = x;
      fw = fx;
      x = u;
      fx = fu;
    } else {
      (u < x ? a : b) = u;
      if (fu <= fw || w == x) {
        v = w;
        fv = fw;
        w = u;
        fw = fu;
      } else if (fu <= fv || v == x || v == w) {
        v = u;
        fv = fu;
      }
    }
  }
  return {x, fx, evaluations};
}

}  // namespace ssch::fit
