#include "oracle/exact_linear_program.hpp"

#include <CGAL/Gmpzf.h>
#include <CGAL/QP_functions.h>
#include <CGAL/QP_models.h>

#include <stdexcept>

namespace ssch::oracle {

std::optional<double> exactMinimum(const LinearProgram& program) {
  const std::size_t columns = program.cost.size();
  if (program.bounds.size() != program.rows.size() || program.lower.size() != columns ||
      program.upper.size() != columns) {
    throw std::invalid_argument("ssch::oracle::exactMinimum: sizes disagree");
  }
  CGAL::Quadratic_program<double> lp(CGAL::SMALLER, true, 0.0, true, 0.0);
  for (std::size_t j = 0; j < columns; ++j) {
    const int col = static_cast<int>(j);
    lp.set_c(col, program.cost[j]);
    lp.set_l(col, true, program.lower[j]);
    lp.set_u(col, true, program.upper[j]);
  }
  for (std::size_t i = 0; i < program.rows.size(); ++i) {
    if (program.rows[i].size() != columns) {
      throw std::invalid_argument("ssch::oracle::exactMinimum: a row of the wrong size");
    }
    const int row = static_cast<int>(i);
    for (std::size_t j = 0; j < columns; ++j) {
      if (program.rows[i][j] != 0.0) lp.set_a(static_cast<int>(j), row, program.rows[i][j]);
    }
    lp.set_b(row, program.bounds[i]);
  }
  CGAL::Quadratic_program_options options;
  options.set_pricing_strategy(CGAL::QP_BLAND);
  const CGAL::Quadratic_program_solution<CGAL::Gmpzf> solution =
      CGAL::solve_linear_program(lp, CGAL::Gmpzf(), options);
  if (!solution.is_optimal()) return std::nullopt;
  return CGAL::to_double(solution.objective_value());
}

}  // namespace ssch::oracle
