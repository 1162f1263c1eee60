// A private temporary folder: made with mkdtemp under TMPDIR (mode 0700, a name nobody can
// guess), and removed with everything in it when the object goes away, also on an error. Used for
// files that only this process reads back (ssch-check's plot data, the fuzz targets' inputs).
#pragma once

#include <stdlib.h>

#include <cerrno>
#include <filesystem>
#include <string>
#include <system_error>

namespace ssch {

class PrivateFolder {
 public:
  /// A fresh folder PREFIX-XXXXXX; throws std::system_error if it cannot be made.
  explicit PrivateFolder(const std::string& prefix) {
    std::string name = (std::filesystem::temp_directory_path() / (prefix + "-XXXXXX")).string();
    if (::mkdtemp(name.data()) == nullptr) {
      throw std::system_error(errno, std::generic_category(), "mkdtemp " + name);
    }
    path_ = name;
  }
  ~PrivateFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  PrivateFolder(const PrivateFolder&) = delete;
  PrivateFolder& operator=(const PrivateFolder&) = delete;

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace ssch
