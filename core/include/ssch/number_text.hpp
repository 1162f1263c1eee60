// Reading one number from text (a command-line value, a CSV cell).
#pragma once

#include <optional>
#include <string>

namespace ssch {

/// The double that all of `text` spells, as strtod reads it in the C locale (leading spaces,
/// decimal and hex forms, "inf" and "nan"), or nullopt if `text` is empty, has anything after the
/// number, or spells a value beyond the double range (1e400). A value below the normal range
/// reads as the nearest subnormal or 0: 1e-310 is a number, though strtod reports ERANGE for it
/// (std::stod threw there).
std::optional<double> parseDouble(const std::string& text);

}  // namespace ssch
