// The process's CPU time, for tests that relate progress reports to the work done: unlike wall
// time it does not count the time the shared test machine gives to others.
#pragma once

#include <ctime>

namespace ssch::test {

inline double processCpuSeconds() {
  timespec now{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

}  // namespace ssch::test
