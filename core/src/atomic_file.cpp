#include "ssch/atomic_file.hpp"

#include <cerrno>
#include <fstream>
#include <random>
#include <system_error>

#include "ssch/ssch.hpp"

namespace ssch {
namespace {

/// The output error for `target`: the path the user named, not the temporary file's.
InputError cannotWrite(const std::filesystem::path& target, int error) {
  const std::string why = error != 0 ? std::generic_category().message(error) : "write failed";
  return InputError(target.string() + ": cannot write the file: " + why);
}

}  // namespace

void writeAtomically(const std::filesystem::path& target,
                     const std::function<void(const std::filesystem::path&)>& write) {
  // The temporary file sits beside the target so that the rename stays within one file system.
  std::random_device entropy;
  std::filesystem::path temporary = target;
  temporary += ".tmp-" + std::to_string(entropy()) + target.extension().string();
  try {
    write(temporary);
    std::error_code error;
    std::filesystem::rename(temporary, target, error);
    if (error) throw cannotWrite(target, error.value());  // e.g. the target is a directory
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw;
  }
}

void writeFileAtomically(const std::filesystem::path& target, std::string_view content) {
  writeAtomically(target, [&](const std::filesystem::path& temporary) {
    errno = 0;  // the stream keeps no reason; the failing open, write or close leaves it in errno
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw cannotWrite(target, errno);
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.close();  // flushes: a full disk shows here at the latest
    if (!out) throw cannotWrite(target, errno);
  });
}

}  // namespace ssch
