#include "ssch/number_text.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace ssch {

std::optional<double> parseDouble(const std::string& text) {
  errno = 0;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || end != text.c_str() + text.size()) return std::nullopt;
  // ERANGE with a finite result is an underflow: the subnormal or 0 nearest the value.
  if (errno == ERANGE && std::isinf(value)) return std::nullopt;
  return value;
}

}  // namespace ssch
