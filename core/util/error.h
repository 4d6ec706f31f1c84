// The error of a file that cannot be read or parsed: thrown by read_text_file (util/file_io.h)
// for every file the program reads, and by the motion-capture parsers (mocap/error.h names it
// MocapError).
#pragma once

#include <stdexcept>
#include <string>

namespace synergy {

// A file could not be read or parsed. what() is "file:line: reason" (line omitted when 0),
// e.g. "dataset-1_walk_sad_001.bvh:87: frame 3 has 131 values, expected 132".
class FileError : public std::runtime_error {
 public:
  FileError(std::string file, int line, std::string reason);

  const std::string& file() const { return file_; }
  int line() const { return line_; }  // 1-based; 0 when the error concerns the whole file
  const std::string& reason() const { return reason_; }

 private:
  std::string file_;
  int line_;
  std::string reason_;
};

}  // namespace synergy
