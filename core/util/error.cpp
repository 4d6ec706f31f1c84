#include "util/error.h"

namespace synergy {

namespace {
std::string compose(const std::string& file, int line, const std::string& reason) {
  std::string s = file;
  if (line > 0) s += ":" + std::to_string(line);
  s += ": " + reason;
  return s;
}
}  // namespace

FileError::FileError(std::string file, int line, std::string reason)
    : std::runtime_error(compose(file, line, reason)),
      file_(std::move(file)),
      line_(line),
      reason_(std::move(reason)) {}

}  // namespace synergy
