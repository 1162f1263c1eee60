#include "ssch/fit/step_lp.hpp"

#include <lpsolve/lp_lib.h>

#include <algorithm>
#include <memory>
#include <mutex>
#include <utility>

namespace ssch::fit {
namespace {

/// lp_solve's abort callback, counted: the LP gives up after kMaxLpPolls polls, over all rounds
/// of the generation. lp_solve's dual simplex can cycle on the degenerate LPs of nearly parallel
/// secant rows: with numeric derivatives, icub l_hand at n = 4 sat in one solve() for over 20
/// minutes. A count, not a timeout, so the outcome does not depend on the machine's speed or load
/// (the fit stays bit-identical); an aborted LP counts as an LP failure (no step; the box
/// shrinks).
constexpr long kMaxLpPolls = 20000;

int __WINAPI abortAfterPolls(lprec*, void* handle) {
  long& polls = *static_cast<long*>(handle);
  return ++polls > kMaxLpPolls ? TRUE : FALSE;
}

/// lp_solve keeps its BLAS state in globals: make_lp() writes the library handle (load_BLAS, and
/// the function pointers the first time) and delete_lp() reads it. The fitting threads make and
/// delete LPs at the same time, so this mutex serialises those two calls; solving stays parallel,
/// and only reads the function pointers, which the first make_lp() set under this mutex.
std::mutex lp_solve_globals;

struct LpDeleter {
  void operator()(lprec* lp) const {
    const std::lock_guard<std::mutex> lock(lp_solve_globals);
    delete_lp(lp);
  }
};

std::unique_ptr<lprec, LpDeleter> makeLp(int columns) {
  const std::lock_guard<std::mutex> lock(lp_solve_globals);
  return std::unique_ptr<lprec, LpDeleter>(make_lp(0, columns));
}

/// The right-hand side of a row, (r - d) / s.
double rowBound(const Linearised& a, double r, double s) {
  return (r - a.distance) / s;
}

/// The left-hand side of a row at y: sum_k g_k . y_{P, index_k} - y_r.
double rowValue(const Linearised& a, const std::vector<double>& y) {
  double value = -y.back();
  for (std::size_t k = 0; k < a.index.size(); ++k) {
    const std::size_t first = 3 * static_cast<std::size_t>(a.index[k]);
    value += a.gradient[k].dot(Vec3(y[first], y[first + 1], y[first + 2]));
  }
  return value;
}

}  // namespace

std::optional<std::vector<double>> solveStepLp(const VolumeGradient& cost,
                                               std::span<const Linearised> constraints, double r,
                                               double s, const StepLpOptions& options) {
  const int n = static_cast<int>(cost.points.size());
  const int columns = 3 * n + 1;  // lp_solve columns are 1-based; column 3n+1 is y_r
  const std::unique_ptr<lprec, LpDeleter> lp = makeLp(columns);
  if (!lp) return std::nullopt;
  set_verbose(lp.get(), NEUTRAL);
  set_minim(lp.get());

  std::vector<double> c(columns + 1, 0.0);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) c[1 + 3 * i + k] = cost.points[i][k];
  }
  c[columns] = cost.radius;
  double largest = 0.0;
  for (double v : c) {
    if (!std::isfinite(v)) return std::nullopt;
    largest = std::max(largest, std::abs(v));
  }
  if (!(largest > 0.0)) return std::nullopt;
  for (double& v : c) v /= largest;
  set_obj_fn(lp.get(), c.data());

  for (int col = 1; col < columns; ++col) set_bounds(lp.get(), col, -1.0, 1.0);
  set_bounds(lp.get(), columns, std::max(-r / s, -kRadiusReach), kRadiusReach);

  std::vector<double> row;
  std::vector<int> column;
  auto addRow = [&](const Linearised& a) {
    row.clear();
    column.clear();
    for (std::size_t k = 0; k < a.index.size(); ++k) {
      for (int axis = 0; axis < 3; ++axis) {
        row.push_back(a.gradient[k][axis]);
        column.push_back(1 + 3 * static_cast<int>(a.index[k]) + axis);
      }
    }
    row.push_back(-1.0);
    column.push_back(columns);
    return add_constraintex(lp.get(), static_cast<int>(row.size()), row.data(), column.data(), LE,
                            rowBound(a, r, s)) != 0;
  };

  // The first working set: every row, or the working_rows of least slack. Ties by index, so the
  // set (and the fit) is deterministic.
  std::vector<std::uint32_t> outside(constraints.size());  // rows not in the LP
  for (std::size_t j = 0; j < outside.size(); ++j) outside[j] = static_cast<std::uint32_t>(j);
  const std::size_t first = std::min(options.working_rows, outside.size());
  if (first < outside.size()) {
    std::nth_element(outside.begin(), outside.begin() + first, outside.end(),
                     [&](std::uint32_t a, std::uint32_t b) {
                       const double da = constraints[a].distance;
                       const double db = constraints[b].distance;
                       return da != db ? da > db : a < b;
                     });
    std::sort(outside.begin(), outside.begin() + first);
  }
  set_add_rowmode(lp.get(), TRUE);
  for (std::size_t k = 0; k < first; ++k) {
    if (!addRow(constraints[outside[k]])) return std::nullopt;
  }
  set_add_rowmode(lp.get(), FALSE);
  outside.erase(outside.begin(), outside.begin() + first);

  long polls = 0;
  put_abortfunc(lp.get(), abortAfterPolls, &polls);
  std::vector<double> y(columns);
  std::vector<std::pair<double, std::uint32_t>> violated;  // (-excess, row): most violated first
  std::vector<bool> in_lp(constraints.size(), false);      // the rows the rounds added
  for (;;) {
    const int status = solve(lp.get());
    if (status != OPTIMAL && status != SUBOPTIMAL) return std::nullopt;
    if (!get_variables(lp.get(), y.data())) return std::nullopt;
    for (double v : y) {
      if (!std::isfinite(v)) return std::nullopt;
    }

    violated.clear();
    for (std::uint32_t j : outside) {
      const double excess = rowValue(constraints[j], y) - rowBound(constraints[j], r, s);
      if (excess > kRowTolerance) violated.emplace_back(-excess, j);
    }
    if (violated.empty()) return y;
    const std::size_t added =
        std::min(violated.size(), std::max<std::size_t>(options.rows_per_round, 1));
    std::partial_sort(violated.begin(), violated.begin() + added, violated.end());
    for (std::size_t k = 0; k < added; ++k) {
      if (!addRow(constraints[violated[k].second])) return std::nullopt;
      in_lp[violated[k].second] = true;
    }
    std::erase_if(outside, [&](std::uint32_t j) { return in_lp[j]; });
  }
}

}  // namespace ssch::fit
