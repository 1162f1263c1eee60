// Parsing YAML text a user gave (fit configs) into the nlohmann::json value the same text would
// be as JSON, so that one schema check serves both syntaxes (fit_config.hpp).
//
// What the value is:
// - Plain scalars resolve as in YAML 1.2's core schema: null, ~ and the empty scalar are null;
//   true / false (also True, TRUE, ...) booleans; [-+]?[0-9]+, 0o.. and 0x.. integers (decimal
//   ones beyond 64 bits are the nearest double, as nlohmann reads JSON); decimal and exponent
//   forms, .inf and .nan floats.
//   Anything else, and every quoted scalar, is a string.
// - Anchors and aliases work; an alias is a copy of what its anchor names. Merge keys (`<<: *a`
//   or `<<: [*a, *b]`, YAML 1.1, used for shared defaults) copy the keys the mapping does not set
//   itself, the first merged mapping winning.
//
// What is refused, with the file, the line and column, and the problem in one line (InputError):
// - text that is not YAML (yaml-cpp's parser, which also takes no implicit key longer than 1024
//   characters, as YAML says), nesting deeper than the parser's limit (499 levels);
// - a NUL byte, or bytes that are not UTF-8 (YAML's other encodings are refused with them);
//   escapes that are no character (yaml-cpp refuses \ud800, and with it the surrogate pairs
//   that JSON allows, \ud83d\ude00; YAML writes \U0001F600), and the escapes \N and \_,
//   which yaml-cpp 0.7 decodes to bytes that are not UTF-8;
// - a duplicate key (YAML requires unique keys; a second `joint: {...}` would silently replace
//   the first), a key that is not a scalar, an empty or null key, an alias as a key;
// - a float beyond the double range (JSON's 1e400 is refused too), an octal or hex integer beyond
//   64 bits;
// - a second document, an explicit tag other than !!str, !!map and !!seq;
// - aliases that expand the document past twice its length in values: a "billion laughs" file
//   of a few hundred bytes would otherwise expand to gigabytes.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace ssch::fit {

/// Parses `text`, one YAML document; `source` names it in errors. An empty document is null.
nlohmann::json parseYamlText(const std::string& text, const std::string& source);

}  // namespace ssch::fit
