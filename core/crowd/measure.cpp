#include "crowd/measure.h"

#include <algorithm>
#include <cmath>

#include "crowd/navigation.h"

namespace synergy {

void measure(CrowdState& s, double sync_threshold_rad, bool advance) {
  if (advance) {
    s.position_m.swap(s.next_position_m);
    s.time_s += s.dt_s;
    ++s.steps;
  }
  CrowdMetricsState& m = s.metrics;
  for (size_t a = 0; a < static_cast<size_t>(s.size); ++a) {
    m.collisions += s.sensed.new_collisions[a];
    m.min_distance_m = std::min(m.min_distance_m, s.sensed.nearest_m[a]);
    m.max_follow_error = std::max(m.max_follow_error, s.social.follow_error[a]);
  }
  if (s.coupling.since_s && coupled_spread(s) >= sync_threshold_rad) s.coupling.last_unsynced_s = s.time_s;
}

SimulationMetrics metrics(const CrowdState& s, double sync_threshold_rad, const GuardCounts& guard) {
  SimulationMetrics m;
  m.avatars = s.size;
  m.steps = s.steps;
  m.seconds = s.time_s;
  m.collisions = s.metrics.collisions;
  if (s.metrics.min_distance_m < 1e299) m.min_distance_m = s.metrics.min_distance_m;
  for (size_t a = 0; a < static_cast<size_t>(s.size); ++a) {
    if (!s.goals.points_m[a].empty() && s.social.leader[a] < 0) ++m.goals_total;
    if (s.goals.reached[a]) ++m.goals_reached;
  }
  const CouplingState& c = s.coupling;
  if (c.since_s && c.last_unsynced_s && coupled_spread(s) < sync_threshold_rad)
    m.sync_cycles = (*c.last_unsynced_s + s.dt_s - *c.since_s) / c.sync_cycle_s;
  if (s.metrics.max_follow_error >= 0) m.follow_distance_error = s.metrics.max_follow_error;
  m.phase_spread_rad = c.since_s ? coupled_spread(s) : 0;
  m.guard = guard;
  return m;
}

}  // namespace synergy
