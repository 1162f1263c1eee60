// Atomic output: write into a temporary file beside the target, then rename it over the target,
// so a reader never sees a half-written file and a failed run leaves nothing behind.
#pragma once

#include <filesystem>
#include <functional>
#include <string_view>

namespace ssch {

/// Calls `write(temporary_path)`, then renames the temporary file to `target`. If `write` throws,
/// the temporary file is removed and the exception propagates; `target` is left untouched.
void writeAtomically(const std::filesystem::path& target,
                     const std::function<void(const std::filesystem::path&)>& write);

/// Writes `content` to `target` atomically.
void writeFileAtomically(const std::filesystem::path& target, std::string_view content);

}  // namespace ssch
