// Whole-file reads with clear errors, and atomic writes (temporary file, fsync, rename).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace synergy {

// Reads a regular file completely. Throws FileError(path, 0, reason) (util/error.h) when it does
// not exist, is a directory, cannot be read, or is larger than `max_bytes`.
std::string read_text_file(const std::string& path, std::uint64_t max_bytes = 2ull << 30);

// Writes `content` to `path` so that readers see either the old file or the complete new one:
// the data goes to a temporary file beside it, is flushed to disk, then renamed over `path`.
// Throws std::runtime_error naming the path and the reason; on failure the old file is intact
// and the temporary file removed.
void write_file_atomic(const std::string& path, std::string_view content);

// The last path component, for messages ("dir/walk.bvh" -> "walk.bvh").
std::string file_name_of(const std::string& path);

}  // namespace synergy
