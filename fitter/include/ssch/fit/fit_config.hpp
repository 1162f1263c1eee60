// The optional per-body and per-joint settings of ssch-fit (--config FILE.json or FILE.yaml):
//
//   {"bodies": {"lHand": {"points": 8}, "head": {"points": "auto:0.03"}},
//    "joints": {"torso0": {"sweep": "circ1", "acceleration": 20, "deceleration": 20,
//                          "uncertainty": 0.0, "velocity": 1.5}}}
//
// or the same in YAML (yaml_text.hpp says how YAML's values become JSON's), where anchors and
// merge keys can share settings:
//
//   joints:
//     lArm1: &arm {sweep: circ2, acceleration: 20}
//     lArm2: *arm
//     lArm3: {<<: *arm, sweep: circ1}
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

enum class ConfigSyntax { kJson, kYaml };

/// The syntax of a config file: YAML for the extensions .yaml and .yml (any case), else JSON.
ConfigSyntax configSyntaxOf(const std::filesystem::path& file);

/// Parses a config; `source` names it in errors.
FitConfig parseFitConfig(const std::string& text, const std::string& source,
                         ConfigSyntax syntax = ConfigSyntax::kJson);
/// Reads and parses a config file, in the syntax its extension says. Throws InputError.
FitConfig readFitConfig(const std::filesystem::path& file);

/// Throws InputError if the config names a body or joint that is not in `bodies` / `joints`.
void checkNames(const FitConfig& config, const std::vector<std::string>& bodies,
                const std::vector<std::string>& joints);

}  // namespace ssch::fit
