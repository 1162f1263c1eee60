// What the fuzz targets share: a check that stops the run with a message (libFuzzer then saves
// the input as a crash artifact; the replay runner reports the file).
#pragma once

#include <cstdio>
#include <cstdlib>

#define SSCH_FUZZ_CHECK(condition)                                                            \
  do {                                                                                        \
    if (!(condition)) {                                                                       \
      std::fprintf(stderr, "%s:%d: fuzz check failed: %s\n", __FILE__, __LINE__, #condition); \
      std::abort();                                                                           \
    }                                                                                         \
  } while (false)
