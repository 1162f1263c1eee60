// An independent UTF-8 validity oracle for tests: decodes by bit arithmetic (leading ones give
// the length, each continuation byte adds six bits) and then applies RFC 3629's rules to the code
// point (shortest form, no surrogates, at most U+10FFFF). The code under test (ssch/utf8.hpp)
// works from byte ranges instead.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace ssch::oracle {

/// The length of the well-formed sequence at text[at], or 0.
inline std::size_t decodedLength(std::string_view text, std::size_t at) {
  const auto lead = static_cast<unsigned char>(text[at]);
  std::size_t length = 0;
  while (length < 8 && (lead & (0x80u >> length))) ++length;
  if (length == 0) return 1;                // 0xxxxxxx: ASCII
  if (length == 1 || length > 4) return 0;  // 10xxxxxx alone, or 5- to 8-byte forms
  std::uint32_t code = lead & (0x7Fu >> length);
  for (std::size_t k = 1; k < length; ++k) {
    if (at + k >= text.size()) return 0;
    const auto next = static_cast<unsigned char>(text[at + k]);
    if ((next & 0xC0u) != 0x80u) return 0;
    code = (code << 6) | (next & 0x3Fu);
  }
  const std::uint32_t shortest[5] = {0, 0, 0x80, 0x800, 0x10000};
  if (code < shortest[length] || code > 0x10FFFF) return 0;
  if (code >= 0xD800 && code <= 0xDFFF) return 0;
  return length;
}

/// True when every byte of `text` is part of a well-formed sequence.
inline bool wellFormed(std::string_view text) {
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t length = decodedLength(text, i);
    if (length == 0) return false;
    i += length;
  }
  return true;
}

}  // namespace ssch::oracle
