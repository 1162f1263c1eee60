// Atomic output: write into a temporary file beside the target, then rename it over the target,
// so a reader never sees a half-written file and a failed run leaves nothing behind.
//
// What the target names decides how it is written:
//  - a regular file, or nothing yet: atomically, as above;
//  - a symbolic link: atomically, onto the file the link names (the link stays a link, and a
//    link that dangles makes the file it names);
//  - a stream (a character device such as /dev/null, a FIFO, /dev/stdout): written straight
//    into it, since there is no file to replace, and a rename would put a regular file where the
//    device or the FIFO was;
//  - a directory or a block device: refused before anything is written.
// A run with several outputs stages them all (OutputFiles) and renames them together at its end,
// so an output that fails leaves none of the others behind either.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace ssch {

/// Outputs written as one. stage() writes each to its temporary file at once; commit() renames
/// them all onto their targets, and writes the streams among them. Until commit(), no target has
/// changed, and destroying the set removes every temporary file. Errors are InputErrors naming
/// the target the user gave: "TARGET: cannot write the file: REASON" (the tools exit with code 2).
class OutputFiles {
 public:
  OutputFiles() = default;
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;
  ~OutputFiles();

  /// Writes `content` to a temporary file beside where `target` leads (a stream's content is held
  /// until commit). A file that cannot be created or written whole (a missing folder, no
  /// permission, a full disk), a directory or a block device is an InputError.
  void stage(const std::filesystem::path& target, std::string_view content);

  /// Fails as stage() would for `target` (a missing folder, no permission, a directory, a block
  /// device), without staging anything: for a run to check its outputs before its long work.
  static void probe(const std::filesystem::path& target);

  /// Renames every staged file onto its target, then writes the streams. A rename that fails
  /// still leaves the outputs renamed before it in place.
  void commit();

 private:
  struct Staged {
    std::filesystem::path target;       ///< as the user named it, for messages
    std::filesystem::path temporary;    ///< empty for a stream, and once renamed
    std::filesystem::path destination;  ///< where the links from `target` lead
    bool stream = false;
    std::string stream_content;  ///< what a stream receives at commit
  };
  std::vector<Staged> staged_;
};

/// Writes `content` to `target` as one OutputFiles of a single file.
void writeFileAtomically(const std::filesystem::path& target, std::string_view content);

}  // namespace ssch
