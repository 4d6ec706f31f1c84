// Stage 5 of a crowd step: the step is done (the roots move to their new positions, the clock
// advances) and the running metrics take it in; SimulationMetrics is what `synergy simulate`
// prints (docs/scenarios.md).
#pragma once

#include <optional>

#include "crowd/crowd_state.h"
#include "drive/guard.h"

namespace synergy {

struct SimulationMetrics {
  int avatars = 0;
  long long steps = 0;
  double seconds = 0;           // simulated time
  long long collisions = 0;     // times two roots came closer than collision_m (pair events)
  std::optional<double> min_distance_m;  // closest two roots ever were (within the search radius)
  int goals_reached = 0;        // avatars that reached their last goal
  int goals_total = 0;          // avatars with goals (followers not counted)
  // Gait cycles from the coupling's switch-on until the Oc1 phase spread of the coupled groups
  // stayed below the threshold; empty without coupling or while not (yet) synchronised.
  std::optional<double> sync_cycles;
  // Followers: the largest |d - d_set| / d_set after first coming within 10 % of d_set.
  std::optional<double> follow_distance_error;
  double phase_spread_rad = 0;  // now, over the coupled groups (0 without coupling)
  GuardCounts guard;            // oscillator resets and sub-steps of the numerical guard
};

// Ends the step: position_m takes next_position_m, time and step count advance, and the
// metrics add the step's new contacts, nearest distances and follower errors. Also what the
// state's start counts as (Simulation calls it once before the first step too, with
// advance = false).
void measure(CrowdState& s, double sync_threshold_rad, bool advance = true);

// The metrics so far; `guard` is the oscillator guard's counts.
SimulationMetrics metrics(const CrowdState& s, double sync_threshold_rad, const GuardCounts& guard);

}  // namespace synergy
