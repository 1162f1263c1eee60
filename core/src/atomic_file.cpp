#include "ssch/atomic_file.hpp"

#include <fstream>
#include <random>
#include <stdexcept>
#include <system_error>

namespace ssch {

void writeAtomically(const std::filesystem::path& target,
                     const std::function<void(const std::filesystem::path&)>& write) {
  // The temporary file sits beside the target so that the rename stays within one file system.
  std::random_device entropy;
  std::filesystem::path temporary = target;
  temporary += ".tmp-" + std::to_string(entropy()) + target.extension().string();
  try {
    write(temporary);
    std::filesystem::rename(temporary, target);
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw;
  }
}

void writeFileAtomically(const std::filesystem::path& target, std::string_view content) {
  writeAtomically(target, [&](const std::filesystem::path& temporary) {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.close();
    if (!out) throw std::runtime_error(temporary.string() + ": cannot write");
  });
}

}  // namespace ssch
