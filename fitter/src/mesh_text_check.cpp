#include "ssch/fit/mesh_text_check.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <numbers>
#include <optional>
#include <string_view>
#include <vector>

#include <assimp/defs.h>

#include "ssch/file_extension.hpp"
#include "ssch/fit/hull_points.hpp"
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

/// A number's text as fast_atoreal_move reads it (see the header), in the parts that decide how
/// faithfully it is read.
struct NumberText {
  std::size_t integer_digits = 0;   ///< significant digits before the point (no leading zeros)
  std::size_t fraction_digits = 0;  ///< digits after the point
  std::size_t exponent_digits = 0;  ///< significant digits of the exponent
  double exponent = 0.0;            ///< its value, capped at +-1e6 (10^e is 0 or inf long before)
};

/// The parts of `t` if it is a number as fast_atoreal_move reads it in full (nan and inf have
/// none).
std::optional<NumberText> readNumber(std::string_view t) {
  NumberText number;
  std::size_t i = 0;
  if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
  const std::string_view rest = t.substr(i);
  if (equalsIgnoringCase(rest, "nan") || equalsIgnoringCase(rest, "inf") ||
      equalsIgnoringCase(rest, "infinity")) {
    return number;
  }
  // Counts the digits from i on, and into `significant` those after the leading zeros.
  auto digits = [&](std::size_t* significant) {
    const std::size_t start = i;
    for (; i < t.size() && isDigit(t[i]); ++i) {
      if (significant != nullptr && (*significant > 0 || t[i] != '0')) ++*significant;
    }
    return i - start;
  };
  const std::size_t integer = digits(&number.integer_digits);
  if (i < t.size() && (t[i] == '.' || t[i] == ',')) {
    ++i;
    number.fraction_digits = digits(nullptr);
  }
  if (integer + number.fraction_digits == 0) return std::nullopt;
  if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    ++i;
    const bool negative = i < t.size() && t[i] == '-';
    if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
    const std::size_t start = i;
    if (digits(&number.exponent_digits) == 0) return std::nullopt;
    for (std::size_t k = start; k < i; ++k) {
      number.exponent = std::min(10.0 * number.exponent + (t[k] - '0'), 1e6);
    }
    if (negative) number.exponent = -number.exponent;
  }
  if (i != t.size()) return std::nullopt;
  return number;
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

 private:
  std::ifstream in_;
  const std::string& source_;
  std::string line_;
  std::uint64_t number_ = 0;
};

/// fast_atoreal_move's limits (fast_atof.h, assimp 5.2): its strtoul10_64 returns 0 for an
/// integer part or exponent that overflows 64 bits, or a wrapped value (its test misses some
/// overflows); 19 significant digits never overflow.
constexpr std::size_t kMostDigits = 19;
/// It reads 15 digits after the point (AI_FAST_ATOF_RELAVANT_DECIMALS) and skips the rest.
constexpr std::size_t kReadFractionDigits = 15;
/// The longest number passed. The OBJ reader copies each word into a fixed buffer and reads the
/// copy: measured on 5.2, 1.000...0e2 of 5,000 characters is read as 1 (of 1,100, as 100).
constexpr std::size_t kLongestNumber = 256;

/// Reads a file's numbers as fast_atoreal_move will: refuses those it misreads, and keeps the
/// largest error of the digits it drops after the point (MeshTextNumbers::fraction_cut).
class NumberReader {
 public:
  explicit NumberReader(const Lines& lines) : lines_(lines) {}

  /// False if `word` is not a number; fails (at the current line) if assimp misreads it.
  bool take(std::string_view word) {
    const std::optional<NumberText> number = readNumber(word);
    if (!number) return false;
    if (word.size() > kLongestNumber) {
      lines_.fail("a number of more than " + std::to_string(kLongestNumber) +
                  " characters: " + Lines::quoted(word));
    }
    if (number->integer_digits > kMostDigits || number->exponent_digits > kMostDigits) {
      lines_.fail("assimp misreads a number with more than " + std::to_string(kMostDigits) +
                  " digits before its point or in its exponent: " + Lines::quoted(word));
    }
    if (number->fraction_digits > kReadFractionDigits) {
      // The skipped digits are worth less than 10^-15 of the mantissa, which the exponent scales.
      const double cut =
          std::pow(10.0, number->exponent - static_cast<double>(kReadFractionDigits));
      if (!(cut <= kMaxCoordinate)) {
        lines_.fail(Lines::quoted(word) +
                    " has more than 15 digits after its point, which assimp drops, and its "
                    "exponent makes them worth more than 1e9 m");
      }
      fraction_cut_ = std::max(fraction_cut_, cut);
    }
    return true;
  }

  /// The first word of `list` from `from` on that is not a number, or empty; takes the numbers
  /// before it.
  std::string_view takeAll(const std::vector<std::string_view>& list, std::size_t from) {
    for (std::size_t k = from; k < list.size(); ++k) {
      if (!take(list[k])) return list[k];
    }
    return {};
  }

  double fractionCut() const { return fraction_cut_; }

 private:
  const Lines& lines_;
  double fraction_cut_ = 0.0;
};

double checkObj(const std::filesystem::path& file, const std::string& source) {
  Lines lines(file, source);
  NumberReader numbers(lines);
  while (lines.next()) {
    std::string_view line = lines.line();
    line = line.substr(0, line.find('#'));
    const std::vector<std::string_view> list = words(line);
    if (list.empty() || list[0] != "v") continue;
    // A continued `v` line (a trailing backslash) is left to assimp: no exporter writes one.
    if (list.back() == "\\") continue;
    const std::size_t count = list.size() - 1;
    if (count != 3 && count != 4 && count != 6) {
      lines.fail("a vertex needs 3, 4 (x y z w) or 6 (x y z r g b) numbers, this one has " +
                 std::to_string(count));
    }
    if (const std::string_view bad = numbers.takeAll(list, 1); !bad.empty()) {
      lines.fail("a vertex coordinate is not a number: " + Lines::quoted(bad));
    }
  }
  return numbers.fractionCut();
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

double checkPly(const std::filesystem::path& file, const std::string& source) {
  Lines lines(file, source);
  const std::optional<std::vector<PlyElement>> elements = plyHeader(lines);
  if (!elements) return 0.0;  // binary: its floats are exact
  NumberReader numbers(lines);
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
      if (const std::string_view bad = numbers.takeAll(list, 0); !bad.empty()) {
        lines.fail("not a number: " + Lines::quoted(bad));
      }
    }
  }
  while (lines.next()) {
    if (!words(lines.line()).empty()) lines.fail("more data than the header declares");
  }
  return numbers.fractionCut();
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

double checkAsciiStl(const std::filesystem::path& file, const std::string& source) {
  if (isBinaryStl(file)) return 0.0;  // its floats are exact
  Lines lines(file, source);
  NumberReader numbers(lines);
  bool first = true;
  std::string last_word;  // the first word of the last line that has one
  while (lines.next()) {
    const std::vector<std::string_view> list = words(lines.line());
    if (list.empty()) continue;
    if (first && list[0] != "solid") return 0.0;  // not an ASCII STL: assimp says what it is
    first = false;
    if (list[0] == "vertex") {
      if (list.size() != 4) {
        lines.fail("a vertex needs 3 numbers, this one has " + std::to_string(list.size() - 1));
      }
      if (const std::string_view bad = numbers.takeAll(list, 1); !bad.empty()) {
        lines.fail("a vertex coordinate is not a number: " + Lines::quoted(bad));
      }
    }
    last_word = std::string(list[0]);
  }
  if (!first && last_word != "endsolid") {
    throw InputError(source + ": the ASCII STL ends without 'endsolid' (truncated?)");
  }
  return numbers.fractionCut();
}

/// OFF: every word of the file that is a number (the counts and the faces' indices too), with
/// `#` comments left out.
double checkOff(const std::filesystem::path& file, const std::string& source) {
  Lines lines(file, source);
  NumberReader numbers(lines);
  while (lines.next()) {
    std::string_view line = lines.line();
    for (const std::string_view word : words(line.substr(0, line.find('#')))) numbers.take(word);
  }
  return numbers.fractionCut();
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
/// it, and read -0.001 as a point reflection (a mirrored body) and "abc" as 1. `tag` is a tag's
/// text between its < and >.
void checkColladaTag(std::string_view tag, const Lines& lines) {
  if (tag.substr(0, 4) != "unit" || (tag.size() > 4 && !isSpace(tag[4]) && tag[4] != '/')) return;
  const std::optional<std::string_view> meter = attribute(tag, "meter");
  if (!meter) return;
  const std::string value(*meter);
  const double metres = readNumber(value) ? std::strtod(value.c_str(), nullptr) : 0.0;
  if (!(metres > 0.0 && metres <= std::numeric_limits<double>::max())) {
    lines.fail("<unit meter=" + Lines::quoted(value) +
               ">: the unit must be a positive number of metres");
  }
}

/// The name of the tag whose text (between < and >) is `tag`: "node", "/node", "rotate", ...
std::string_view tagName(std::string_view tag) {
  std::size_t end = 0;
  while (end < tag.size() && !isSpace(tag[end]) && (tag[end] != '/' || end == 0)) ++end;
  return tag.substr(0, end);
}

/// Norm bounds on an affine map x -> L x + t that assimp computes in ai_real, and on how far the
/// computed L and t can be from the file's: ||L|| <= linear, ||t|| <= offset (spectral and
/// Euclidean norms), ||dL|| <= linear_error, ||dt|| <= offset_error.
struct AffineBound {
  double linear = 1.0;
  double offset = 0.0;
  double linear_error = 0.0;
  double offset_error = 0.0;
};

/// The bound of assimp's `res *= x` (ColladaParser: a 4 x 4 product in ai_real), to first order.
/// The product's own rounding is at most 4 u |L_res| |L_x| entrywise (4 terms a dot product),
/// whose spectral norm is at most 3 x 4 u ||L_res|| ||L_x|| (||.|| of |A| <= sqrt 3 ||A|| in 3-D).
AffineBound compose(const AffineBound& res, const AffineBound& x, double u) {
  AffineBound out;
  out.linear = res.linear * x.linear;
  out.offset = res.linear * x.offset + res.offset;
  out.linear_error =
      res.linear_error * x.linear + res.linear * x.linear_error + 12.0 * u * out.linear;
  out.offset_error = res.linear_error * x.offset + res.linear * x.offset_error + res.offset_error +
                     12.0 * u * out.offset;
  return out;
}

/// How far assimp's composition of a Collada node's transform elements can move the node's
/// matrix entries (MeshTextNumbers::node_error). assimp's ColladaParser multiplies a node's
/// <translate>, <rotate>, <scale> and <matrix> elements in ai_real, in file order, building each
/// <rotate> with sinf and cosf of its angle in radians: measured on 5.2, eight <rotate>s of 3690
/// degrees about z, a full turn in all, moved a vertex 1 m out by 5.7e-5 m, 6.6 times the bound
/// of one parsed matrix. The bound is norm-wise (AffineBound, compose) and starts from each
/// element's own:
///  - a <translate>, <scale> or <matrix>: its parsed numbers, 5 u relative each (u = ai_real's
///    unit roundoff), so 5 u ||t||, 5 u max |s|, 5 u ||L||_F;
///  - a <rotate> of angle a (radians) about a unit axis: each entry is off absolutely by sinf's or
///    cosf's error, 1 - cosf and the axis products (8 u), and by the angle's conversion (the parse,
///    pi in float, a product and a quotient) times |a|, 8 |a| u; the spectral norm of the 3 x 3
///    error is at most 3 times the entries', and 32 + 32 |a| u leaves room.
/// An entry of the node's matrix is then off by at most ||dL|| (linear part) or ||dt||
/// (translation). A node of one <translate>, <scale> or <matrix> is covered by the loader's e_m
/// already and adds nothing here, and neither does a node with no geometry in it or below it (a
/// camera or a lamp): on baxter's head DAE, Blender's camera node 11 units out made the bound
/// 1.7e-4 m, against 5.6e-6 m without it.
class ColladaNodeErrors {
 public:
  explicit ColladaNodeErrors(const Lines& lines) : lines_(lines) {}

  /// A start tag `name` (or an end tag "/name").
  void tag(std::string_view name) {
    if (name == "node") open_.emplace_back();
    if (name == "instance_geometry" || name == "instance_controller" || name == "instance_node") {
      for (OpenNode& node : open_) node.holds_geometry = true;
    }
    if (name == "/node" && !open_.empty()) closeNode();
    if (open_.empty()) return;  // assimp reads transforms in nodes only
    if (name == "lookat" || name == "skew") {
      std::string what(1, '<');  // appended: GCC 12 warns falsely (-Wrestrict) on "<" + string
      what += name;
      what +=
          "> transforms are not read: assimp's reading of them is not bounded (<skew> "
          "aborts it)";
      lines_.fail(what);
    }
    if (name == "translate" || name == "rotate" || name == "scale" || name == "matrix") {
      element_ = std::string(name);
      values_.clear();
    } else if (!element_.empty() && name.size() == element_.size() + 1 && name[0] == '/' &&
               name.substr(1) == element_) {
      addElement();
      element_.clear();
    }
  }

  /// A number of the text; kept if it is inside a transform element.
  void number(std::string_view word) {
    if (!element_.empty()) values_.push_back(std::strtod(std::string(word).c_str(), nullptr));
  }

  /// The entrywise largest error over the file's nodes with geometry, once the file has ended
  /// (a node left open counts as closed there).
  const Eigen::Matrix4d& largest() {
    while (!open_.empty()) closeNode();
    return largest_;
  }

 private:
  static constexpr double kU = std::numeric_limits<ai_real>::epsilon() / 2.0;

  /// A node's elements so far, in file order, wherever they stand among its children: assimp
  /// composes all of them.
  struct OpenNode {
    AffineBound bound;
    bool has_rotate = false;
    std::size_t elements = 0;
    bool holds_geometry = false;  ///< in it or below it
  };

  void addElement() {
    const std::size_t needed = element_ == "matrix" ? 16 : element_ == "rotate" ? 4 : 3;
    if (values_.size() != needed) {
      std::string what = "a <";
      what += element_;
      what += "> needs " + std::to_string(needed) + " numbers, this one has " +
              std::to_string(values_.size());
      lines_.fail(what);
    }
    // A NaN or an infinity makes assimp's node transform not finite, which the loader refuses.
    for (const double v : values_) {
      if (!std::isfinite(v)) return;
    }
    const Eigen::Map<const Eigen::Vector3d> first(values_.data());
    AffineBound x;
    OpenNode& node = open_.back();
    if (element_ == "translate") {
      x.offset = first.norm();
      x.offset_error = 5.0 * kU * x.offset;
    } else if (element_ == "scale") {
      x.linear = first.cwiseAbs().maxCoeff();
      x.linear_error = 5.0 * kU * x.linear;
    } else if (element_ == "matrix") {
      const Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>> m(values_.data());
      if (m(3, 0) != 0.0 || m(3, 1) != 0.0 || m(3, 2) != 0.0 || m(3, 3) != 1.0) {
        lines_.fail("a node <matrix>'s last row must be 0 0 0 1 (the fit reads affine maps)");
      }
      x.linear = m.topLeftCorner<3, 3>().norm();  // Frobenius, >= spectral
      x.offset = m.topRightCorner<3, 1>().norm();
      x.linear_error = 5.0 * kU * x.linear;
      x.offset_error = 5.0 * kU * x.offset;
    } else {
      const double axis = first.norm();
      if (!(std::abs(axis - 1.0) <= 1e-6)) {
        lines_.fail(
            "a <rotate> axis must be a unit vector (assimp does not normalize it), this "
            "one's length is " +
            std::to_string(axis));
      }
      x.linear_error = (32.0 + 32.0 * std::abs(values_[3]) * std::numbers::pi / 180.0) * kU;
      node.has_rotate = true;
    }
    node.bound = compose(node.bound, x, kU);
    ++node.elements;
    if (!(node.bound.linear_error <= 0.01 * node.bound.linear) ||
        !std::isfinite(node.bound.offset_error)) {
      lines_.fail(
          "a node's transform elements turn too far, or are too many, for assimp's float "
          "arithmetic");
    }
  }

  void closeNode() {
    const OpenNode& node = open_.back();
    if (node.holds_geometry && (node.elements > 1 || node.has_rotate)) {
      Eigen::Matrix4d error = Eigen::Matrix4d::Zero();
      error.topLeftCorner<3, 3>().setConstant(node.bound.linear_error);
      error.topRightCorner<3, 1>().setConstant(node.bound.offset_error);
      largest_ = largest_.cwiseMax(error);
    }
    open_.pop_back();
  }

  const Lines& lines_;
  std::vector<OpenNode> open_;  ///< the nodes open at the current tag, outermost first
  std::string element_;         ///< the open transform element, or empty
  std::vector<double> values_;
  Eigen::Matrix4d largest_ = Eigen::Matrix4d::Zero();
};

/// Collada: the <unit> tags, the numbers of the elements' text (float arrays, matrices,
/// translations, rotations and scales among them), which assimp reads with fast_atoreal_move, and
/// the nodes' transform elements (ColladaNodeErrors). Tags and comments are not text; a word of
/// the text that is not a number is left alone.
MeshTextNumbers checkCollada(const std::filesystem::path& file, const std::string& source) {
  constexpr std::size_t kLongestTag = 4096;  // a tag's text beyond this is not looked at
  enum class In { kText, kTag, kComment };
  Lines lines(file, source);
  NumberReader numbers(lines);
  ColladaNodeErrors nodes(lines);
  In in = In::kText;
  std::string tag;         // the open tag's text, while it spans lines
  std::size_t dashes = 0;  // the '-' just before, in a comment (it ends at "-->")
  while (lines.next()) {
    const std::string_view line = lines.line();
    std::size_t word = line.npos;  // where the text word being read starts (none spans lines)
    for (std::size_t i = 0; i <= line.size(); ++i) {
      const char c = i < line.size() ? line[i] : '\n';
      if (in == In::kText) {
        const bool ends_word = c == '<' || isSpace(c);
        if (ends_word && word != line.npos) {
          const std::string_view text = line.substr(word, i - word);
          if (numbers.take(text)) nodes.number(text);
          word = line.npos;
        }
        if (!ends_word && word == line.npos) word = i;
        if (c == '<') {
          in = In::kTag;
          tag.clear();
        }
      } else if (in == In::kTag) {
        if (c == '>') {
          checkColladaTag(tag, lines);
          nodes.tag(tagName(tag));
          if (!tag.empty() && tag.back() == '/') {
            std::string end(1, '/');
            end += tagName(tag);
            nodes.tag(end);
          }
          in = In::kText;
        } else if (tag.size() < kLongestTag) {
          tag += c;
          if (tag == "!--") {
            in = In::kComment;
            dashes = 0;
          }
        }
      } else {
        if (c == '>' && dashes >= 2) in = In::kText;
        dashes = c == '-' ? dashes + 1 : 0;
      }
    }
  }
  return {numbers.fractionCut(), nodes.largest()};
}

}  // namespace

MeshTextNumbers checkMeshText(const std::filesystem::path& file, const std::string& source) {
  const std::string extension = lowerExtension(file.string());
  if (extension == ".obj") return {checkObj(file, source)};
  if (extension == ".ply") return {checkPly(file, source)};
  if (extension == ".stl") return {checkAsciiStl(file, source)};
  if (extension == ".off") return {checkOff(file, source)};
  if (extension == ".dae") return checkCollada(file, source);
  // Not read here: 1e-15 covers a parser that cuts at 15 decimals, for numbers written without an
  // exponent.
  return {1e-15};
}

}  // namespace ssch::fit
