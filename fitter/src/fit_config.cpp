#include "ssch/fit/fit_config.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "ssch/file_extension.hpp"
#include "ssch/fit/fitter.hpp"
#include "ssch/fit/yaml_text.hpp"
#include "ssch/input_file.hpp"
#include "ssch/json_text.hpp"

namespace ssch::fit {
namespace {

using Json = nlohmann::json;

[[noreturn]] void fail(const std::string& source, const std::string& path,
                       const std::string& what) {
  throw InputError(source + ": " + (path.empty() ? std::string("/") : path) + ": " + what);
}

const Json& object(const Json& value, const std::string& source, const std::string& path,
                   std::initializer_list<const char*> allowed) {
  if (!value.is_object()) fail(source, path, "expected an object");
  if (allowed.size() == 0) return value;
  for (const auto& [key, member] : value.items()) {
    // (an init-capture: clang 14, the fuzz build's compiler, cannot capture a structured binding)
    if (std::find_if(allowed.begin(), allowed.end(),
                     [&key = key](const char* a) { return key == a; }) == allowed.end()) {
      fail(source, path + "/" + jsonPointerToken(key), "unknown field");
    }
  }
  return value;
}

double finiteNumber(const Json& value, const std::string& source, const std::string& path,
                    bool positive) {
  if (!value.is_number()) fail(source, path, "expected a number");
  const double x = value.get<double>();
  if (!std::isfinite(x) || (positive ? x <= 0.0 : x < 0.0)) {
    fail(source, path, positive ? "expected a positive number" : "expected a number >= 0");
  }
  return x;
}

}  // namespace

ConfigSyntax configSyntaxOf(const std::filesystem::path& file) {
  const std::string extension = lowerExtension(file);
  return extension == ".yaml" || extension == ".yml" ? ConfigSyntax::kYaml : ConfigSyntax::kJson;
}

FitConfig parseFitConfig(const std::string& text, const std::string& source, ConfigSyntax syntax) {
  const Json root =
      syntax == ConfigSyntax::kYaml ? parseYamlText(text, source) : parseJsonText(text, source);
  FitConfig config;
  config.source = source;
  object(root, source, "", {"bodies", "joints"});
  if (const auto bodies = root.find("bodies"); bodies != root.end()) {
    object(*bodies, source, "/bodies", {});
    for (const auto& [name, entry] : bodies->items()) {
      const std::string path = "/bodies/" + jsonPointerToken(name);
      object(entry, source, path, {"points"});
      if (const auto points = entry.find("points"); points != entry.end()) {
        const std::string expected = "expected an integer in 1.." + std::to_string(kMaxPoints) +
                                     ", \"auto\" or \"auto:TOL\"";
        std::string spec;
        if (points->is_number_integer()) {
          spec = points->dump();  // as written: get<long long> made 2^64 - 1 "-1"
        } else if (points->is_string()) {
          spec = points->get<std::string>();
          if (spec.rfind("auto", 0) != 0) fail(source, path + "/points", expected);
        } else {
          fail(source, path + "/points", expected);
        }
        try {
          FitOptions check;
          applyPointsSpec(spec, check);
        } catch (const std::invalid_argument&) {
          fail(source, path + "/points", expected + ", got '" + spec + "'");
        }
        config.points[name] = spec;
      }
    }
  }
  if (const auto joints = root.find("joints"); joints != root.end()) {
    object(*joints, source, "/joints", {});
    for (const auto& [name, entry] : joints->items()) {
      const std::string path = "/joints/" + jsonPointerToken(name);
      object(entry, source, path,
             {"sweep", "acceleration", "deceleration", "uncertainty", "velocity"});
      JointSettings settings;
      if (const auto sweep = entry.find("sweep"); sweep != entry.end()) {
        if (!sweep->is_string()) fail(source, path + "/sweep", "expected a string");
        settings.sweep = parseSweepOperator(sweep->get<std::string>());
        if (!settings.sweep) {
          fail(source, path + "/sweep",
               "expected circ1, circ2, circS:N, trans1 or trans2, got '" +
                   sweep->get<std::string>() + "'");
        }
      }
      auto number = [&, &entry = entry](const char* key, std::optional<double>& out,
                                        bool positive) {
        if (const auto it = entry.find(key); it != entry.end()) {
          out = finiteNumber(*it, source, path + "/" + key, positive);
        }
      };
      number("acceleration", settings.acceleration, true);
      number("deceleration", settings.deceleration, true);
      number("uncertainty", settings.uncertainty, false);
      number("velocity", settings.velocity, true);
      config.joints[name] = settings;
    }
  }
  return config;
}

FitConfig readFitConfig(const std::filesystem::path& file) {
  constexpr std::uint64_t kMaxConfigBytes = std::uint64_t{256} << 20;
  return parseFitConfig(readInputFile(file, kMaxConfigBytes), file.string(), configSyntaxOf(file));
}

void checkNames(const FitConfig& config, const std::vector<std::string>& bodies,
                const std::vector<std::string>& joints) {
  auto known = [](const std::vector<std::string>& names, const std::string& name) {
    return std::find(names.begin(), names.end(), name) != names.end();
  };
  for (const auto& [name, points] : config.points) {
    if (!known(bodies, name)) {
      fail(config.source, "/bodies/" + jsonPointerToken(name),
           "no body '" + name + "' in the model");
    }
  }
  for (const auto& [name, settings] : config.joints) {
    if (!known(joints, name)) {
      fail(config.source, "/joints/" + jsonPointerToken(name),
           "no joint '" + name + "' in the model");
    }
  }
}

}  // namespace ssch::fit
