// Many avatars stepped together: each has its three coupled oscillators (eq. 8), its style mix,
// its posed skeleton and its propagation state; all share the model and the phase maps.
//
// First step of the crowd runtime: avatars do not interact yet (inter-avatar coupling,
// navigation and scenarios are the interactive-crowds issue). The step is deterministic and
// gives bit-identical results for any thread count (avatars are independent; the threads take
// chunks of 128 avatars in turn, each thread with its own scratch).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "drive/guard.h"
#include "drive/oscillator.h"
#include "drive/phase_map.h"
#include "mocap/clip.h"
#include "mocap/kinematics.h"
#include "model/model.h"
#include "synthesis/propagation.h"
#include "synthesis/synthesis.h"
#include "util/worker_pool.h"

namespace synergy {

struct CrowdOptions {
  double dt = 1.0 / 120;  // simulation step, seconds
  double alpha = 0.5;     // velocity coupling of an avatar's three oscillators (eq. 8)
  DriveParameters drive;
  bool lock_feet = true;  // the legs' IK keeps feet on the floor from sliding (FootContacts::lock)
};

class Crowd {
 public:
  // `mixes`: the styles avatars may walk in (avatar a walks mixes[a % mixes.size()]); `maps`:
  // trained for the model (train_maps). Avatars start at random phases (from `seed`) on a grid
  // `spacing` units apart.
  Crowd(const Model& model, std::vector<StyleMix> mixes, const std::vector<PhaseMaps>& maps,
        int avatars, std::uint64_t seed, double spacing, const CrowdOptions& options = {});

  // Advances every avatar by one step using `threads` worker threads (>= 1).
  void step(int threads = 1);

  int size() const { return static_cast<int>(oscillators_.size()); }
  const Pose& pose(int avatar) const { return poses_[static_cast<size_t>(avatar)]; }
  const PropagationState& propagation(int avatar) const { return props_[static_cast<size_t>(avatar)]; }
  const Triple& oscillators(int avatar) const { return oscillators_[static_cast<size_t>(avatar)]; }
  // What the numerical guard did so far (drive/guard.h): resets and sub-steps.
  GuardCounts guard_counts() const { return guard_->counts(); }
  // Bytes of per-avatar state (oscillators, propagation, posed skeleton), heap included.
  std::size_t bytes_per_avatar() const;

 private:
  struct Scratch;
  void step_range(int begin, int end, Scratch& scratch);

  const Model& model_;
  FootContacts feet_;  // the feet of model_ (propagation)
  std::vector<StyleMix> mixes_;
  const std::vector<PhaseMaps>& maps_;
  CrowdOptions options_;
  std::vector<Triple> oscillators_;
  std::vector<int> mix_;
  std::vector<PropagationState> props_;
  Clip frames_;  // one "frame" per avatar: its local joint transforms (the skeleton is shared)
  std::vector<Pose> poses_;
  std::unique_ptr<WorkerPool> pool_ = std::make_unique<WorkerPool>();  // persistent workers
  std::unique_ptr<OscillatorGuard> guard_ = std::make_unique<OscillatorGuard>();
};

}  // namespace synergy
