// Typed errors of the motion-capture layer.
#pragma once

#include <stdexcept>

#include "util/error.h"

namespace synergy {

// A motion-capture file could not be read or parsed: the readers' FileError (util/error.h), so
// that one catch takes both a malformed clip and a file that cannot be read at all.
// what() is "file:line: reason" (line omitted when 0),
// e.g. "dataset-1_walk_sad_001.bvh:87: frame 3 has 131 values, expected 132".
using MocapError = FileError;

// The data was read but cannot be used for the requested analysis (e.g. no feet found).
class AnalysisError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace synergy
