#include "crowd/synthesize.h"

#include <algorithm>
#include <cmath>

#include "synthesis/blend.h"
#include "util/filters.h"

namespace synergy {

std::array<double, 4> mix_coefficients(double mu, double beta, double turn) {
  turn = std::clamp(turn, -1.0, 1.0);
  beta = std::clamp(beta, -1.0, 1.0);
  const double keep = 1 - std::abs(turn);  // share of the balanced mix
  std::array<double, 4> c = {keep * 0.75 * (1 - mu), keep * 0.75 * mu, keep * (1 + beta) / 8, keep * (1 - beta) / 8};
  if (turn >= 0)
    c[2] += turn;
  else
    c[3] -= turn;
  return c;
}

void SynthesisScratch::fit(const Model& model, const StyleMix& any_mix) {
  if (signals[0].size() == model.signal_count()) return;
  for (Eigen::VectorXd& x : signals) x.resize(model.signal_count());
  maps.resize(model.signal_count(), 3);
  blends.fit(any_mix);
}

namespace {

// The joint signals of avatars [g, g + count) into the scratch and their pose requests, and each
// one's propagation its mix's direction of travel; writes omega0 and cycle_s only when `step`
// (the start pose leaves them as they are).
void group_signals(CrowdState& s, const SynthesisContext& c, SynthesisScratch& sc, int g, int count, bool step) {
  const StyleTable& st = s.styles;
  const auto at = [](int k) { return static_cast<size_t>(k); };
  // Without curved walks (StyleTable::pivots) the turn is a yaw of the stance foot instead of
  // a morph: the mix is the emotion's alone, and L and R stand in with weight 0.
  const bool pivots = st.pivots();
  const size_t il = pivots ? 0 : at(st.left), ir = pivots ? 0 : at(st.right);
  const StyleMix& L = st.mixes[il];
  const StyleMix& R = st.mixes[ir];
  for (int l = 0; l < count; ++l) {
    const size_t i = at(g + l);
    const size_t ia = at(s.style_a[i]), ib = at(s.style_b[i]);
    const StyleMix& A = st.mixes[ia];
    const StyleMix& B = st.mixes[ib];
    const double mu = s.mu[i];
    const double beta = (1 - mu) * st.beta[ia] + mu * st.beta[ib];
    const std::array<double, 4> k =
        pivots ? std::array<double, 4>{1 - mu, mu, 0, 0} : mix_coefficients(mu, beta, s.turn[i]);
    StyleMix& mix = sc.blends.get(static_cast<int>(ia), static_cast<int>(ib), k,
                                  [&](StyleMix& out) { blend_mixes(A, B, L, R, k, out); });
    const double omega_mix = k[0] * A.omega0 + k[1] * B.omega0 + k[2] * L.omega0 + k[3] * R.omega0;
    const double period_mix = k[0] * st.period_s[ia] + k[1] * st.period_s[ib] + k[2] * st.period_s[il] +
                              k[3] * st.period_s[ir];
    // Below the slowest cadence the stride shortens instead (SynthesisContext::min_cadence).
    const double pace = s.speed_scale[i];
    const double cadence = pace < c.min_cadence ? c.min_cadence : pace;
    if (pivots) {
      // The turn asked for, less the emotion mix's own drift at the current cadence and stride.
      const double stride = pace < c.min_cadence ? std::max(pace, 0.0) / c.min_cadence : 1.0;
      const double drift = stride * ((1 - mu) * st.drift_rad[ia] + mu * st.drift_rad[ib]) / s.cycle_s[i];
      s.propagation[i].pivot_rad = (std::clamp(s.turn[i], -1.0, 1.0) * c.pivot_rate_rad_s - drift) * s.dt_s;
    }
    const double omega = omega_mix * s.speed[i] * s.social.follow_scale[i] * s.social.phase_scale[i] * cadence;
    mix.omega0 = omega;  // the maps' input scale for this avatar (not part of the blend's key)
    if (step) {
      s.omega0[i] = omega;
      s.cycle_s[i] = period_mix * omega_mix / omega;
    }
    s.propagation[i].travel = mix.travel;
    for (size_t j = 0; j < 3; ++j) sc.states[j] = s.oscillators[i][j];
    joint_signals_table(c.maps, mix, sc.states, sc.signals[at(l)], sc.maps);
    if (pace < c.min_cadence) {
      const double stride = std::max(pace, 0.0) / c.min_cadence;
      Eigen::VectorXd& x = sc.signals[at(l)];
      x = mix.means + stride * (x - mix.means);
    }
    sc.group[at(l)] = {&sc.signals[at(l)], s.propagation[i].ground, s.propagation[i].heading_rad, g + l, &s.poses[i]};
  }
}

void scale_pose(Pose& pose, double k) {
  if (k != 1)
    for (auto& q : pose.positions) q *= k;
}

}  // namespace

void synthesize(CrowdState& s, const SynthesisContext& c, SynthesisScratch& sc, int begin, int end) {
  const auto at = [](int k) { return static_cast<size_t>(k); };
  for (int g = begin; g < end; g += kPoseLanes) {
    const int count = std::min(kPoseLanes, end - g);
    group_signals(s, c, sc, g, count, true);
    // Their poses at once (the same numbers as one at a time: synthesis/pose_batch.h).
    pose_frames(c.model, std::span(sc.group.data(), at(count)), s.frames);
    // Each one's propagation, oscillators and motion.
    for (int a = g; a < g + count; ++a) {
      const size_t i = at(a);
      propagate_posed(c.model, c.feet, s.propagation[i], s.frames, a, s.poses[i]);
      const double k = s.scale[i];
      scale_pose(s.poses[i], k);
      const VdpParams vp{c.drive.lambda, c.drive.k, s.omega0[i]};
      s.oscillators[i] = c.guard.step(s.oscillators[i], {vp, vp, vp}, s.alpha[i], s.dt_s, {s.social.oc1_force[i], 0, 0});
      // Root on the floor in metres, and its velocity low-passed over half a cycle (eq. 13 uses
      // the avatars' actual motion; the low-pass removes most of the sway within a step).
      const Eigen::Vector2d next = s.propagation[i].ground * k / c.units_per_m;
      const Eigen::Vector2d v = (next - s.position_m[i]) / s.dt_s;
      s.next_position_m[i] = next;
      s.velocity_m_s[i] = low_pass<Eigen::Vector2d>(s.velocity_m_s[i], v, 0.5 * s.cycle_s[i], s.dt_s);
    }
  }
}

void pose_in_place(CrowdState& s, const SynthesisContext& c, SynthesisScratch& sc, int begin, int end) {
  for (int g = begin; g < end; g += kPoseLanes) {
    const int count = std::min(kPoseLanes, end - g);
    group_signals(s, c, sc, g, count, false);
    pose_frames(c.model, std::span(sc.group.data(), static_cast<size_t>(count)), s.frames);
    for (int a = g; a < g + count; ++a) {
      const size_t i = static_cast<size_t>(a);
      PropagationState copy = s.propagation[i];
      propagate_posed(c.model, c.feet, copy, s.frames, a, s.poses[i]);
      scale_pose(s.poses[i], s.scale[i]);
    }
  }
}

}  // namespace synergy
