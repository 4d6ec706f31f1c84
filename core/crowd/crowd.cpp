#include "crowd/crowd.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numbers>
#include <stdexcept>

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

void Crowd::step_range(int begin, int end, Eigen::VectorXd& x, Eigen::MatrixXd& scratch) {
  std::vector<OscState> st(3);
  for (int a = begin; a < end; ++a) {
    const StyleMix& mix = mixes_[mix_[a]];
    for (int j = 0; j < 3; ++j) st[j] = oscillators_[a][j];
    joint_signals_table(maps_, mix, st, x, scratch);
    propagate_frame(model_, feet_, x, props_[a], frames_, a, poses_[a]);
    const VdpParams p{options_.drive.lambda, options_.drive.k, mix.omega0};
    oscillators_[a] = guard_->step(oscillators_[a], {p, p, p}, options_.alpha, options_.dt);
  }
}

void Crowd::step(int threads) {
  const int n = size();
  threads = std::max(1, std::min(threads, n / 32 + 1));
  if (threads == 1) {
    Eigen::VectorXd x(model_.signal_count());
    Eigen::MatrixXd scratch(model_.signal_count(), 3);
    step_range(0, n, x, scratch);
    return;
  }
  // The avatars in chunks that the threads take in turn: on a shared machine one thread may be
  // slowed for a while, and the other then steps more chunks instead of waiting for it. Each
  // avatar's step is the same whichever thread runs it.
  constexpr int kChunk = 128;
  const int chunks = (n + kChunk - 1) / kChunk;
  std::atomic<int> next{0};
  pool_->run(threads, [this, n, chunks, &next](int) {
    Eigen::VectorXd x(model_.signal_count());
    Eigen::MatrixXd scratch(model_.signal_count(), 3);
    for (int c; (c = next.fetch_add(1, std::memory_order_relaxed)) < chunks;)
      step_range(c * kChunk, std::min(n, (c + 1) * kChunk), x, scratch);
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
