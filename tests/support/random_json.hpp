// Random JSON values for property tests of the JSON and YAML readers (seeded, deterministic).
#pragma once

#include <cmath>
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "test_random.hpp"

namespace ssch::test {

/// A random JSON value: objects and arrays up to `depth` levels, strings with escapes and
/// non-ASCII characters, integers of every size and doubles of every magnitude.
inline nlohmann::json randomJson(Random& random, int depth) {
  const int kind = random.integer(0, depth > 0 ? 7 : 5);
  switch (kind) {
    case 0:
      return nullptr;
    case 1:
      return random.integer(0, 1) == 1;
    case 2:
      return static_cast<std::int64_t>(random.uniform(-1e18, 1e18));
    case 3:
      return std::ldexp(random.uniform(-1, 1), random.integer(-1000, 1000));
    case 4:
      return random.integer(-1000, 1000);
    case 5: {
      const char* pieces[] = {"a", "Z",  " ", "\"", "\\", "\n", "\t", "\x01", "é",   "日本", ":",
                              "#", "- ", "&", "*",  "!",  "{",  "]",  "null", "1e3", "true", "'"};
      std::string s;
      for (int k = random.integer(0, 6); k > 0; --k) s += pieces[random.integer(0, 21)];
      return s;
    }
    case 6: {
      nlohmann::json array = nlohmann::json::array();
      for (int k = random.integer(0, 4); k > 0; --k) array.push_back(randomJson(random, depth - 1));
      return array;
    }
    default: {
      nlohmann::json object = nlohmann::json::object();
      for (int k = random.integer(0, 4); k > 0; --k) {
        std::string key = "k";
        key += std::to_string(random.integer(0, 9));
        key += k % 2 ? "é" : " x";
        object[key] = randomJson(random, depth - 1);
      }
      return object;
    }
  }
}

}  // namespace ssch::test
