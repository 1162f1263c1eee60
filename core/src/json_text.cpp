#include "ssch/json_text.hpp"

#include <vector>

#include "ssch/ssch.hpp"
#include "ssch/utf8.hpp"

namespace ssch {
namespace {

using Json = nlohmann::json;

/// nlohmann's SAX events into the JSON tree, as its own DOM parser builds it, but refusing a key
/// that its object has already: nlohmann keeps the last of them silently, and a second
/// `"radius"` in a body, or a second joint of the same name in a config, would replace the first
/// without a word.
class UniqueKeyTree {
 public:
  explicit UniqueKeyTree(Json& root) : root_(root) {}

  /// "/pointer/of/the/object: duplicate key 'k'" once key() has refused one, else empty.
  const std::string& duplicate() const { return duplicate_; }

  bool null() { return add(nullptr); }
  bool boolean(bool value) { return add(value); }
  bool number_integer(Json::number_integer_t value) { return add(value); }
  bool number_unsigned(Json::number_unsigned_t value) { return add(value); }
  bool number_float(Json::number_float_t value, const std::string&) { return add(value); }
  bool string(std::string& value) { return add(std::move(value)); }
  bool binary(Json::binary_t& value) { return add(std::move(value)); }
  bool start_object(std::size_t) { return open(Json::object()); }
  bool start_array(std::size_t) { return open(Json::array()); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }

  bool key(std::string& key) {
    Json& object = *open_.back();
    if (object.contains(key)) {
      std::string pointer;
      for (std::size_t k = 1; k < tokens_.size(); ++k) pointer += "/" + tokens_[k];  // 0: root
      duplicate_ = (pointer.empty() ? "/" : pointer) + ": duplicate key '" + excerpt(key) + "'";
      return false;  // stops the parse
    }
    key_ = key;
    element_ = &object[key];
    return true;
  }

  /// nlohmann's own error, of its own type, for parseJsonText to word.
  template <class Exception>
  bool parse_error(std::size_t, const std::string&, const Exception& error) {
    throw error;
  }

 private:
  /// Puts a value where the parse is: the root, the next element of an array, or the value of
  /// the key just read. Returns it.
  Json* place(Json value) {
    if (open_.empty()) {
      root_ = std::move(value);
      return &root_;
    }
    Json& parent = *open_.back();
    if (parent.is_array()) {
      parent.push_back(std::move(value));
      return &parent.back();
    }
    *element_ = std::move(value);
    return element_;
  }
  bool add(Json value) {
    place(std::move(value));
    return true;
  }
  bool open(Json empty) {
    const bool in_array = !open_.empty() && open_.back()->is_array();
    tokens_.push_back(open_.empty() ? std::string()
                      : in_array    ? std::to_string(open_.back()->size())
                                    : jsonPointerToken(key_));
    open_.push_back(place(std::move(empty)));
    return true;
  }
  bool close() {
    open_.pop_back();
    tokens_.pop_back();
    return true;
  }

  Json& root_;
  std::vector<Json*> open_;          ///< the open objects and arrays, outermost first
  std::vector<std::string> tokens_;  ///< each one's JSON pointer token in its parent
  std::string key_;                  ///< the key read last
  Json* element_ = nullptr;          ///< its value's place
  std::string duplicate_;
};

}  // namespace

std::string jsonPointerToken(const std::string& key) {
  std::string token;
  for (char c : key) {
    if (c == '~') {
      token += "~0";
    } else if (c == '/') {
      token += "~1";
    } else {
      token += c;
    }
  }
  return token;
}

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
    Json root;
    UniqueKeyTree tree(root);
    if (!Json::sax_parse(text, &tree)) throw InputError(source + ": " + tree.duplicate());
    return root;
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
