#pragma once
/// Files that must survive crashes: atomic writes (temp file + fsync + rename).

#include <filesystem>
#include <string>
#include <string_view>

namespace macsi {

/// Writes bytes to path atomically: readers see the old file or the new one, never a mix.
/// Throws macsi::Error on failure, leaving any previous file untouched.
void WriteFileAtomic(const std::filesystem::path& path, std::string_view bytes);

/// Reads a whole file; throws macsi::Error naming the path when it cannot be read.
std::string ReadFile(const std::filesystem::path& path);

/// Creates a directory (and parents); throws macsi::Error with the path on failure.
void EnsureDirectory(const std::filesystem::path& dir);

}  // namespace macsi
