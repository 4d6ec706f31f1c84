// The typed errors every module shares: FileError for a file that cannot be read or parsed
// (read_text_file, the motion-capture parsers: mocap/error.h names it MocapError), FieldError for
// a field of a JSON file that holds what it must not (model and scenario files, util/json_fields.h),
// and Cancelled for work its progress callback stopped. number_text prints numbers for messages.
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

// A field of a JSON file is wrong. what() is "file: field: reason" (field omitted when the error
// concerns the whole document), or "file:line: reason" when the text is not JSON at all; the
// reason says what was expected and what was found, e.g.
// "crossing.json: avatars[3].scale: expected a number in 0.2 .. 5, found 7000". ModelError and
// ScenarioError are FieldErrors.
class FieldError : public std::runtime_error {
 public:
  FieldError(std::string file, std::string field, std::string reason);
  FieldError(std::string file, int line, std::string field, std::string reason);

  const std::string& file() const { return file_; }
  int line() const { return line_; }  // 1-based; 0 unless the text is not JSON
  const std::string& field() const { return field_; }  // "avatars[3].scale"; "" for the whole file
  const std::string& reason() const { return reason_; }

 private:
  std::string file_;
  int line_;
  std::string field_;
  std::string reason_;
};

// Long work (learning, fitting) stopped because its progress callback returned false. what() is
// "cancelled". Not an error: front ends catch it by type and say the work was cancelled.
class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("cancelled") {}
};

// A number as a person writes it, for messages: the shortest text that reads back as the same
// double, in fixed notation from 1e-4 to 1e7, exponents without padding
// (7, 0.5, -0.25, 7000, 0.0001, 5e-5, 1e7, 12345678, 1e300; "nan", "inf", "-inf").
std::string number_text(double v);

}  // namespace synergy
