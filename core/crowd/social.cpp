#include "crowd/social.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "util/filters.h"

namespace synergy {

void couple_groups(CrowdState& s) {
  CouplingState& c = s.coupling;
  const bool any = c.on && !c.couplings.empty();
  bool active = false;
  for (size_t k = 0; k < c.couplings.size(); ++k) {
    const Coupling& cp = c.couplings[k];
    if (!c.on || s.time_s < cp.start_s) {
      c.target_v[k] = std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    active = true;
    if (cp.mode == Coupling::Mode::leader) {
      c.target_v[k] = s.oscillators[static_cast<size_t>(cp.leader)][0].v;
      c.phase_rad[k] = oc1_phase_rad(s, cp.leader);
      c.order[k] = 1;
    } else {
      // The group's mean Oc1 velocity and its Oc1 mean field R e^{i psi}, in avatar order.
      double sum = 0, re = 0, im = 0;
      for (int a = 0; a < s.size; ++a)
        if (s.social.group[static_cast<size_t>(a)] == cp.group) {
          sum += s.oscillators[static_cast<size_t>(a)][0].v;
          const double theta = oc1_phase_rad(s, a);
          re += std::cos(theta), im += std::sin(theta);
        }
      const double m = std::max(c.members[k], 1);
      c.target_v[k] = sum / m;
      c.phase_rad[k] = std::atan2(im, re);
      c.order[k] = std::hypot(re, im) / m;
    }
  }
  if (any && active && !c.since_s) {
    c.since_s = s.time_s;
    c.last_unsynced_s = s.time_s;
  }
  if (!active) c.since_s.reset();
}

void social(CrowdState& s, const SocialParams& p, int begin, int end) {
  Social& so = s.social;
  const double dt = s.dt_s;
  for (int a = begin; a < end; ++a) {
    const size_t i = static_cast<size_t>(a);
    const double cycle = s.cycle_s[i];

    // Emotion mu = g(d), latched if the rule says so, low-passed over about one cycle.
    if (so.rule[i] >= 0) {
      const EmotionRule& r = p.emotions[static_cast<size_t>(so.rule[i])];
      const double g = emotion_of_distance(s.sensed.emotion_m[i], r.threshold_m, r.ramp_m);
      so.mu_target[i] = r.latch ? std::max(so.mu_target[i], g) : g;
    }
    const double target = std::isnan(so.mu_override[i]) ? so.mu_target[i] : so.mu_override[i];
    s.mu[i] = low_pass(s.mu[i], target, p.emotion_time_constant_cycles * cycle, dt);

    // Follower: eigenfrequency from the distance to the leader.
    const int leader = so.leader[i];
    if (leader >= 0) {
      const size_t l = static_cast<size_t>(leader);
      const Eigen::Vector2d to_leader = s.position_m[l] - s.position_m[i];
      const double d = to_leader.norm();
      // dd/dt from the actual (low-passed) velocities; the feed-forward compares the speeds with
      // the scale low-passed like the velocities (same lag), then follows over one cycle.
      const double rate = d > 1e-9 ? to_leader.dot(s.velocity_m_s[l] - s.velocity_m_s[i]) / d : 0;
      so.follow_scale_lp[i] = low_pass(so.follow_scale_lp[i], so.follow_scale[i], 0.5 * cycle, dt);
      const double ff = follower_feedforward(so.follow_scale_lp[i], s.velocity_m_s[l].norm(), s.velocity_m_s[i].norm(),
                                             so.follow_ff[i], p.follower);
      so.follow_ff[i] = low_pass(so.follow_ff[i], ff, cycle, dt);
      const FollowerStep f =
          follower_control(so.follow_integral[i], d, rate, so.follow_distance_m[i], so.follow_ff[i], dt, p.follower);
      so.follow_integral[i] = f.integral;
      so.follow_scale[i] = f.omega_scale;
      const double err = std::abs(d - so.follow_distance_m[i]) / so.follow_distance_m[i];
      if (err <= 0.1) so.caught_up[i] = 1;
      if (so.caught_up[i]) so.follow_error[i] = std::max(so.follow_error[i], err);
    }

    // Oc1 coupling force (eq. 8's velocity coupling, between avatars) and the phase term.
    const CouplingState& c = s.coupling;
    double force = 0, phase_scale = 1;
    for (size_t k = 0; k < c.couplings.size(); ++k) {
      const Coupling& cp = c.couplings[k];
      if (std::isnan(c.target_v[k]) || cp.group != so.group[i] || (cp.mode == Coupling::Mode::leader && cp.leader == a))
        continue;
      force += cp.strength * (c.target_v[k] - s.oscillators[i][0].v);
      if (cp.phase_gain > 0) phase_scale += cp.phase_gain * c.order[k] * std::sin(c.phase_rad[k] - oc1_phase_rad(s, a));
    }
    so.oc1_force[i] = force;
    so.phase_scale[i] = std::max(phase_scale, 0.2);
  }
}

}  // namespace synergy
