// Stage 1 of a crowd step: sensing the others (paper section 4.2). The positions of the step
// go into a uniform grid; then every avatar whose turn it is (NavigationParams::sensing_hz,
// staggered by index; everybody on the first step) looks at its neighbours within the search
// radius and keeps (Sensed, crowd_state.h) the avoidance and predicted-collision part of eq. 11's
// heading rate (eq. 12-13), the speed rule's scale (speed_for_obstacle_ahead) and the nearest
// distance for the emotion rule. The others hold what they sensed last. With the velocity
// planner (NavigationParams::mode), only the emotion's distance: the planner (plan.h) replaces
// eq. 12-13 and the speed rule. Contacts and the closest distances are the metrics', counted at
// every step (measure.h).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "crowd/crowd_state.h"
#include "crowd/grid.h"
#include "crowd/navigation.h"
#include "crowd/scenario.h"

namespace synergy {

// The step's neighbour search: the positions in a grid, and the velocities in the grid's cell
// order (read sequentially by the neighbour loop); with the planner also the planned velocities
// of the step's start (the plans of the step before: the planner reads them while it writes the
// new ones).
struct NeighbourGrid {
  UniformGrid grid;
  std::vector<Eigen::Vector2d> sorted_velocity_m_s;
  std::vector<Eigen::Vector2d> sorted_planned_m_s;  // empty unless built with_plans
};

// Sorts s.position_m into the grid (cells at least radius_m wide).
void build_neighbour_grid(const CrowdState& s, double radius_m, NeighbourGrid& g, bool with_plans = false);

// Whether avatar a senses (and plans) this step: every avatar on the first step, then every
// sensing_every steps, staggered by index.
inline bool senses_now(const CrowdState& s, int a) { return s.steps == 0 || (s.steps + a) % s.sensing_every == 0; }

// Senses for the avatars in [begin, end) whose turn it is this step. `emotions`: the scenario's
// rules (an avatar's rule may count only other groups for the emotion's distance).
void sense(CrowdState& s, const NeighbourGrid& g, const NavigationParams& nav, const std::vector<EmotionRule>& emotions,
           int begin, int end);

}  // namespace synergy
