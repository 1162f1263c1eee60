// Parsing JSON text a user gave (models, fit configs) into nlohmann::json, with the one-line
// errors of the input contract: the file, the line and column, and the problem.
#pragma once

#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

namespace ssch {

/// "line L, column C" of the byte at offset `byte` of `text` (both from 1; columns count bytes).
std::string textPosition(const std::string& text, std::size_t byte);

/// Parses `text`. Throws InputError "SOURCE: invalid JSON at line L, column C: PROBLEM" for text
/// that is not JSON, also for a NUL byte (nlohmann's parser takes one for the end of the input
/// and would report "unexpected end of input" there), and "SOURCE: invalid JSON: PROBLEM" for
/// what nlohmann refuses after the syntax (a number beyond the double range, such as 1e400).
nlohmann::json parseJsonText(const std::string& text, const std::string& source);

}  // namespace ssch
