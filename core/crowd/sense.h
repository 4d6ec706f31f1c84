// Stage 1 of a crowd step: sensing the others (paper section 4.2). The positions of the step
// go into a uniform grid; then every avatar whose turn it is (NavigationParams::sensing_hz,
// staggered by index; everybody on the first step) looks at its neighbours within the search
// radius and keeps (Sensed, crowd_state.h) the avoidance and predicted-collision part of eq. 11's
// heading rate (eq. 12-13), the speed rule's scale (speed_for_obstacle_ahead), its nearest
// distances and its contacts. The others hold what they sensed last.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "crowd/crowd_state.h"
#include "crowd/grid.h"
#include "crowd/navigation.h"
#include "crowd/scenario.h"

namespace synergy {

// The step's neighbour search: the positions in a grid, and the velocities in the grid's cell
// order (read sequentially by the neighbour loop).
struct NeighbourGrid {
  UniformGrid grid;
  std::vector<Eigen::Vector2d> sorted_velocity_m_s;
};

// Sorts s.position_m into the grid (cells at least radius_m wide).
void build_neighbour_grid(const CrowdState& s, double radius_m, NeighbourGrid& g);

// Senses for the avatars in [begin, end) whose turn it is this step; clears the others'
// new_collisions. `emotions`: the scenario's rules (an avatar's rule may count only other groups
// for the emotion's distance); `collision_m`: roots closer than this are a contact.
void sense(CrowdState& s, const NeighbourGrid& g, const NavigationParams& nav, const std::vector<EmotionRule>& emotions,
           double collision_m, int begin, int end);

}  // namespace synergy
