// Atomic output: write into a temporary file beside the target, then rename it over the target,
// so a reader never sees a half-written file and a failed run leaves nothing behind.
#pragma once

#include <filesystem>
#include <functional>
#include <string_view>

namespace ssch {

/// Calls `write(temporary_path)`, then renames the temporary file to `target`. If `write` throws,
/// the temporary file is removed and the exception propagates; `target` is left untouched. A
/// rename that fails (the target is a directory) is an InputError naming `target` and the reason.
void writeAtomically(const std::filesystem::path& target,
                     const std::function<void(const std::filesystem::path&)>& write);

/// Writes `content` to `target` atomically. A file that cannot be created or written whole (a
/// missing folder, no permission, a full disk) is an InputError "TARGET: cannot write the file:
/// REASON": the output path is the user's input, and the tools exit with code 2.
void writeFileAtomically(const std::filesystem::path& target, std::string_view content);

}  // namespace ssch
