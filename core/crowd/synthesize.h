// Stage 4 of a crowd step: every avatar walks one step (paper sections 3, 4.1, 4.3).
// Its style mix (eq. 9's emotion morph of its two straight styles, eq. 14's balance with the
// curved walks and the turn morph: mix_coefficients; without curved walks, a pivot of the
// stance foot turns it instead), the eigenfrequency (eq. 10, times the
// user's speed, the follower's, the coupling phase term's and the speed modulation's scales),
// the joint signals from the oscillators' phase maps (eq. 5-7), the pose (quaternions, forward
// kinematics), the stance-foot propagation over the floor (4.1), the oscillators' step (eq. 8
// with the Oc1 force of the social stage), and the root's next position and low-passed velocity.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "crowd/crowd_state.h"
#include "drive/guard.h"
#include "drive/phase_map.h"
#include "model/model.h"
#include "synthesis/blend.h"
#include "synthesis/pose_batch.h"
#include "synthesis/propagation.h"
#include "synthesis/synthesis.h"

namespace synergy {

// Coefficients (a, b, left, right) of the four mixes an avatar blends: straight styles a and b
// with emotion mu (0 = a, eq. 9), eq. 14's balance beta and the turn morph (section 4.3, -1 right
// .. 1 left), i.e. turn_mix(balanced_mix(morph(b, a, mu), L, R, beta), L, R, turn) written as
// one linear blend ca A + cb B + cl L + cr R.
std::array<double, 4> mix_coefficients(double mu, double beta, double turn);

// What the synthesis reads besides the crowd's state.
struct SynthesisContext {
  const Model& model;
  const FootContacts& feet;  // foot_contacts(model), with or without foot locking
  const std::vector<PhaseMaps>& maps;
  DriveParameters drive;
  double units_per_m = 100;
  OscillatorGuard& guard;  // every oscillator step goes through it (thread-safe counts)
  // The slowest cadence (NavigationParams::min_speed): a speed scale at or above it runs the
  // oscillators that much slower; below it the cadence stays here and the stride shortens
  // instead, x = m + a (x_walk - m) with a = speed scale / min_cadence, down to standing in the
  // style's mean posture at 0 (feet planted: the propagation holds the stance foot as ever).
  double min_cadence = 0.3;
  // Pivot turning (ours, beside the paper's eq. 14): when the crowd has no curved walks to morph
  // toward (StyleTable::pivots), the turn command yaws the held stance foot instead, turn x this
  // rate (NavigationParams::max_turn_rate_rad_s, the rate the heading controller asks of a full
  // turn: 0.5 rad/s, about 15 degrees a step at the bundled styles' cadence). The figure turns
  // about the ball of the stance foot (synthesis/propagation.h), as a walker pivots.
  double pivot_rate_rad_s = 0.5;
};

// A thread's working memory: its last blends of the style mixes (blend.h), the joint signals
// and pose requests of a group of avatars posed at once (pose_batch.h), the maps' outputs. No
// allocation once sized.
struct alignas(64) SynthesisScratch {
  BlendCache blends;
  std::array<Eigen::VectorXd, kPoseLanes> signals;
  std::array<PoseRequest, kPoseLanes> group;
  Eigen::MatrixXd maps;
  std::vector<OscState> states = std::vector<OscState>(3);
  // Sizes the buffers for `model`'s signals (a no-op once they have the size).
  void fit(const Model& model, const StyleMix& any_mix);
};

// One step of the avatars in [begin, end), in groups of kPoseLanes.
void synthesize(CrowdState& s, const SynthesisContext& c, SynthesisScratch& scratch, int begin, int end);

// The poses of the avatars in [begin, end) at their present state, without a step: each figure
// posed from its oscillators' present phase and placed at its floor position and heading as
// its next step would place it. Only poses and frames change (the propagation runs on a copy),
// so the steps after it are exactly as without it. Simulation poses the start this way.
void pose_in_place(CrowdState& s, const SynthesisContext& c, SynthesisScratch& scratch, int begin, int end);

}  // namespace synergy
