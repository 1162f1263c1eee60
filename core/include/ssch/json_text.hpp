// Parsing JSON text a user gave (models, fit configs) into nlohmann::json, with the one-line
// errors of the input contract: the file, the line and column, and the problem.
#pragma once

#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

namespace ssch {

/// "line L, column C" of the byte at offset `byte` of `text` (both from 1; columns count bytes).
std::string textPosition(const std::string& text, std::size_t byte);

/// `key` as a JSON pointer token (RFC 6901: "~" is "~0", "/" is "~1").
std::string jsonPointerToken(const std::string& key);

/// Parses `text`. Throws InputError "SOURCE: invalid JSON at line L, column C: PROBLEM" for text
/// that is not JSON, also for a NUL byte (nlohmann's parser takes one for the end of the input
/// and would report "unexpected end of input" there), "SOURCE: invalid JSON: PROBLEM" for what
/// nlohmann refuses after the syntax (a number beyond the double range, such as 1e400), and
/// "SOURCE: /POINTER: duplicate key 'K'" for a key its object has already (nlohmann would keep
/// the last silently; RFC 8259 leaves it to the reader, YAML forbids it).
nlohmann::json parseJsonText(const std::string& text, const std::string& source);

}  // namespace ssch
