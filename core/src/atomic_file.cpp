#include "ssch/atomic_file.hpp"

#include <cerrno>
#include <fstream>
#include <random>
#include <system_error>

#include "ssch/ssch.hpp"

namespace ssch {
namespace {

namespace fs = std::filesystem;

/// The output error for `target`: the path the user named, not the temporary file's.
InputError cannotWrite(const fs::path& target, int error) {
  const std::string why = error != 0 ? std::generic_category().message(error) : "write failed";
  return InputError(target.string() + ": cannot write the file: " + why);
}

/// Writes `content` into `file` whole, or throws cannotWrite naming `target`.
void writeWhole(const fs::path& file, std::string_view content, const fs::path& target) {
  errno = 0;  // the stream keeps no reason; the failing open, write or close leaves it in errno
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) throw cannotWrite(target, errno);
  out.write(content.data(), static_cast<std::streamsize>(content.size()));
  out.close();  // flushes: a full disk shows here at the latest
  if (!out) throw cannotWrite(target, errno);
}

/// The file at the end of `target`'s chain of symbolic links (`target` itself if it is none). A
/// relative link is read from the folder of the link.
fs::path followLinks(const fs::path& target) {
  constexpr int kMostLinks = 40;  // as the kernel's own limit (ELOOP)
  fs::path path = target;
  for (int hop = 0; hop < kMostLinks; ++hop) {
    std::error_code error;
    if (!fs::is_symlink(fs::symlink_status(path, error))) break;
    const fs::path next = fs::read_symlink(path, error);
    if (error) break;
    path = next.is_absolute() ? next : path.parent_path() / next;
  }
  return path;
}

/// Where content for `target` goes: the file its links lead to, or (`stream`) the target itself.
struct Destination {
  fs::path path;
  bool stream = false;
};

Destination destinationOf(const fs::path& target) {
  std::error_code error;
  const fs::file_status status = fs::status(target, error);  // through any links
  switch (status.type()) {
    case fs::file_type::not_found:
    case fs::file_type::regular:
      return {followLinks(target), false};
    case fs::file_type::directory:
      throw cannotWrite(target, EISDIR);
    case fs::file_type::block:
      throw InputError(target.string() + ": cannot write the file: it is a block device");
    case fs::file_type::character:
    case fs::file_type::fifo:
    case fs::file_type::socket:
      return {target, true};
    default:  // a loop of links, a folder that cannot be searched, ...
      throw cannotWrite(target, error.value());
  }
}

/// A new temporary file's name beside `destination`, so that the rename stays within one file
/// system.
fs::path temporaryBeside(const fs::path& destination) {
  std::random_device entropy;
  fs::path temporary = destination;
  temporary += ".tmp-" + std::to_string(entropy()) + destination.extension().string();
  return temporary;
}

}  // namespace

OutputFiles::~OutputFiles() {
  for (const Staged& staged : staged_) {
    std::error_code ignored;
    if (!staged.temporary.empty()) fs::remove(staged.temporary, ignored);
  }
}

void OutputFiles::probe(const fs::path& target) {
  const Destination destination = destinationOf(target);
  if (destination.stream) return;
  const fs::path temporary = temporaryBeside(destination.path);
  writeWhole(temporary, "", target);
  std::error_code ignored;
  fs::remove(temporary, ignored);
}

void OutputFiles::stage(const fs::path& target, std::string_view content) {
  const Destination destination = destinationOf(target);
  if (destination.stream) {
    staged_.push_back({target, {}, target, true, std::string(content)});
    return;
  }
  const fs::path temporary = temporaryBeside(destination.path);
  try {
    writeWhole(temporary, content, target);
  } catch (...) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw;
  }
  staged_.push_back({target, temporary, destination.path, false, {}});
}

void OutputFiles::commit() {
  for (Staged& staged : staged_) {
    if (staged.stream) continue;
    std::error_code error;
    fs::rename(staged.temporary, staged.destination, error);
    if (error) throw cannotWrite(staged.target, error.value());
    staged.temporary.clear();
  }
  for (const Staged& staged : staged_) {
    if (staged.stream) writeWhole(staged.target, staged.stream_content, staged.target);
  }
  staged_.clear();
}

void writeFileAtomically(const fs::path& target, std::string_view content) {
  OutputFiles output;
  output.stage(target, content);
  output.commit();
}

}  // namespace ssch
