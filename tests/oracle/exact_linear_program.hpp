// Independent oracle for tests: the exact optimum of a small linear program, solved by CGAL's LP
// solver in exact arithmetic. Nothing here uses lp_solve or ssch's own code.
#pragma once

#include <optional>
#include <vector>

namespace ssch::oracle {

/// A linear program over doubles: minimise cost . x subject to rows[i] . x <= bounds[i] and
/// lower <= x <= upper. Every row has cost.size() entries (dense).
struct LinearProgram {
  std::vector<double> cost;
  std::vector<std::vector<double>> rows;
  std::vector<double> bounds;
  std::vector<double> lower;
  std::vector<double> upper;
};

/// The minimum of `program` computed exactly for its double data (CGAL::solve_linear_program over
/// CGAL::Gmpzf, Bland pricing so it cannot cycle), rounded to the nearest double; nullopt if the
/// program is infeasible or unbounded. Throws std::invalid_argument if the sizes disagree.
std::optional<double> exactMinimum(const LinearProgram& program);

}  // namespace ssch::oracle
