// Stage 2 of a crowd step: where each avatar heads and how fast (paper sections 4.2, 4.3).
// Eq. 11's heading rate from the goal (a follower's goal is its leader), what the avatar sensed
// of the others (sense.h) and the static obstacles (eq. 12 to their surface; a wall is an
// obstacle of radius 0 at its point nearest the avatar); the heading
// controller turns it into the turn morph (heading_control); the speed modulation follows the
// sensed speed scale (slowing down at once, speeding up over about a cycle).
// With the velocity planner (NavigationParams::mode) the desired heading is the planned
// velocity's direction instead (plan.h; the goal, the others and the obstacles are in it), low-
// passed over PlannerParams::heading_cycles, and the speed scale follows the plan's.
//
// Orbit breaking (our addition): a goal inside the circle the legs walk at the full turn is
// circled for ever (slowing does not help: omega0 scales stride and turn alike). Once an avatar
// near its goal has turned a full revolution at the full turn, it walks straight on for a few
// cycles and comes back from farther out (NavigationParams::orbit_m, orbit_straight_cycles).
#pragma once

#include <vector>

#include "crowd/crowd_state.h"
#include "crowd/navigation.h"
#include "crowd/scenario.h"

namespace synergy {

// Steers the avatars in [begin, end): goals (reached, next, orbit breaking), heading state and
// turn, speed scale. Reads the step's positions and velocities and the avatars' Sensed.
void steer(CrowdState& s, const NavigationParams& nav, const std::vector<Obstacle>& obstacles,
           const std::vector<Wall>& walls, int begin, int end);

}  // namespace synergy
