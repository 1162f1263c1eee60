// What the command-line tools share: number lists, option validators, and the one-line error
// convention (exit code 2 for bad input).
#pragma once

#include <CLI/CLI.hpp>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
#include <new>
#include <sstream>
#include <string>
#include <vector>

#include <sys/stat.h>

#include "ssch/number_text.hpp"
#include "ssch/ssch.hpp"
#include "ssch/utf8.hpp"

namespace ssch::cli {

/// Parses "1,2.5,-3" into exactly `expected` finite numbers; throws InputError naming `option`.
inline std::vector<double> parseNumberList(const std::string& text, std::size_t expected,
                                           const std::string& option) {
  std::vector<double> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const std::optional<double> value = parseDouble(item);
    if (!value || !std::isfinite(*value)) {
      throw InputError(option + ": '" + item + "' is not a finite number");
    }
    values.push_back(*value);
  }
  // getline gives no empty item after a last comma: "0,0," would read as "0,0".
  if (!text.empty() && text.back() == ',') {
    throw InputError(option + ": '' is not a finite number (after the last comma)");
  }
  if (values.size() != expected) {
    throw InputError(option + ": expected " + std::to_string(expected) +
                     " values (one per independent joint), got " + std::to_string(values.size()));
  }
  return values;
}

/// A validator for finite numbers >= 0 (or > 0) with a short message.
inline CLI::Validator finiteAtLeastZero(bool strictly_positive = false) {
  return CLI::Validator(
      [strictly_positive](std::string& text) -> std::string {
        const std::optional<double> value = parseDouble(text);
        const bool ok =
            value && std::isfinite(*value) && (strictly_positive ? *value > 0.0 : *value >= 0.0);
        return ok ? ""
                  : std::string("expected a finite number ") +
                        (strictly_positive ? "> 0" : ">= 0") + ", got '" + text + "'";
      },
      strictly_positive ? "POSITIVE" : "NONNEGATIVE");
}

/// A validator for decimal integers 0..2^64-1 with a short message. CLI11 reads "-1" into an
/// unsigned option as 2^64-1 and clamps "1e30" there: a --budget-flops of -1 was an unlimited
/// real-time budget.
inline CLI::Validator unsignedInteger() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        std::uint64_t value = 0;
        const char* end = text.data() + text.size();
        const auto [stop, error] = std::from_chars(text.data(), end, value);
        const bool ok = !text.empty() && error == std::errc() && stop == end;
        return ok ? "" : "expected an integer from 0 to 18446744073709551615, got '" + text + "'";
      },
      "UINT64");
}

/// "PROGRAM: MESSAGE\n" with every control character of the message escaped (\n, \r, \t, \xHH),
/// and every byte that is not part of well-formed UTF-8 as \xHH, so that an error is always
/// exactly one readable line, even when it quotes hostile input (a JSON name with a newline, a
/// binary CSV header, a Latin-1 file name).
inline std::string errorLine(const char* program, const std::string& message) {
  static const char* const kHex = "0123456789abcdef";
  std::string line = std::string(program) + ": ";
  for (std::size_t i = 0; i < message.size();) {
    const std::size_t length = utf8SequenceLength(message, i);
    if (length > 1) {  // a multi-byte character: kept as it is
      line.append(message, i, length);
      i += length;
      continue;
    }
    const auto u = static_cast<unsigned char>(message[i++]);
    if (u == '\n') {
      line += "\\n";
    } else if (u == '\r') {
      line += "\\r";
    } else if (u == '\t') {
      line += "\\t";
    } else if (u < 0x20 || u == 0x7f || length == 0) {
      line += "\\x";
      line += kHex[u >> 4];
      line += kHex[u & 15];
    } else {
      line += static_cast<char>(u);
    }
  }
  return line + "\n";
}

/// A file named on the command line, and the option (or argument) that named it.
struct NamedPath {
  std::string option;
  std::string path;  ///< empty: not given
};

/// What identifies the file at `path`: an existing file by its device and inode (so the same file
/// through links or another spelling is one), a file not there yet by its absolute path.
inline std::string fileIdentity(const std::string& path) {
  struct stat info {};
  if (::stat(path.c_str(), &info) == 0) {
    return "inode " + std::to_string(info.st_dev) + ":" + std::to_string(info.st_ino);
  }
  std::error_code error;
  const std::filesystem::path absolute = std::filesystem::weakly_canonical(path, error);
  return "path " + (error ? path : absolute.string());
}

/// Refuses an output that names an input or an earlier output, before any work: the run would
/// overwrite its own input (`ssch-fit box.stl -o box.stl` replaced the mesh with the model) or
/// one of its outputs with another. Each path is looked up once (a model of 100 bodies has
/// thousands of --export-swept files).
inline void checkOutputsApart(const std::vector<NamedPath>& inputs,
                              const std::vector<NamedPath>& outputs) {
  std::map<std::string, const NamedPath*> input_of;
  for (const NamedPath& in : inputs) {
    if (!in.path.empty()) input_of.emplace(fileIdentity(in.path), &in);
  }
  std::map<std::string, const NamedPath*> output_of;
  for (const NamedPath& out : outputs) {
    if (out.path.empty()) continue;
    const std::string identity = fileIdentity(out.path);
    if (const auto in = input_of.find(identity); in != input_of.end()) {
      throw InputError(out.path + ": the output of " + out.option + " is also the input " +
                       in->second->option + " (" + in->second->path + ")");
    }
    if (const auto [earlier, fresh] = output_of.emplace(identity, &out); !fresh) {
      throw InputError(out.path + ": given as the output of both " + earlier->second->option +
                       " and " + out.option);
    }
  }
}

/// Creates the folder `dir` of an output option (and its parents) if missing. Throws InputError
/// naming it when that fails (a file in the way, no permission), where std::filesystem would
/// throw an error that names no option and ends the tool with code 1.
inline void createFolder(const std::string& dir) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) throw InputError(dir + ": cannot create the folder: " + error.message());
}

/// Parses the command line; on a usage error prints one line and returns 2, on --help prints the
/// help and returns 0; returns -1 when the program should go on.
inline int parseCommandLine(CLI::App& app, int argc, char** argv, const char* program) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << errorLine(program, std::string(e.what()) + " (see --help)");
    return 2;
  }
  return -1;
}

/// Runs the tool's work and maps what escapes it to one line on stderr and the exit code: bad
/// input (InputError) is 2, anything else 1 (a failure that is not the input's fault).
template <class Work>
int exitCodeOf(const char* program, Work&& work) {
  // A file-size limit (ulimit -f) would kill the process with SIGXFSZ in the middle of a write
  // and leave the temporary file; ignored, the write fails with EFBIG, which the checked writer
  // reports in one line, removing the temporary file (atomic_file.hpp).
  std::signal(SIGXFSZ, SIG_IGN);
  try {
    const int code = work();
    // The summary and the decision are the run's output too: on a full disk or /dev/full they
    // were lost with exit code 0.
    if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
      std::cerr << errorLine(program,
                             std::string("standard output: cannot write: ") + std::strerror(errno));
      return 2;
    }
    return code;
  } catch (const InputError& e) {
    std::cerr << errorLine(program, e.what());
    return 2;
  } catch (const std::bad_alloc&) {  // its what() is "std::bad_alloc"
    std::cerr << errorLine(program, "out of memory");
    return 1;
  } catch (const std::exception& e) {
    std::cerr << errorLine(program, e.what());
    return 1;
  }
}

}  // namespace ssch::cli
