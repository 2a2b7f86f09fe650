#pragma once
// Output files are written atomically: the content goes to a temporary file in the same
// directory, which is then renamed over the target. A failed run never leaves a half-written
// report, and an existing file is replaced only by a complete new one.
#include <filesystem>
#include <string_view>

namespace fqcheck {

// Creates missing parent directories. Throws std::runtime_error naming the path on failure
// (the temporary file is removed).
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

}  // namespace fqcheck
