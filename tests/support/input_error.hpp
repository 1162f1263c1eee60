// The message of the InputError a call throws, for tests that compare whole error lines.
#pragma once

#include <string>

#include "ssch/ssch.hpp"

namespace ssch::test {

/// What `call()` throws as InputError ("" if it throws none; other exceptions pass through).
template <typename Call>
std::string inputErrorOf(Call call) {
  try {
    call();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace ssch::test
