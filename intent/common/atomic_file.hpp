#pragma once
// Files are written to a temporary name beside the target and renamed, so an
// interrupted run never leaves a half-written output under the target's name.

#include <string>
#include <string_view>

namespace intent {

/// Writes `bytes` to `path`: to a temporary file in the same directory, flushed
/// to disk, then renamed over `path`. On any failure (directory missing or
/// read-only, disk full) the temporary file is removed, `path` is untouched, and
/// intent::Error is thrown naming `path` and the system's reason. Temporary
/// files of `path` left by processes that were killed mid-write are removed.
void write_file_atomic(const std::string& path, std::string_view bytes);

/// Reads the whole file at `path`; throws intent::Error naming it on failure.
std::string read_file(const std::string& path);

}  // namespace intent
