// The optional per-body and per-joint settings of ssch-fit (--config FILE.json):
//
//   {"bodies": {"lHand": {"points": 8}, "head": {"points": "auto:0.03"}},
//    "joints": {"torso0": {"sweep": "circ1", "acceleration": 20, "deceleration": 20,
//                          "uncertainty": 0.0, "velocity": 1.5}}}
//
// `points` overrides --points for that body (N, "auto" or "auto:TOL", as --points); the joint
// fields override what the URDF and the command line give (velocity only matters for a joint whose
// URDF has no velocity limit). Names must exist in the model (checked with checkNames once the
// bodies are known), unknown fields are refused too: a typo must not silently leave a setting out.
// Errors are one line: "FILE: /json/pointer: problem".
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "ssch/model.hpp"

namespace ssch::fit {

struct JointSettings {
  std::optional<SweepOperator> sweep;
  std::optional<double> acceleration;
  std::optional<double> deceleration;
  std::optional<double> uncertainty;
  std::optional<double> velocity;
};

struct FitConfig {
  std::string source;  ///< the file, for messages
  /// body -> its --points spec ("8", "auto", "auto:0.03"), checked when parsed (applyPointsSpec)
  std::map<std::string, std::string> points;
  std::map<std::string, JointSettings> joints;
};

/// Parses a config; `source` names it in errors.
FitConfig parseFitConfig(const std::string& text, const std::string& source);
/// Reads and parses a config file. Throws InputError.
FitConfig readFitConfig(const std::filesystem::path& file);

/// Throws InputError if the config names a body or joint that is not in `bodies` / `joints`.
void checkNames(const FitConfig& config, const std::vector<std::string>& bodies,
                const std::vector<std::string>& joints);

}  // namespace ssch::fit
