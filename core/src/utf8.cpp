#include "ssch/utf8.hpp"

#include <algorithm>

namespace ssch {

std::size_t utf8SequenceLength(std::string_view text, std::size_t at) {
  const auto byte = [&](std::size_t k) {
    return at + k < text.size() ? static_cast<unsigned char>(text[at + k]) : 0u;
  };
  const unsigned lead = byte(0);
  if (lead < 0x80) return 1;
  std::size_t length = 0;
  // The allowed range of the second byte; the lead bytes E0, ED, F0 and F4 narrow it to exclude
  // overlong forms (E0, F0), surrogates (ED) and code points above U+10FFFF (F4).
  unsigned low = 0x80, high = 0xBF;
  if (lead >= 0xC2 && lead <= 0xDF) {
    length = 2;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    length = 3;
    if (lead == 0xE0) low = 0xA0;
    if (lead == 0xED) high = 0x9F;
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    length = 4;
    if (lead == 0xF0) low = 0x90;
    if (lead == 0xF4) high = 0x8F;
  } else {
    return 0;  // a continuation byte, or C0, C1, F5..FF, which never start a sequence
  }
  for (std::size_t k = 1; k < length; ++k) {
    const unsigned next = byte(k);
    if (next < (k == 1 ? low : 0x80) || next > (k == 1 ? high : 0xBF)) return 0;
  }
  return length;
}

std::size_t firstInvalidUtf8(std::string_view text) {
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t length = utf8SequenceLength(text, i);
    if (length == 0) return i;
    i += length;
  }
  return std::string_view::npos;
}

std::string replaceInvalidUtf8(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t length = utf8SequenceLength(text, i);
    if (length == 0) {
      out += "\xEF\xBF\xBD";  // U+FFFD
      ++i;
    } else {
      out.append(text.substr(i, length));
      i += length;
    }
  }
  return out;
}

std::string excerpt(std::string_view text, std::size_t max_bytes) {
  if (text.size() <= max_bytes) return std::string(text);
  std::size_t cut = max_bytes;
  // Back to the start of a character (a continuation byte is 10xxxxxx; a character has at most
  // three), so that a cut never leaves half of one.
  for (int back = 0; back < 3 && cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80;
       ++back) {
    --cut;
  }
  return std::string(text.substr(0, cut)) + "... (" + std::to_string(text.size()) + " bytes)";
}

std::size_t characterCount(std::string_view text) {
  std::size_t count = 0;
  for (std::size_t i = 0; i < text.size(); ++count)
    i += std::max<std::size_t>(1, utf8SequenceLength(text, i));
  return count;
}

std::string tableCell(std::string_view text, std::size_t width, std::size_t max_characters) {
  const std::string valid = replaceInvalidUtf8(text);
  const bool cut = characterCount(valid) > max_characters;
  const std::size_t kept = cut ? (max_characters > 3 ? max_characters - 3 : 0) : max_characters;
  std::string out;
  std::size_t characters = 0;
  for (std::size_t i = 0; i < valid.size() && characters < kept; ++characters) {
    const std::size_t length = utf8SequenceLength(valid, i);
    const unsigned lead = static_cast<unsigned char>(valid[i]);
    const bool c1 = lead == 0xC2 && static_cast<unsigned char>(valid[i + 1]) < 0xA0;
    if (lead < 0x20 || lead == 0x7F || c1) {
      out += '?';
    } else {
      out.append(valid, i, length);
    }
    i += length;
  }
  if (cut) {
    out += "...";
    characters += 3;
  }
  if (characters < width) out.append(width - characters, ' ');
  return out;
}

}  // namespace ssch
