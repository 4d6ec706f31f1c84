// Stage 5 of a crowd step: the step is done (the roots move to their new positions, the clock
// advances) and the metrics take it in; SimulationMetrics is what `synergy simulate` prints
// (docs/scenarios.md).
//
// The contacts are counted at every step, whatever the sensing rate (NavigationParams::
// sensing_hz): after the step the new positions go into a grid of cells at least
// SimulationOptions::contact_search_m wide (a counting sort; far finer than the neighbour
// grid's 8 m, so each avatar scans a few neighbours, not hundreds in a dense crowd) and every
// avatar finds its nearest other root within that distance and the pairs closer than
// collision_m and close_m (measure_contacts, per avatar, on the threads); measure() then adds
// them up.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "crowd/crowd_state.h"
#include "crowd/scenario.h"
#include "crowd/sense.h"
#include "drive/guard.h"

namespace synergy {

struct SimulationMetrics {
  int avatars = 0;
  long long steps = 0;
  double seconds = 0;           // simulated time
  // Pair events: times two roots came closer than collision_m (0.5 m: two discs of 0.25 m
  // touch), and closer than close_m (0.45 m), each counted once per pair and approach, at
  // every step.
  long long collisions = 0;
  long long close_events = 0;
  // Wall contacts: times a root came closer than wall_contact_m (0.25 m, the contact disc's
  // radius) to a wall (scenario.h Wall), counted once per avatar and approach, at every step
  // (an avatar touching two walls at once counts once).
  long long wall_contacts = 0;
  std::optional<double> min_distance_m;         // closest two roots ever were (empty: never within contact_search_m)
  std::optional<double> deepest_penetration_m;  // collision_m - min_distance_m, 0 if they never touched
  int goals_reached = 0;        // avatars that reached their last goal
  int goals_total = 0;          // avatars with goals (followers not counted)
  // Time (s) until 95 % of the goals_total avatars had reached their last goal; empty if not
  // within the run.
  std::optional<double> home_95_s;
  // Mean over the avatars that reached their last goal of the root's path length until then
  // over the straight line (straight_line_m); empty if none did.
  std::optional<double> path_ratio;
  // Gait cycles from the coupling's switch-on until the Oc1 phase spread of the coupled groups
  // stayed below the threshold; empty without coupling or while not (yet) synchronised.
  std::optional<double> sync_cycles;
  // Followers: the largest |d - d_set| / d_set after first coming within 10 % of d_set.
  std::optional<double> follow_distance_error;
  double phase_spread_rad = 0;  // now, over the coupled groups (0 without coupling)
  GuardCounts guard;            // oscillator resets and sub-steps of the numerical guard
};

// The straight line of an avatar's walk for path_ratio: from its start through its goals in
// order, less the goal radius at the last one (a goal counts as reached that far from it).
double straight_line_m(const Eigen::Vector2d& start_m, const std::vector<Eigen::Vector2d>& goals_m,
                       double goal_radius_m);

// Ends the step: the path walked so far (avatars that have not yet reached their last goal)
// grows by the step, position_m takes next_position_m (which then holds the step's start), time
// and step count advance.
void advance(CrowdState& s);

// Every-step contacts of the avatars in [begin, end) (StepContacts), from the grid `g` of the
// current positions (cells at least radius_m wide): the nearest other root within radius_m, the
// pairs with higher-index avatars closer than s.metrics' collision_m and close_m that were not
// so at the last call, and whether the root is closer than wall_contact_m to one of `walls`.
void measure_contacts(CrowdState& s, const UniformGrid& g, double radius_m, const std::vector<Wall>& walls, int begin,
                      int end);

// Adds the avatars' contacts of this step, their follower errors, the time when 95 % were home
// and the coupling's synchronisation to the running metrics (serial; after measure_contacts).
void measure(CrowdState& s, double sync_threshold_rad);

// The metrics so far; `guard` is the oscillator guard's counts.
SimulationMetrics metrics(const CrowdState& s, double sync_threshold_rad, const GuardCounts& guard);

}  // namespace synergy
