// Well-formed UTF-8 (RFC 3629). Every name ssch writes into a model or prints in an error must be
// UTF-8: JSON requires it, and a terminal shows anything else as garbage. Names from meshes (OBJ
// object names, COLLADA node names) and from file names are whatever bytes the exporter wrote.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace ssch {

/// The length of the well-formed UTF-8 sequence that starts at text[at], or 0 if the byte there
/// starts none (a stray continuation byte, an overlong form, a surrogate, a code point above
/// U+10FFFF, or a sequence cut off by the end of the text). `at` < text.size().
std::size_t utf8SequenceLength(std::string_view text, std::size_t at);

/// The offset of the first byte that is not part of well-formed UTF-8, or std::string_view::npos.
std::size_t firstInvalidUtf8(std::string_view text);

/// `text` with every byte that is not part of well-formed UTF-8 replaced by U+FFFD, the
/// replacement character (one per byte, so that distinct inputs of the same length stay distinct
/// more often; uniqueness is still the caller's concern).
std::string replaceInvalidUtf8(std::string_view text);

/// `text` for quoting in a message: whole if at most `max_bytes` long, else its first bytes up
/// to `max_bytes`, cut at a character boundary, then "... (N bytes)". A 10 MB CSV header cell
/// was echoed whole in its error line.
std::string excerpt(std::string_view text, std::size_t max_bytes = 60);

/// The number of characters of `text`: code points, a malformed byte counting as one. It is the
/// text's width in a table for the scripts names are written in (a wide CJK character counts 1).
std::size_t characterCount(std::string_view text);

/// `text` as one cell of a terminal table: each control character (C0, DEL, and C1, U+0080 to
/// U+009F) becomes '?', so that a name from a file cannot move the cursor, recolour or clear the
/// screen, or break the line; cut to at most `max_characters` characters, the last three "...";
/// then padded with spaces to `width` characters. Malformed bytes become U+FFFD.
std::string tableCell(std::string_view text, std::size_t width, std::size_t max_characters = 40);

}  // namespace ssch
