#include "crowd/sense.h"

#include <algorithm>
#include <cmath>

namespace synergy {

void build_neighbour_grid(const CrowdState& s, double radius_m, NeighbourGrid& g, bool with_plans) {
  g.grid.build(s.position_m, radius_m);
  const size_t n = static_cast<size_t>(s.size);
  g.sorted_velocity_m_s.resize(n);
  for (size_t k = 0; k < n; ++k) g.sorted_velocity_m_s[k] = s.velocity_m_s[static_cast<size_t>(g.grid.order()[k])];
  g.sorted_planned_m_s.resize(with_plans ? n : 0);
  if (with_plans)
    for (size_t k = 0; k < n; ++k) g.sorted_planned_m_s[k] = s.planned_velocity_m_s[static_cast<size_t>(g.grid.order()[k])];
}

void sense(CrowdState& s, const NeighbourGrid& g, const NavigationParams& nav, const std::vector<EmotionRule>& emotions,
           int begin, int end) {
  const double radius = nav.neighbour_radius_m;
  const bool heading_terms = nav.mode == Navigation::heading;
  Sensed& out = s.sensed;
  for (int a = begin; a < end; ++a) {
    const size_t i = static_cast<size_t>(a);
    if (!senses_now(s, a)) continue;
    const Eigen::Vector2d p = s.position_m[i];
    const int rule = s.social.rule[i];
    const bool other_groups = rule >= 0 && emotions[static_cast<size_t>(rule)].other_groups_only;
    double nearest_for_emotion = 1e300;
    if (!heading_terms) {
      g.grid.for_each_neighbour_sorted(a, radius, [&](int j, int k) {
        if (!other_groups || s.social.group[static_cast<size_t>(j)] != s.social.group[i])
          nearest_for_emotion = std::min(nearest_for_emotion, (g.grid.sorted_position(k) - p).norm());
      });
      out.emotion_m[i] = nearest_for_emotion;
      continue;
    }
    const double phi = s.heading[i].desired_rad;
    const Eigen::Vector2d hv(std::cos(phi), std::sin(phi));  // once, not per neighbour
    const Eigen::Vector2d vi = s.velocity_m_s[i];
    const double vn = vi.norm();
    // Speed modulation looks along the motion (the desired heading while it hardly moves).
    const Eigen::Vector2d walk = vn > 0.05 ? Eigen::Vector2d(vi / vn) : hv;
    double rate = 0, speed = 1;
    double strongest_pcoll = 0;
    g.grid.for_each_neighbour_sorted(a, radius, [&](int j, int k) {
      const Eigen::Vector2d& pj = g.grid.sorted_position(k);
      const Eigen::Vector2d& vj = g.sorted_velocity_m_s[static_cast<size_t>(k)];
      const Eigen::Vector2d d = pj - p;
      const double dist = d.norm();
      if (!other_groups || s.social.group[static_cast<size_t>(j)] != s.social.group[i])
        nearest_for_emotion = std::min(nearest_for_emotion, dist);
      const Eigen::Vector2d vr = vj - vi;
      rate += nav.avoid_gain *
              h_avoid(hv, d, dist, dist, nav, nav.avoid_clearance_m, nav.reciprocal_sides ? &vr : nullptr);
      const double hp = h_pcoll(hv, p, vi, pj, vj, nav, nav.avoid_clearance_m, nav.reciprocal_sides);
      if (!nav.strongest_pcoll_only) {
        rate += nav.pcoll_gain * hp;
      } else if (std::abs(hp) > std::abs(strongest_pcoll)) {
        strongest_pcoll = hp;
      }
      if (nav.speed_control) speed = std::min(speed, speed_for_obstacle_ahead(walk, d, vr, nav, j < a));
    });
    out.rate_rad_s[i] = rate + nav.pcoll_gain * strongest_pcoll;
    out.speed[i] = speed;
    out.emotion_m[i] = nearest_for_emotion;
  }
}

}  // namespace synergy
