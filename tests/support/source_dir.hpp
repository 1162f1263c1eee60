// Where the tests find the repository's files (data/, tests/bad_inputs/, ../shared/robots): the
// SSCH_SOURCE_DIR environment variable, which ctest sets, or else the source tree the test was
// built from (SSCH_SOURCE_DIR_FALLBACK, set for every test in tests/CMakeLists.txt), so that a
// test binary run by hand finds them too.
#pragma once

#include <cstdlib>
#include <filesystem>

#ifndef SSCH_SOURCE_DIR_FALLBACK
#error "SSCH_SOURCE_DIR_FALLBACK must name the source tree"
#endif

namespace ssch::test {

inline std::filesystem::path sourceDir() {
  const char* root = std::getenv("SSCH_SOURCE_DIR");
  return root != nullptr ? std::filesystem::path(root)
                         : std::filesystem::path(SSCH_SOURCE_DIR_FALLBACK);
}

}  // namespace ssch::test
