// Joint trajectories for ssch-check: a CSV with header `t,<joint names...>` and optional
// `<joint>.vel` columns (DESIGN.md). Every independent joint of the model must have a position
// column; velocities missing from the file are central finite differences of the positions
// (one-sided at the ends). Everything is validated: one error line names file, line and problem.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "ssch/kinematics.hpp"

namespace ssch {

struct Trajectory {
  std::vector<double> time;                   ///< strictly increasing [s]
  std::vector<std::vector<double>> position;  ///< per sample, one value per independent joint
  std::vector<std::vector<double>> velocity;  ///< per sample, one value per independent joint
  bool velocities_given = false;              ///< all velocities came from .vel columns
};

/// Parses CSV text; `source` names it in errors. Throws InputError.
Trajectory parseTrajectory(const std::string& text, const std::string& source,
                           const Kinematics& kinematics);

Trajectory readTrajectory(const std::filesystem::path& file, const Kinematics& kinematics);

}  // namespace ssch
