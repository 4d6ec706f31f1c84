// The velocity planner, a stage between sense and steer with planner navigation
// (NavigationParams::mode): every avatar whose turn it is to sense chooses a velocity free of
// collisions with its neighbours and the static obstacles for a few seconds, by reciprocal
// velocity obstacles (ORCA: van den Berg, Guy, Lin and Manocha, "Reciprocal n-body collision
// avoidance", 2011), within what the legs can walk; steer (steer.h) then heads the legs along
// it and sets their speed scale from its length.
//
// For avatar i and a neighbour j at offset p = p_j - p_i, with velocities v_i, v_j (the actual,
// low-passed motion of the step's start) and the discs' summed radius R, the velocity obstacle
// over the horizon tau is
//   VO = { v : |t v - p| < R for some t in [0, tau] },
// a cone from the origin around p cut off by the disc of radius R / tau about p / tau. With u
// the smallest change of the relative velocity v_i - v_j that takes it out of VO (to the
// nearest point of VO's boundary) and n the boundary's outward normal there, ORCA allows
//   { v : (v - (v_i + r u)) . n >= 0 },
// a half-plane: each of the pair takes the share r = 1/2 of the avoidance, so when both choose
// within their half-planes they do not collide within tau. v_i and v_j are the plans of the step
// before (ORCA's current velocity is the one last chosen; the legs realise it over a cycle). A static obstacle is a neighbour
// that does not move and takes no share (r = 1 for the avatar, horizon obstacle_horizon_s).
// Discs that already overlap get the half-plane that separates them within one step.
// A wall (a segment) within range_m constrains from its point nearest the avatar, q, with
// p = q - p_i, R = radius_m, tau = obstacle_horizon_s and the full share:
//   { v : v . p / |p| <= (|p| - R) / tau }
// (wall_half_plane): the avatar may close in on q's side by no more than it can still stop
// short of R within tau. The segment lies beyond the line through q normal to p (q is its
// nearest point), so every velocity that comes within R of any of its points within tau is
// excluded, a walker sliding along it keeps its velocity, and one that already overlaps (|p| <
// R) moves away at (R - |p|) / tau. ORCA's half-plane of a radius-0 obstacle at q, the tangent
// to q's velocity obstacle at the current velocity, would let a walker heading obliquely at the
// wall pass beside q, into the rest of the wall. The legs walk along their facing h for about a
// cycle before they follow a new direction, so a wall the avatar faces (h . n > 0, n = p / |p|)
// also bounds the speed along h: { v : v . h <= (|p| - R) / (tau h . n) }. Both are soft.
// Corridors and doors are walls; a door's jambs are the walls' ends, the nearest points there.
//
// The legs (our addition): an avatar walks forward only, at 0 .. 1 of its natural pace v_nat
// (the style's captured speed scaled like its eigenfrequency; below min_speed by shorter strides,
// down to standing: PlannerParams::stand; without it min_speed .. 1), and turns at most about
// 30 degrees a cycle. The chosen velocity must lie in the convex set
//   |v| <= v_nat,  v . h >= v_min,  angle(v, h) <= theta,
// (v_min 0 with standing, else min_speed v_nat),
// h the direction of motion, theta = max_turn_rate_rad_s x turn_horizon_s: these are hard
// constraints, the half-planes soft. The preferred velocity goes toward the goal at v_nat: at
// the cone's edge for a goal outside it, straight on for a goal inside the circle the legs walk
// at the full turn, and turned right by up to PlannerParams::keep_right_rad as half-planes
// exclude it (a converging crowd becomes a roundabout). The velocity is the one nearest the
// preferred velocity in all of them, by an incremental linear program over the
// half-planes in order (each new violated constraint moves the solution onto its line); if
// none satisfies every half-plane, the velocity that violates the worst of them least, the
// legs' constraints kept (the program then runs in one more dimension: the violation).
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

#include "crowd/crowd_state.h"
#include "crowd/navigation.h"
#include "crowd/scenario.h"
#include "crowd/sense.h"

namespace synergy {

// The velocities v with det(direction, v - point) >= 0: left of `direction` (a unit vector)
// through `point`.
struct HalfPlane {
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
  Eigen::Vector2d direction = Eigen::Vector2d::UnitX();
};

// ORCA's half-plane for an avatar with velocity `own_v` against another at `offset` (p_j - p_i)
// with velocity `other_v`, discs of summed radius `radius_m`, horizon `horizon_s`; `dt_s` the
// step (for discs that already overlap), `share` the avatar's part of the avoidance.
HalfPlane orca_half_plane(const Eigen::Vector2d& offset, const Eigen::Vector2d& own_v, const Eigen::Vector2d& other_v,
                          double radius_m, double horizon_s, double dt_s, double share);

// The wall's half-plane { v : v . p / |p| <= (|p| - R) / tau } for its nearest point at `offset`
// p from the avatar (see above); any direction for p = 0.
HalfPlane wall_half_plane(const Eigen::Vector2d& offset, double radius_m, double horizon_s);

// The velocity nearest `preferred` with |v| <= max_speed in every half-plane of `lines`; if
// there is none, the one whose worst violation of lines[fixed ..] is least, within
// lines[0 .. fixed) (which must leave some velocity within max_speed). `scratch` holds at least
// lines.size() entries. No allocation.
Eigen::Vector2d best_velocity(std::span<const HalfPlane> lines, int fixed, double max_speed,
                              const Eigen::Vector2d& preferred, std::span<HalfPlane> scratch);

// The natural pace of avatar a (m/s): its two straight styles' captured speeds mixed by mu,
// times its size and the eigenfrequency scales other than the speed modulation's (the user's,
// the follower's, the coupling's phase term: a gait's speed goes with omega0).
double natural_pace_m_s(const CrowdState& s, int a, double units_per_m);

// The legs' direction of motion: the low-passed velocity's while the avatar moves faster than
// 0.3 m/s, else its pelvis's yaw (as steer's heading controller sees it).
Eigen::Vector2d motion_direction(const CrowdState& s, int a);

// Plans for the avatars in [begin, end) whose turn it is to sense: planned_velocity_m_s, and
// Sensed::speed (its length over the natural pace, which steer follows as it does the speed
// rule's). The others hold their plan.
void plan(CrowdState& s, const NeighbourGrid& g, const NavigationParams& nav, const std::vector<Obstacle>& obstacles,
          const std::vector<Wall>& walls, double units_per_m, int begin, int end);

}  // namespace synergy
