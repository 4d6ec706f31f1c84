#include "crowd/crowd_state.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <type_traits>

namespace synergy {

void resize(CrowdState& s, int avatars) {
  const size_t n = static_cast<size_t>(avatars);
  const double none = std::numeric_limits<double>::quiet_NaN();
  s.size = avatars;
  s.oscillators.resize(n);
  s.propagation.resize(n);
  s.poses.resize(n);
  s.scale.resize(n, 1);
  s.alpha.resize(n, 0.5);
  s.speed.resize(n, 1);
  s.omega0.resize(n, 2 * std::numbers::pi);
  s.cycle_s.resize(n, 1);
  s.style_a.resize(n, 0);
  s.style_b.resize(n, 0);
  s.mu.resize(n, 0);
  s.turn.resize(n, 0);
  s.position_m.resize(n, Eigen::Vector2d::Zero());
  s.next_position_m.resize(n, Eigen::Vector2d::Zero());
  s.velocity_m_s.resize(n, Eigen::Vector2d::Zero());
  s.heading.resize(n);
  s.speed_scale.resize(n, 1);
  s.planned_velocity_m_s.resize(n, Eigen::Vector2d::Zero());

  Goals& g = s.goals;
  g.points_m.resize(n);
  g.current_m.resize(n, Eigen::Vector2d::Zero());
  g.index.resize(n, 0);
  g.count.resize(n, 0);
  g.reached.resize(n, 0);
  g.loop.resize(n, 0);
  g.orbit_rad.resize(n, 0);
  g.straight_until_s.resize(n, -1);
  g.last_heading_rad.resize(n, 0);

  Sensed& se = s.sensed;
  se.rate_rad_s.resize(n, 0);
  se.speed.resize(n, 1);
  se.emotion_m.resize(n, 1e300);

  StepContacts& c = s.contacts;
  c.nearest_m.resize(n, 1e300);
  c.new_collisions.resize(n, 0);
  c.new_close.resize(n, 0);
  std::array<int, kContactSlots> none_yet;
  none_yet.fill(-1);
  c.partners.resize(n, none_yet);
  c.at_wall.resize(n, 0);
  c.path_m.resize(n, 0);
  c.straight_m.resize(n, 0);

  Social& so = s.social;
  so.group.resize(n, 0);
  so.rule.resize(n, -1);
  so.mu_target.resize(n, 0);
  so.mu_override.resize(n, none);
  so.leader.resize(n, -1);
  so.follow_distance_m.resize(n, 2);
  so.follow_integral.resize(n, 0);
  so.follow_scale.resize(n, 1);
  so.follow_scale_lp.resize(n, 1);
  so.follow_ff.resize(n, 1);
  so.caught_up.resize(n, 0);
  so.follow_error.resize(n, -1);
  so.oc1_force.resize(n, 0);
  so.phase_scale.resize(n, 1);
}

double oc1_phase_rad(const CrowdState& s, int a) {
  const OscState& o = s.oscillators[static_cast<size_t>(a)][0];
  return std::atan2(-o.v / s.omega0[static_cast<size_t>(a)], o.y);
}

double phase_spread(const CrowdState& s, int group) {
  double c = 0, sn = 0;
  int members = 0;
  for (int a = 0; a < s.size; ++a)
    if (s.social.group[static_cast<size_t>(a)] == group) {
      const double p = oc1_phase_rad(s, a);
      c += std::cos(p), sn += std::sin(p), ++members;
    }
  if (members < 2) return 0;
  const double mean = std::atan2(sn, c);
  double spread = 0;
  for (int a = 0; a < s.size; ++a)
    if (s.social.group[static_cast<size_t>(a)] == group)
      spread = std::max(spread, std::abs(wrap_angle(oc1_phase_rad(s, a) - mean)));
  return spread;
}

double coupled_spread(const CrowdState& s) {
  double spread = 0;
  for (const Coupling& k : s.coupling.couplings) spread = std::max(spread, phase_spread(s, k.group));
  return spread;
}

std::size_t bytes_per_avatar(const CrowdState& s) {
  std::size_t bytes = 0;
  const auto entry = [&bytes](const auto&... arrays) {
    ((bytes += sizeof(typename std::decay_t<decltype(arrays)>::value_type)), ...);
  };
  entry(s.oscillators, s.propagation, s.poses, s.scale, s.alpha, s.speed, s.omega0, s.cycle_s);
  entry(s.style_a, s.style_b, s.mu, s.turn, s.position_m, s.next_position_m, s.velocity_m_s, s.heading,
        s.speed_scale, s.planned_velocity_m_s);
  const Goals& g = s.goals;
  entry(g.points_m, g.current_m, g.index, g.count, g.reached, g.loop, g.orbit_rad, g.straight_until_s, g.last_heading_rad);
  const Sensed& se = s.sensed;
  entry(se.rate_rad_s, se.speed, se.emotion_m);
  const StepContacts& c = s.contacts;
  entry(c.nearest_m, c.new_collisions, c.new_close, c.partners, c.at_wall, c.path_m, c.straight_m);
  const Social& so = s.social;
  entry(so.group, so.rule, so.mu_target, so.mu_override, so.leader, so.follow_distance_m, so.follow_integral,
        so.follow_scale, so.follow_scale_lp, so.follow_ff, so.caught_up, so.follow_error, so.oc1_force,
        so.phase_scale);
  // The heap behind each entry: the pose's two arrays and the avatar's frame of the clip (a
  // rotation and a translation per joint), and its goals.
  const std::size_t joints = s.frames.skeleton.joints.size();
  bytes += joints * (sizeof(Eigen::Vector3d) + sizeof(Eigen::Quaterniond)) * 2;
  if (s.size > 0) {
    std::size_t points = 0;
    for (const auto& p : g.points_m) points += p.size();
    bytes += points * sizeof(Eigen::Vector2d) / static_cast<std::size_t>(s.size);
  }
  return bytes;
}

}  // namespace synergy
