// Whole-file writes that a crash or a full disk cannot leave half done: the content goes to a
// temp file beside the target, is fsynced and renamed over it, and the folder is fsynced. On
// failure the temp file is removed and std::runtime_error names the file and the OS error.
#pragma once

#include <filesystem>
#include <string_view>

namespace sph {

void write_file_atomically(const std::filesystem::path& path, std::string_view content);

}  // namespace sph
