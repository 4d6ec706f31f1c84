// Recording a simulation for export: one BVH per avatar (its scaled skeleton, the local joint
// rotations and root translation of every recorded step) and a CSV of the root paths.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "crowd/simulation.h"

namespace synergy {

class CrowdRecorder {
 public:
  // Records every `every`-th call of record(). Throws std::invalid_argument if recording
  // `frames` frames of this crowd would need more than `max_bytes`.
  CrowdRecorder(const Simulation& sim, int every, long long frames, long long max_bytes = 2ll << 30);

  // Call after each step (and once before the first, for the start frame).
  void record(const Simulation& sim);

  int frames() const { return frames_; }
  // The recorded animation of avatar a as a clip (skeleton scaled by its size, frame time =
  // every x dt).
  Clip clip(const Simulation& sim, int a) const;
  // avatar_<index>.bvh for every avatar and paths.csv (time_s, avatar, x_m, y_m, heading_rad,
  // emotion, turn) in `dir` (created if needed), each file written atomically. Throws
  // std::runtime_error naming the file on I/O failure.
  void write(const Simulation& sim, const std::string& dir) const;

 private:
  int every_, calls_ = 0, frames_ = 0, joints_ = 0;
  std::vector<Eigen::Quaterniond> rotations_;  // frame, avatar, joint
  std::vector<Eigen::Vector3d> roots_;         // frame, avatar (unscaled local translation)
  std::string csv_;
};

}  // namespace synergy
