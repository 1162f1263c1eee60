#include "ssch/json_text.hpp"

#include "ssch/ssch.hpp"

namespace ssch {

std::string textPosition(const std::string& text, std::size_t byte) {
  std::size_t line = 1;
  std::size_t column = 1;
  for (std::size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

nlohmann::json parseJsonText(const std::string& text, const std::string& source) {
  if (const std::size_t nul = text.find('\0'); nul != std::string::npos) {
    throw InputError(source + ": invalid JSON at " + textPosition(text, nul) + ": a NUL byte");
  }
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // "[json.exception.parse_error.101] parse error at line L, column C: <problem>"; the problem
    // may quote the input read so far ("last read: '...'"), which can hold ": " itself. e.byte
    // counts from 1 and is one past the offending byte.
    const std::string what = e.what();
    const auto colon = what.find(": ");
    throw InputError(source + ": invalid JSON at " +
                     textPosition(text, e.byte == 0 ? 0 : e.byte - 1) + ": " +
                     (colon == std::string::npos ? what : what.substr(colon + 2)));
  } catch (const nlohmann::json::exception& e) {  // out_of_range.406: a number beyond double's
    const std::string what = e.what();
    const auto bracket = what.find("] ");
    throw InputError(source + ": invalid JSON: " +
                     (bracket == std::string::npos ? what : what.substr(bracket + 2)));
  }
}

}  // namespace ssch
