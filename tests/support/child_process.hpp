// Running a command-line tool of the project from a test: argv as given (no shell), stdout and
// stderr captured, the exit status decoded, the child's peak memory measured, a wall-clock limit.
#pragma once

#include <string>
#include <vector>

namespace ssch::test {

struct ChildResult {
  int exit_code = -1;      ///< the exit code, or -1 when the child did not exit normally
  int signal = 0;          ///< the signal that ended the child, 0 if none
  bool timed_out = false;  ///< killed after the time limit
  std::string out;         ///< everything written to stdout
  std::string err;         ///< everything written to stderr
  /// Peak resident set size of the child [KiB] (getrusage's ru_maxrss of the waited-for child).
  /// Linux counts from the exec, plus what the child shared with this process before it: keep
  /// the caller small when the figure matters.
  long max_rss_kib = 0;
};

/// Runs `argv[0]` with the arguments `argv` (argv[0] is the executable's path), with stdin from
/// /dev/null; kills it with SIGKILL after `seconds`. Throws std::runtime_error when it cannot
/// start the child at all.
ChildResult runChild(const std::vector<std::string>& argv, double seconds);

/// The whole file as bytes; empty when it cannot be read.
std::string readBytes(const std::string& file);

}  // namespace ssch::test
