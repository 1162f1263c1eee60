// Opening the files a user names as input (models, trajectories, configs, URDFs, meshes). A path
// that is not a regular file is refused before it is opened: a FIFO would block the read forever,
// /dev/zero or /dev/urandom would fill the memory, and a directory reads as an empty or invalid
// file, which hides the real mistake.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

namespace ssch {

/// Throws InputError "FILE: no such file" or "FILE: not a regular file" (FILE is `file` as given),
/// or "FILE: the file is larger than N MiB" if it holds more than `max_bytes`. Returns its size.
std::uint64_t checkInputFile(const std::filesystem::path& file, std::uint64_t max_bytes);

/// checkInputFile, then the whole file; InputError "FILE: cannot open the file" or "FILE: cannot
/// read the file" if the system refuses. An empty file gives "" (callers say what was expected).
std::string readInputFile(const std::filesystem::path& file, std::uint64_t max_bytes);

}  // namespace ssch
