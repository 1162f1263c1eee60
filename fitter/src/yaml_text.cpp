#include "ssch/fit/yaml_text.hpp"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/exceptions.h>
#include <yaml-cpp/mark.h>
#include <yaml-cpp/parser.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <vector>

#include "ssch/json_text.hpp"
#include "ssch/ssch.hpp"
#include "ssch/utf8.hpp"

namespace ssch::fit {
namespace {

using Json = nlohmann::json;

// yaml-cpp's tags: "?" for a plain scalar or an untagged collection, "!" for a quoted scalar.
constexpr const char* kPlain = "?";
constexpr const char* kQuoted = "!";
constexpr const char* kStrTag = "tag:yaml.org,2002:str";
constexpr const char* kMapTag = "tag:yaml.org,2002:map";
constexpr const char* kSeqTag = "tag:yaml.org,2002:seq";

bool isDigits(std::string_view s, bool (*digit)(char)) {
  if (s.empty()) return false;
  for (char c : s) {
    if (!digit(c)) return false;
  }
  return true;
}
bool isDecimal(char c) {
  return c >= '0' && c <= '9';
}
bool isOctal(char c) {
  return c >= '0' && c <= '7';
}
bool isHex(char c) {
  return isDecimal(c) || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F');
}

/// The core schema's float: [-+]? ( \. [0-9]+ | [0-9]+ ( \. [0-9]* )? ) ( [eE] [-+]? [0-9]+ )?
bool isDecimalFloat(std::string_view s) {
  std::size_t i = 0;
  auto digits = [&] {
    const std::size_t from = i;
    while (i < s.size() && isDecimal(s[i])) ++i;
    return i - from;
  };
  if (i < s.size() && (s[i] == '-' || s[i] == '+')) ++i;
  const std::size_t whole = digits();
  std::size_t fraction = 0;
  if (i < s.size() && s[i] == '.') {
    ++i;
    fraction = digits();
  }
  if (whole == 0 && fraction == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '-' || s[i] == '+')) ++i;
    if (digits() == 0) return false;
  }
  return i == s.size();
}

/// The power of ten of the leading nonzero digit of an unsigned decimal float (isDecimalFloat),
/// saturated. For a number beyond double's range its sign says which end: > 0 overflow.
long long decimalExponent(std::string_view s) {
  constexpr long long kSaturated = std::numeric_limits<long long>::max() / 4;
  long long whole_digits = 0;
  std::optional<long long> lead;  // the leading nonzero digit's power before the exponent
  std::size_t i = 0;
  for (; i < s.size() && isDecimal(s[i]); ++i) {
    if (!lead && s[i] != '0') lead = whole_digits;
    whole_digits = std::min(whole_digits + 1, kSaturated);
  }
  if (lead) lead = whole_digits - 1 - *lead;
  if (i < s.size() && s[i] == '.') {
    for (long long place = -1; ++i < s.size() && isDecimal(s[i]);
         place = std::max(place - 1, -kSaturated)) {
      if (!lead && s[i] != '0') lead = place;
    }
  }
  if (!lead) return 0;  // zero is never out of range
  long long exponent = 0;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    const bool negative = s[++i] == '-';
    if (s[i] == '-' || s[i] == '+') ++i;
    for (; i < s.size(); ++i) {
      exponent = exponent > kSaturated / 10 ? kSaturated : exponent * 10 + (s[i] - '0');
    }
    if (negative) exponent = -exponent;
  }
  return *lead + exponent;
}

/// The integer `text` of `digits` in `base`, negated for `negative`. Beyond 64 bits a decimal one
/// is the nearest double, as nlohmann reads a long JSON integer (and beyond the double range,
/// `problem` is set, quoting `text` as nlohmann does); an octal or hex one sets `problem`.
Json integer(std::string_view text, std::string_view digits, int base, bool negative,
             std::string& problem) {
  std::uint64_t magnitude = 0;
  const auto [end, error] =
      std::from_chars(digits.data(), digits.data() + digits.size(), magnitude, base);
  if (error == std::errc::result_out_of_range) {
    double value = 0.0;
    if (base != 10) {
      problem = "an integer beyond 64 bits";
    } else if (std::from_chars(digits.data(), digits.data() + digits.size(), value).ec ==
               std::errc::result_out_of_range) {
      problem = "number overflow parsing '" + excerpt(text) + "'";
    }
    return negative ? -value : value;
  }
  if (!negative) return magnitude;
  constexpr std::uint64_t kMostNegative = std::uint64_t{1} << 63;
  if (magnitude > kMostNegative) return -static_cast<double>(magnitude);
  return magnitude == kMostNegative ? std::numeric_limits<std::int64_t>::min()
                                    : -static_cast<std::int64_t>(magnitude);
}

/// A plain scalar by the core schema. `problem` is set for a number it cannot hold.
Json plainScalar(const std::string& text, std::string& problem) {
  if (text == "null" || text == "Null" || text == "NULL" || text == "~") return nullptr;
  if (text == "true" || text == "True" || text == "TRUE") return true;
  if (text == "false" || text == "False" || text == "FALSE") return false;
  std::string_view s = text;
  const bool negative = !s.empty() && s[0] == '-';
  const std::string_view unsigned_part = s.substr(!s.empty() && (s[0] == '-' || s[0] == '+'));
  if (isDigits(unsigned_part, isDecimal)) return integer(s, unsigned_part, 10, negative, problem);
  if (s.size() > 2 && s[0] == '0' && s[1] == 'o' && isDigits(s.substr(2), isOctal)) {
    return integer(s, s.substr(2), 8, false, problem);
  }
  if (s.size() > 2 && s[0] == '0' && s[1] == 'x' && isDigits(s.substr(2), isHex)) {
    return integer(s, s.substr(2), 16, false, problem);
  }
  const double sign = negative ? -1.0 : 1.0;
  if (unsigned_part == ".inf" || unsigned_part == ".Inf" || unsigned_part == ".INF") {
    return sign * std::numeric_limits<double>::infinity();
  }
  if (s == ".nan" || s == ".NaN" || s == ".NAN") return std::numeric_limits<double>::quiet_NaN();
  if (isDecimalFloat(s)) {
    double value = 0.0;
    const auto [end, error] =
        std::from_chars(unsigned_part.data(), unsigned_part.data() + unsigned_part.size(), value);
    // from_chars reports both overflow and underflow as out of range; only overflow is refused
    // (JSON's "1e400" is an error too), an underflow reads as zero as it would in JSON.
    if (error == std::errc::result_out_of_range) {
      if (decimalExponent(unsigned_part) > 0) {
        problem = "number overflow parsing '" + excerpt(text) + "'";
        return nullptr;
      }
      value = 0.0;
    }
    return sign * value;
  }
  return text;
}

/// Builds the JSON value from yaml-cpp's parse events, one container per open collection.
class JsonBuilder final : public YAML::EventHandler {
 public:
  /// `text_bytes` bounds what aliases may expand the document to.
  JsonBuilder(std::size_t text_bytes, const std::string& source)
      : source_(source), max_values_(2 * text_bytes + 16) {}

  /// The document's value (null if the text held none).
  Json take() { return root_ ? std::move(*root_) : Json(); }

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (documents_++ > 0) fail(mark, "a second YAML document; a config is one document");
  }
  void OnDocumentEnd() override {}

  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    if (awaitingKey()) fail(mark, "an empty or null key; keys are names");
    const std::size_t first = count(mark, 1);
    add(nullptr, mark, anchor, first);
  }

  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    if (awaitingKey()) fail(mark, "an alias as a key; keys are names");
    const auto named = anchored_.find(anchor);
    if (named == anchored_.end()) fail(mark, "an alias of an anchor not yet complete");
    const std::size_t first = count(mark, named->second.values);
    add(named->second.value, mark, 0, first);
  }

  void OnScalar(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                const std::string& value) override {
    if (tag != kPlain && tag != kQuoted && tag != kStrTag) unsupportedTag(mark, tag);
    // The text is UTF-8, but yaml-cpp 0.7 decodes the escapes \N and \_ (U+0085, U+00A0) to
    // the single bytes 0x85 and 0xA0, which are not, and JSON cannot hold (the fuzzer found it).
    if (firstInvalidUtf8(value) != std::string::npos) {
      fail(mark,
           "a string that is not UTF-8 once its escapes are read (yaml-cpp writes \\N "
           "and \\_ as single bytes)");
    }
    const std::size_t first = count(mark, 1);
    if (awaitingKey()) {
      setKey(mark, value, tag == kPlain && value == "<<");
      if (anchor != 0) anchored_[anchor] = {value, 1};
      return;
    }
    if (tag != kPlain) return add(value, mark, anchor, first);
    std::string problem;
    Json resolved = plainScalar(value, problem);
    if (!problem.empty()) fail(mark, problem);
    add(std::move(resolved), mark, anchor, first);
  }

  void OnSequenceStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    open(mark, tag, anchor, kSeqTag, Json::array());
  }
  void OnSequenceEnd() override { close(); }

  void OnMapStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    open(mark, tag, anchor, kMapTag, Json::object());
  }
  void OnMapEnd() override { close(); }

 private:
  struct Container {
    Json value;                      ///< an array or an object
    YAML::Mark mark;                 ///< where it starts
    YAML::anchor_t anchor = 0;       ///< 0: none
    std::size_t first_value = 0;     ///< values_ before it, to count its own
    std::optional<std::string> key;  ///< a mapping's key waiting for its value
    bool key_is_merge = false;       ///< the key is the merge key "<<"
    bool has_merge = false;          ///< the mapping had a merge key already
    std::vector<Json> merged;        ///< the mappings its merge key names, in order
  };
  struct Anchored {
    Json value;
    std::size_t values = 0;  ///< how many values a copy adds
  };

  [[noreturn]] void fail(const YAML::Mark& mark, const std::string& what) const {
    throw InputError(source_ + ": " + position(mark) + ": " + what);
  }
  [[noreturn]] void unsupportedTag(const YAML::Mark& mark, const std::string& tag) const {
    fail(mark, "the tag '" + excerpt(tag) + "' is not supported (only !!str, !!map and !!seq)");
  }
  std::string position(const YAML::Mark& mark) const {
    return mark.is_null() ? "line 1, column 1"
                          : "line " + std::to_string(mark.line + 1) + ", column " +
                                std::to_string(mark.column + 1);
  }

  bool awaitingKey() const {
    return !open_.empty() && open_.back().value.is_object() && !open_.back().key;
  }

  /// Counts `values` more values, refusing aliases that expand the document past its bound.
  /// Returns the count before them.
  std::size_t count(const YAML::Mark& mark, std::size_t values) {
    const std::size_t before = values_;
    if (values > max_values_ - values_) {
      fail(mark, "aliases expand the document past " + std::to_string(max_values_) +
                     " values (twice its length in bytes)");
    }
    values_ += values;
    return before;
  }

  void setKey(const YAML::Mark& mark, const std::string& key, bool merge) {
    Container& map = open_.back();
    const bool duplicate = merge ? map.has_merge : map.value.contains(key);
    if (duplicate) fail(mark, "duplicate key '" + excerpt(key) + "'");
    map.key = key;
    map.key_is_merge = merge;
    map.has_merge = map.has_merge || merge;
  }

  void open(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
            const char* own_tag, Json empty) {
    if (awaitingKey()) fail(mark, "a key that is not a scalar; keys are names");
    if (tag != kPlain && tag != own_tag) unsupportedTag(mark, tag);
    const std::size_t first = count(mark, 1);
    Container container;
    container.value = std::move(empty);
    container.mark = mark;
    container.anchor = anchor;
    container.first_value = first;
    open_.push_back(std::move(container));
  }

  void close() {
    Container done = std::move(open_.back());
    open_.pop_back();
    // Merged keys come last so that the mapping's own keys win, and the first merged mapping
    // before later ones (the merge key's rule).
    for (const Json& source : done.merged) {
      for (const auto& [key, value] : source.items()) {
        if (!done.value.contains(key)) done.value[key] = value;
      }
    }
    add(std::move(done.value), done.mark, done.anchor, done.first_value);
  }

  /// Puts a complete value into the open container (or makes it the document).
  void add(Json value, const YAML::Mark& mark, YAML::anchor_t anchor, std::size_t first_value) {
    if (anchor != 0) anchored_[anchor] = {value, values_ - first_value};
    if (open_.empty()) {
      root_ = std::move(value);
      return;
    }
    Container& top = open_.back();
    if (top.value.is_array()) {
      top.value.push_back(std::move(value));
      return;
    }
    if (top.key_is_merge) {
      const bool maps =
          value.is_object() ||
          (value.is_array() &&
           std::all_of(value.begin(), value.end(), [](const Json& v) { return v.is_object(); }));
      if (!maps) fail(mark, "a merge key '<<' takes a mapping or a list of mappings");
      if (value.is_object()) {
        top.merged.push_back(std::move(value));
      } else {
        for (Json& each : value) top.merged.push_back(std::move(each));
      }
    } else {
      top.value[*top.key] = std::move(value);
    }
    top.key.reset();
    top.key_is_merge = false;
  }

  const std::string& source_;
  const std::size_t max_values_;
  std::vector<Container> open_;
  std::map<YAML::anchor_t, Anchored> anchored_;
  std::size_t values_ = 0;
  int documents_ = 0;
  std::optional<Json> root_;
};

}  // namespace

Json parseYamlText(const std::string& text, const std::string& source) {
  if (const std::size_t nul = text.find('\0'); nul != std::string::npos) {
    throw InputError(source + ": invalid YAML at " + textPosition(text, nul) + ": a NUL byte");
  }
  if (const std::size_t bad = firstInvalidUtf8(text); bad != std::string::npos) {
    throw InputError(source + ": invalid YAML at " + textPosition(text, bad) +
                     ": a byte that is not UTF-8 (a config is UTF-8)");
  }
  std::istringstream stream(text);
  JsonBuilder builder(text.size(), source);
  try {
    YAML::Parser parser(stream);
    while (parser.HandleNextDocument(builder)) {
    }
  } catch (const YAML::DeepRecursion& e) {
    throw InputError(source + ": invalid YAML at line " + std::to_string(e.mark.line + 1) +
                     ", column " + std::to_string(e.mark.column + 1) + ": nested deeper than " +
                     std::to_string(e.depth() - 1) + " levels");
  } catch (const YAML::Exception& e) {
    throw InputError(source + ": invalid YAML at line " + std::to_string(e.mark.line + 1) +
                     ", column " + std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  return builder.take();
}

}  // namespace ssch::fit
