// A file's extension in lower case, for choosing a format by file name: mesh readers and writers
// and the tools' inputs treat "ARM.STL" like "arm.stl".
#pragma once

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>

namespace ssch {

/// The extension of `file` with its dot, in ASCII lower case: ".stl" for "ARM.STL", ".gz" for
/// "a.tar.GZ", "" for "Makefile" and for a dot file such as ".bashrc".
inline std::string lowerExtension(const std::filesystem::path& file) {
  std::string extension = file.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

}  // namespace ssch
