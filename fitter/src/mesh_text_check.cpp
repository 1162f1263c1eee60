#include "ssch/fit/mesh_text_check.hpp"

#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <optional>
#include <string_view>
#include <vector>

#include "ssch/file_extension.hpp"
#include "ssch/ssch.hpp"
#include "ssch/utf8.hpp"

namespace ssch::fit {
namespace {

bool isDigit(char c) {
  return c >= '0' && c <= '9';
}

bool equalsIgnoringCase(std::string_view text, std::string_view word) {
  if (text.size() != word.size()) return false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(text[i])) != word[i]) return false;
  }
  return true;
}

/// A number as fast_atoreal_move reads it in full (see the header).
bool isNumber(std::string_view t) {
  std::size_t i = 0;
  if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
  const std::string_view rest = t.substr(i);
  if (equalsIgnoringCase(rest, "nan") || equalsIgnoringCase(rest, "inf") ||
      equalsIgnoringCase(rest, "infinity")) {
    return true;
  }
  std::size_t digits = 0;
  for (; i < t.size() && isDigit(t[i]); ++i) ++digits;
  if (i < t.size() && (t[i] == '.' || t[i] == ',')) {
    for (++i; i < t.size() && isDigit(t[i]); ++i) ++digits;
  }
  if (digits == 0) return false;
  if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    ++i;
    if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
    std::size_t exponent = 0;
    for (; i < t.size() && isDigit(t[i]); ++i) ++exponent;
    if (exponent == 0) return false;
  }
  return i == t.size();
}

bool isSpace(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
}

std::vector<std::string_view> words(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && isSpace(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !isSpace(line[i])) ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

/// The file line by line, for messages that name the line.
class Lines {
 public:
  Lines(const std::filesystem::path& file, const std::string& source)
      : in_(file, std::ios::binary), source_(source) {}

  bool next() {
    if (!std::getline(in_, line_)) return false;
    ++number_;
    return true;
  }
  const std::string& line() const { return line_; }

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(source_ + ": line " + std::to_string(number_) + ": " + what);
  }
  /// `word`, quoted for a message.
  static std::string quoted(std::string_view word) {
    std::string out(1, '\'');  // appended: GCC 12 warns falsely (-Wrestrict) on "'" + string
    out += excerpt(replaceInvalidUtf8(std::string(word)), 40);
    out += '\'';
    return out;
  }
  /// The first word of `list` that is not a number, or empty.
  static std::string_view firstNonNumber(const std::vector<std::string_view>& list,
                                         std::size_t from) {
    for (std::size_t k = from; k < list.size(); ++k) {
      if (!isNumber(list[k])) return list[k];
    }
    return {};
  }

 private:
  std::ifstream in_;
  const std::string& source_;
  std::string line_;
  std::uint64_t number_ = 0;
};

void checkObj(const std::filesystem::path& file, const std::string& source) {
  Lines lines(file, source);
  while (lines.next()) {
    std::string_view line = lines.line();
    line = line.substr(0, line.find('#'));
    const std::vector<std::string_view> list = words(line);
    if (list.empty() || list[0] != "v") continue;
    // A continued `v` line (a trailing backslash) is left to assimp: no exporter writes one.
    if (list.back() == "\\") continue;
    const std::size_t numbers = list.size() - 1;
    if (numbers != 3 && numbers != 4 && numbers != 6) {
      lines.fail("a vertex needs 3, 4 (x y z w) or 6 (x y z r g b) numbers, this one has " +
                 std::to_string(numbers));
    }
    if (const std::string_view bad = Lines::firstNonNumber(list, 1); !bad.empty()) {
      lines.fail("a vertex coordinate is not a number: " + Lines::quoted(bad));
    }
  }
}

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  /// Per property: false for a scalar (one number), true for a list (a count, then that many).
  std::vector<bool> lists;
};

/// The elements of an ASCII PLY header, the lines read past "end_header"; none for a binary PLY
/// (and for a header without an end, which assimp refuses itself).
std::optional<std::vector<PlyElement>> plyHeader(Lines& lines) {
  std::vector<PlyElement> elements;
  bool ascii = false;
  while (lines.next()) {
    const std::vector<std::string_view> list = words(lines.line());
    if (list.empty()) continue;
    if (list[0] == "end_header") {
      if (!ascii) return std::nullopt;
      return elements;
    }
    if (list[0] == "format" && list.size() >= 2) ascii = list[1] == "ascii";
    if (list[0] == "element" && list.size() == 3) {
      PlyElement element;
      element.name = std::string(list[1]);
      const std::string count(list[2]);
      if (count.empty() || count.size() > 18 ||
          count.find_first_not_of("0123456789") != count.npos) {
        lines.fail("element " + Lines::quoted(element.name) +
                   " has no count: " + Lines::quoted(list[2]));
      }
      element.count = std::stoull(count);
      elements.push_back(std::move(element));
    }
    if (list[0] == "property" && !elements.empty()) {
      elements.back().lists.push_back(list.size() >= 2 && list[1] == "list");
    }
  }
  return std::nullopt;
}

void checkPly(const std::filesystem::path& file, const std::string& source) {
  Lines lines(file, source);
  const std::optional<std::vector<PlyElement>> elements = plyHeader(lines);
  if (!elements) return;
  for (const PlyElement& element : *elements) {
    for (std::uint64_t k = 0; k < element.count; ++k) {
      std::vector<std::string_view> list;
      bool read = false;
      while ((read = lines.next()) && (list = words(lines.line())).empty()) {
      }
      if (!read) {
        throw InputError(source + ": the file ends after " + std::to_string(k) + " of the " +
                         std::to_string(element.count) + " " + Lines::quoted(element.name) +
                         " lines its header declares (truncated?)");
      }
      std::size_t needed = 0;
      for (const bool is_list : element.lists) {
        if (!is_list) {
          ++needed;
          continue;
        }
        // The list's length is the word at `needed`; its entries follow it.
        if (needed >= list.size()) break;
        const std::string length(list[needed]);
        if (length.empty() || length.size() > 9 ||
            length.find_first_not_of("0123456789") != length.npos) {
          lines.fail("a list length is not a count: " + Lines::quoted(list[needed]));
        }
        needed += 1 + std::stoul(length);
      }
      if (list.size() != needed) {
        lines.fail(Lines::quoted(element.name) + " " + std::to_string(k + 1) + " of " +
                   std::to_string(element.count) + " needs " + std::to_string(needed) +
                   " numbers, the line has " + std::to_string(list.size()));
      }
      if (const std::string_view bad = Lines::firstNonNumber(list, 0); !bad.empty()) {
        lines.fail("not a number: " + Lines::quoted(bad));
      }
    }
  }
  while (lines.next()) {
    if (!words(lines.line()).empty()) lines.fail("more data than the header declares");
  }
}

/// Whether an STL file is binary: assimp's own test, its size is 84 + 50 x the triangle count at
/// bytes 80..83.
bool isBinaryStl(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  char header[84];
  if (!in.read(header, sizeof header)) return false;
  const std::uint32_t triangles =
      static_cast<std::uint8_t>(header[80]) | static_cast<std::uint8_t>(header[81]) << 8 |
      static_cast<std::uint8_t>(header[82]) << 16 |
      static_cast<std::uint32_t>(static_cast<std::uint8_t>(header[83])) << 24;
  return std::filesystem::file_size(file) == 84 + 50 * std::uint64_t{triangles};
}

void checkAsciiStl(const std::filesystem::path& file, const std::string& source) {
  if (isBinaryStl(file)) return;
  Lines lines(file, source);
  bool first = true;
  std::string last_word;  // the first word of the last line that has one
  while (lines.next()) {
    const std::vector<std::string_view> list = words(lines.line());
    if (list.empty()) continue;
    if (first && list[0] != "solid") return;  // not an ASCII STL: assimp says what it is
    first = false;
    if (list[0] == "vertex") {
      if (list.size() != 4) {
        lines.fail("a vertex needs 3 numbers, this one has " + std::to_string(list.size() - 1));
      }
      if (const std::string_view bad = Lines::firstNonNumber(list, 1); !bad.empty()) {
        lines.fail("a vertex coordinate is not a number: " + Lines::quoted(bad));
      }
    }
    last_word = std::string(list[0]);
  }
  if (!first && last_word != "endsolid") {
    throw InputError(source + ": the ASCII STL ends without 'endsolid' (truncated?)");
  }
}

/// The value of attribute `name` in the tag text `tag` (quoted with " or '), if it is there.
std::optional<std::string_view> attribute(std::string_view tag, std::string_view name) {
  for (std::size_t at = tag.find(name); at != std::string_view::npos; at = tag.find(name, at + 1)) {
    if (at == 0 || !isSpace(tag[at - 1])) continue;
    std::size_t i = at + name.size();
    while (i < tag.size() && isSpace(tag[i])) ++i;
    if (i >= tag.size() || tag[i] != '=') continue;
    ++i;
    while (i < tag.size() && isSpace(tag[i])) ++i;
    if (i >= tag.size() || (tag[i] != '"' && tag[i] != '\'')) continue;
    const std::size_t end = tag.find(tag[i], i + 1);
    if (end == std::string_view::npos) return std::nullopt;
    return tag.substr(i + 1, end - i - 1);
  }
  return std::nullopt;
}

/// Every Collada <unit meter="..."> must be a positive, finite number: assimp scales the scene by
/// it, and read -0.001 as a point reflection (a mirrored body) and "abc" as 1.
void checkColladaUnits(const std::filesystem::path& file, const std::string& source) {
  constexpr std::size_t kLongestTag = 4096;  // a <unit> tag longer than this is not looked at
  Lines lines(file, source);
  std::string tag;  // an open <unit tag's text, while it spans lines
  bool open = false;
  while (lines.next()) {
    std::string_view line = lines.line();
    for (std::size_t from = 0; from <= line.size();) {
      if (!open) {
        const std::size_t at = line.find("<unit", from);
        if (at == std::string_view::npos) break;
        const std::size_t next = at + 5;
        if (next < line.size() && !isSpace(line[next]) && line[next] != '/' && line[next] != '>') {
          from = next;
          continue;
        }
        open = true;
        tag.clear();
        from = next;
      }
      const std::size_t close = line.find('>', from);
      tag.append(line.substr(from, close == std::string_view::npos ? line.npos : close - from));
      if (close == std::string_view::npos) {
        tag += '\n';
        if (tag.size() > kLongestTag) open = false;
        break;
      }
      open = false;
      from = close + 1;
      const std::optional<std::string_view> meter = attribute(tag, "meter");
      if (!meter) continue;
      const std::string value(*meter);
      const double metres = isNumber(value) ? std::strtod(value.c_str(), nullptr) : 0.0;
      if (!(metres > 0.0 && metres <= std::numeric_limits<double>::max())) {
        lines.fail("<unit meter=" + Lines::quoted(value) +
                   ">: the unit must be a positive number of metres");
      }
    }
  }
}

}  // namespace

void checkMeshText(const std::filesystem::path& file, const std::string& source) {
  const std::string extension = lowerExtension(file.string());
  if (extension == ".obj") checkObj(file, source);
  if (extension == ".ply") checkPly(file, source);
  if (extension == ".stl") checkAsciiStl(file, source);
  if (extension == ".dae") checkColladaUnits(file, source);
}

}  // namespace ssch::fit
