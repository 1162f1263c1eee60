// A fit config's settings as one comparable text, for tests that read one config two ways.
// Numbers are printed with 17 significant digits, so that any two doubles that differ print apart.
#pragma once

#include <cstdio>
#include <optional>
#include <string>

#include "ssch/fit/fit_config.hpp"

namespace ssch::test {

inline std::string settingsText(const fit::FitConfig& config) {
  auto number = [](const std::optional<double>& x) {
    if (!x) return std::string("-");
    char text[32];
    std::snprintf(text, sizeof text, "%.17g", *x);
    return std::string(text);
  };
  std::string out;
  for (const auto& [body, points] : config.points) out += body + " points " + points + "\n";
  for (const auto& [joint, s] : config.joints) {
    out += joint + " " + (s.sweep ? toString(*s.sweep) : "-") + " " + number(s.acceleration) + " " +
           number(s.deceleration) + " " + number(s.uncertainty) + " " + number(s.velocity) + "\n";
  }
  return out;
}

}  // namespace ssch::test
