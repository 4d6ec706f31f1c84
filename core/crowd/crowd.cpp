#include "crowd/crowd.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "synthesis/pose_batch.h"
#include "util/random.h"

namespace synergy {

Crowd::Crowd(const Model& model, std::vector<StyleMix> mixes, const std::vector<PhaseMaps>& maps,
             int avatars, std::uint64_t seed, double spacing, const CrowdOptions& options)
    : model_(model), feet_(foot_contacts(model)), mixes_(std::move(mixes)), maps_(maps), options_(options) {
  if (mixes_.empty() || maps_.size() != 3 || avatars < 0)
    throw std::invalid_argument("Crowd: needs at least one style mix and the 3 sources' maps");
  feet_.lock = feet_.lock && options_.lock_feet;
  const int side = std::max(1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(avatars)))));
  oscillators_.resize(static_cast<size_t>(avatars));
  mix_.resize(static_cast<size_t>(avatars));
  props_.resize(static_cast<size_t>(avatars));
  frames_.skeleton = model.skeleton;
  frames_.up_axis = model.up_axis;
  frames_.frame_time_s = options_.dt;
  frames_.resize(avatars);
  poses_.resize(static_cast<size_t>(avatars));
  for (int a = 0; a < avatars; ++a) {
    mix_[a] = a % static_cast<int>(mixes_.size());
    const double omega0 = mixes_[mix_[a]].omega0;
    // A random phase on each oscillator's cycle (the cycle samples of its maps).
    const double u = unit_random(seed, static_cast<std::uint64_t>(a));
    for (int j = 0; j < 3; ++j) {
      const PhaseMaps& p = maps_[j];
      oscillators_[a][j] = p.cycle_state(static_cast<int>(u * p.cycle_samples()) % p.cycle_samples(), omega0);
    }
    props_[a].ground = Eigen::Vector2d((a % side) * spacing, (a / side) * spacing);
    poses_[a].positions.resize(model.skeleton.joints.size());
    poses_[a].orientations.resize(model.skeleton.joints.size());
  }
}

// A thread's scratch: the joint signals of a group of avatars, the maps' outputs, the
// oscillator states and the group's pose requests.
struct Crowd::Scratch {
  explicit Scratch(int signals) : maps(signals, 3), states(3) {
    for (Eigen::VectorXd& v : x) v.resize(signals);
  }
  std::array<Eigen::VectorXd, kPoseLanes> x;
  Eigen::MatrixXd maps;
  std::vector<OscState> states;
  std::array<PoseRequest, kPoseLanes> group;
};

void Crowd::step_range(int begin, int end, Scratch& s) {
  // In groups of kPoseLanes avatars: their joint signals, then their poses at once (the same
  // numbers as one at a time: synthesis/pose_batch.h), then each one's propagation and
  // oscillators.
  for (int g = begin; g < end; g += kPoseLanes) {
    const int count = std::min(kPoseLanes, end - g);
    for (int l = 0; l < count; ++l) {
      const int a = g + l;
      for (int j = 0; j < 3; ++j) s.states[j] = oscillators_[a][j];
      joint_signals_table(maps_, mixes_[mix_[a]], s.states, s.x[l], s.maps);
      s.group[l] = {&s.x[l], props_[a].ground, props_[a].heading_rad, a, &poses_[a]};
    }
    pose_frames(model_, std::span(s.group.data(), static_cast<size_t>(count)), frames_);
    for (int a = g; a < g + count; ++a) {
      propagate_posed(model_, feet_, props_[a], frames_, a, poses_[a]);
      const VdpParams p{options_.drive.lambda, options_.drive.k, mixes_[mix_[a]].omega0};
      oscillators_[a] = guard_->step(oscillators_[a], {p, p, p}, options_.alpha, options_.dt);
    }
  }
}

void Crowd::step(int threads) {
  const int n = size();
  // The avatars in chunks that the threads take in turn: on a shared machine one thread may be
  // slowed for a while, and the other then steps more chunks instead of waiting for it. Each
  // avatar's step is the same whichever thread runs it. No more threads than chunks: a thread
  // with nothing to step would only cost its wake-up (measured: 100 avatars, one chunk, stepped
  // up to 25 % slower with a second thread woken for nothing).
  constexpr int kChunk = 128;
  const int chunks = (n + kChunk - 1) / kChunk;
  threads = std::max(1, std::min(threads, chunks));
  if (threads == 1) {
    Scratch scratch(model_.signal_count());
    step_range(0, n, scratch);
    return;
  }
  std::atomic<int> next{0};
  pool_->run(threads, [this, n, chunks, &next](int) {
    Scratch scratch(model_.signal_count());
    for (int c; (c = next.fetch_add(1, std::memory_order_relaxed)) < chunks;)
      step_range(c * kChunk, std::min(n, (c + 1) * kChunk), scratch);
  });
}

std::size_t Crowd::bytes_per_avatar() const {
  const std::size_t joints = model_.skeleton.joints.size();
  // Oscillators, style index, propagation, the pose (with its two arrays) and the avatar's
  // share of the frame arrays (a rotation and a translation per joint).
  return sizeof(Triple) + sizeof(int) + sizeof(PropagationState) + sizeof(Pose) +
         joints * (sizeof(Eigen::Vector3d) + sizeof(Eigen::Quaterniond)) * 2;
}

}  // namespace synergy
