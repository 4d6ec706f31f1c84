#include "crowd/measure.h"

#include <algorithm>
#include <cmath>

#include "crowd/navigation.h"

namespace synergy {

namespace {

// Goals of its own to reach: not a follower's, not a looping lap's.
bool has_own_goals(const CrowdState& s, size_t a) {
  return !s.goals.points_m[a].empty() && s.social.leader[a] < 0 && !s.goals.loop[a];
}

}  // namespace

double straight_line_m(const Eigen::Vector2d& start_m, const std::vector<Eigen::Vector2d>& goals_m,
                       double goal_radius_m) {
  if (goals_m.empty()) return 0;
  double length = (goals_m.front() - start_m).norm();
  for (size_t k = 1; k < goals_m.size(); ++k) length += (goals_m[k] - goals_m[k - 1]).norm();
  return std::max(0.0, length - goal_radius_m);
}

void advance(CrowdState& s) {
  StepContacts& c = s.contacts;
  for (size_t a = 0; a < static_cast<size_t>(s.size); ++a)
    if (!s.goals.reached[a] && c.straight_m[a] > 0) c.path_m[a] += (s.next_position_m[a] - s.position_m[a]).norm();
  s.position_m.swap(s.next_position_m);
  s.time_s += s.dt_s;
  ++s.steps;
}

void measure_contacts(CrowdState& s, const UniformGrid& g, double radius_m, const std::vector<Wall>& walls, int begin,
                      int end) {
  StepContacts& c = s.contacts;
  const double c2 = s.metrics.collision_m * s.metrics.collision_m, close2 = s.metrics.close_m * s.metrics.close_m;
  const double wall2 = s.metrics.wall_contact_m * s.metrics.wall_contact_m;
  for (int a = begin; a < end; ++a) {
    const size_t i = static_cast<size_t>(a);
    const Eigen::Vector2d p = s.position_m[i];
    const std::array<int, kContactSlots> before = c.partners[i];
    std::array<int, kContactSlots> now;
    now.fill(-1);
    int n = 0, hits = 0, close_hits = 0;
    double nearest2 = 1e300;
    g.for_each_neighbour_sorted(a, radius_m, [&](int j, int k) {
      const double d2 = (g.sorted_position(k) - p).squaredNorm();
      nearest2 = std::min(nearest2, d2);
      if (j <= a || !(d2 < c2)) return;
      const bool close = d2 < close2;
      int was = -1;  // the pair's entry of the last step
      for (const int e : before)
        if (e >= 0 && e / 2 == j) was = e;
      if (was < 0) ++hits;
      if (close && !(was >= 0 && was % 2 == 1)) ++close_hits;
      if (n < kContactSlots) now[static_cast<size_t>(n++)] = 2 * j + (close ? 1 : 0);
    });
    c.nearest_m[i] = nearest2 < 1e299 ? std::sqrt(nearest2) : 1e300;
    c.new_collisions[i] = hits;
    c.new_close[i] = close_hits;
    c.partners[i] = now;
    bool at_wall = false;
    for (const Wall& w : walls) at_wall = at_wall || (nearest_point(w, p) - p).squaredNorm() < wall2;
    c.at_wall[i] = at_wall ? (c.at_wall[i] ? 1 : 2) : 0;
  }
}

void measure(CrowdState& s, double sync_threshold_rad) {
  CrowdMetricsState& m = s.metrics;
  const StepContacts& c = s.contacts;
  int total = 0, home = 0;
  for (size_t a = 0; a < static_cast<size_t>(s.size); ++a) {
    m.collisions += c.new_collisions[a];
    m.close_events += c.new_close[a];
    m.wall_contacts += c.at_wall[a] == 2;
    m.min_distance_m = std::min(m.min_distance_m, c.nearest_m[a]);
    m.max_follow_error = std::max(m.max_follow_error, s.social.follow_error[a]);
    if (has_own_goals(s, a)) ++total, home += s.goals.reached[a] != 0;
  }
  // 95 % home: home >= 0.95 total, in integers.
  if (m.home_95_s < 0 && total > 0 && 20 * home >= 19 * total) m.home_95_s = s.time_s;
  if (s.coupling.since_s && coupled_spread(s) >= sync_threshold_rad) s.coupling.last_unsynced_s = s.time_s;
}

SimulationMetrics metrics(const CrowdState& s, double sync_threshold_rad, const GuardCounts& guard) {
  SimulationMetrics m;
  m.avatars = s.size;
  m.steps = s.steps;
  m.seconds = s.time_s;
  m.collisions = s.metrics.collisions;
  m.close_events = s.metrics.close_events;
  m.wall_contacts = s.metrics.wall_contacts;
  if (s.metrics.min_distance_m < 1e299) {
    m.min_distance_m = s.metrics.min_distance_m;
    m.deepest_penetration_m = std::max(0.0, s.metrics.collision_m - s.metrics.min_distance_m);
  }
  double ratios = 0;
  int walked = 0;
  for (size_t a = 0; a < static_cast<size_t>(s.size); ++a) {
    if (has_own_goals(s, a)) ++m.goals_total;
    if (s.goals.reached[a]) ++m.goals_reached;
    if (s.goals.reached[a] && has_own_goals(s, a) && s.contacts.straight_m[a] > 0)
      ratios += s.contacts.path_m[a] / s.contacts.straight_m[a], ++walked;
  }
  if (s.metrics.home_95_s >= 0) m.home_95_s = s.metrics.home_95_s;
  if (walked > 0) m.path_ratio = ratios / walked;
  const CouplingState& c = s.coupling;
  if (c.since_s && c.last_unsynced_s && coupled_spread(s) < sync_threshold_rad)
    m.sync_cycles = (*c.last_unsynced_s + s.dt_s - *c.since_s) / c.sync_cycle_s;
  if (s.metrics.max_follow_error >= 0) m.follow_distance_error = s.metrics.max_follow_error;
  m.phase_spread_rad = c.since_s ? coupled_spread(s) : 0;
  m.guard = guard;
  return m;
}

}  // namespace synergy
