// Heading navigation of walking avatars (paper section 4.2, eq. 11-13) and the controls that turn
// it into a gait: the closed-loop heading controller that sets the turn morph (section 4.3), the
// distance-driven emotion morph mu = g(d) and the follower's eigenfrequency (section 3.4).
//
// Pure functions: positions, velocities and states are passed in, state is returned.
//
// Conventions (floor plane, metres, seconds):
//   - floor coordinates (x, y) are the two non-up axes of the model in heading order
//     (signals.h ground_of), so a heading phi points along (cos phi, sin phi);
//   - phi grows counter-clockwise: a positive dphi/dt is a LEFT turn (as the model's
//     turn_deg_per_cycle and the propagation's heading);
//   - Delta phi_ij = phi_i - phi_ij, phi_ij the direction from i to j. An obstacle slightly to
//     the right (phi_ij < phi_i, Delta phi > 0) gives sin(Delta phi) > 0: turn left, away from
//     it; so every avoidance term pushes the heading away from the side the obstacle is on and
//     an obstacle is passed on the side the avatar already favours.
#pragma once

#include <Eigen/Core>
#include <numbers>

namespace synergy {

// How avatars choose where to walk: the paper's heading dynamics (eq. 11-13, with the speed rule;
// sense.h, steer.h), or a velocity planner the legs then follow (plan.h).
enum class Navigation { heading, planner };

// The velocity planner (plan.h): reciprocal velocity obstacles (ORCA) within what the legs can
// walk.
struct PlannerParams {
  // Each avatar is a disc this wide for the planner: two touch at twice it. More than the 0.25 m
  // of the contact metric (two roots closer than 0.5 m): the legs follow a new velocity only
  // over about a cycle and sway within each step, and the room takes that up. Circle-swap of
  // 100 at every step (docs/scenarios.md): 0.3 m gave 39 contacts, 0.4 m 6.
  double radius_m = 0.4;
  double horizon_s = 4;           // velocity obstacles of other avatars: collisions within this
  double obstacle_horizon_s = 1.5;  // and of the static obstacles
  double range_m = 6;             // neighbours farther than this are not planned around
  int max_neighbours = 10;        // the nearest this many within range_m
  // The directions the planner may choose: within max_turn_rate_rad_s x turn_horizon_s of the
  // direction of motion (the legs turn at most about 30 degrees a cycle), at most 80 degrees.
  double turn_horizon_s = 1.5;
  double responsibility = 0.5;    // share of a pair's avoidance each takes (ORCA's reciprocity)
  double heading_cycles = 0.5;    // the heading controller's low-pass of the planned direction, in cycles
  // Keeping right (ours): the preferred velocity turns right of the goal by up to this much, by
  // the share of the avatar's half-planes (up to three) that exclude it (plan.h). A crowd all
  // converging on one point (circle-swap) is symmetric: each one's half-planes only slow it,
  // and the walkers, who cannot stop, meet in the middle. Each turning a little to the same
  // side makes them a roundabout.
  double keep_right_rad = 0.75;
  // Standing (ours): the planner may slow an avatar below min_speed down to standing, not only
  // to min_speed. Below min_speed the legs shorten their stride at min_speed's cadence
  // (crowd/synthesize.h SynthesisContext::min_cadence), down to the style's posture with the feet
  // planted at 0. A planned speed below stand_below of the natural pace stands at once instead:
  // strides shorter than about 0.2 of the pace barely lift the swinging foot, which then
  // shuffles over the floor while such a pace is held (tests/core/crowd/test_plan.cpp
  // strideShortensDownToStanding prints the skate of each pace); in crowds such paces pass in a
  // fraction of a cycle, and standing at once lets walkers come closer (circle-swap).
  // false: min_speed .. 1.
  bool stand = true;
  double stand_below = 0;
};

struct NavigationParams {
  Navigation mode = Navigation::heading;
  PlannerParams planner;
  // Eq. 11-13, the paper's constants.
  double sigma_phi_rad = std::numbers::pi / 6;
  double sigma_d_m = 2.0;       // the paper: 1.5 ... 2 m (the upper end: walkers react earlier)
  double avoid_range_m = 4;     // h_avoid = 0 beyond (and for |Delta phi| >= pi/2)
  double pcoll_range_m = 8;     // h_pcoll = 0 for d_pc beyond (and for |Delta phi_pc| >= pi/2)
  // Weights of the three terms of eq. 11 (1/s; the paper adds them with weight 1). Eq. 13's is
  // raised: our legs walk straight (no drift breaks the symmetry), and at weight 1 two walkers
  // head-on swerve too late; at 2 the four walkers of meeting-emotions pass clear from
  // perturbed starts (synergy bench avoidance, docs/scenarios.md).
  double goal_gain = 1, avoid_gain = 1, pcoll_gain = 2;
  // Room the repellers of eq. 12-13 keep (our addition, see h_avoid): another avatar is treated
  // as `avoid_clearance_m` wide, a circular obstacle as its radius plus that. 0: the paper's
  // terms exactly as written, which vanish for anything dead ahead. With less (0.8 m) the
  // bundled model passes a pillar dead ahead within 0.1 m of its surface and the four walkers
  // of meeting-emotions touch from some perturbed starts.
  double avoid_clearance_m = 1.0;
  // Of all the predicted collisions only the strongest term counts (our addition): eq. 13
  // summed over every avatar of a dense crowd outweighs the goal and keeps walkers from it.
  bool strongest_pcoll_only = true;
  // Neighbours are searched within this radius of the avatar's CURRENT position (grid cell size);
  // the predicted-collision term of a farther avatar is not evaluated.
  double neighbour_radius_m = 8;
  // How often each avatar senses the others (our addition; the paper evaluates eq. 11 at every
  // step): its neighbour search, the avoidance and predicted-collision terms over other avatars,
  // the speed rule, its nearest distances (emotion, metrics) and its contacts (the collision
  // count) are refreshed at this rate and held in between; the goal term, the heading, its
  // controller and everything else run at every step. The crowd is staggered by avatar index (at
  // 120 Hz steps, a quarter of it senses each step), so the cost is spread evenly. 33 ms is far
  // below the time constants the terms act through (the heading's low-pass of one gait cycle,
  // eq. 13's velocities low-passed over half a cycle) and a walker's reaction time (about
  // 200 ms). 0, or at least the step rate: every avatar senses at every step.
  double sensing_hz = 30;
  // Heading controller (section 4.3, closed loop; see heading_control).
  double max_turn_rate_rad_s = 0.5;  // commanded rate that gives the full curved walk (turn = +-1)
  double heading_gain = 1.0;         // 1/s: commanded rate per radian of heading error
  double heading_integral = 0.4;     // 1/(rad s): integral of the error, in units of turn
  // The controller's actual heading: the direction of the avatar's velocity (true) or its
  // pelvis's yaw (false; off by a degree or so from the direction of travel).
  bool heading_from_velocity = true;
  double goal_radius_m = 1.0;        // a goal counts as reached within this distance
  // Orbit breaking (our addition): a goal inside the circle the legs walk at the full turn
  // (radius about 2.1 m left, 2.6 m right for the bundled model) cannot be reached by turning
  // toward it. An avatar that has turned a full revolution at the full turn within orbit_m of
  // its goal walks straight on for orbit_straight_cycles gait cycles, then steers to it again.
  // orbit_m is more than the full turn's diameter: a goal inside the circle can be that far.
  double orbit_m = 6;
  double orbit_straight_cycles = 3;
  // Speed modulation (our addition; the paper's model steers only): an avatar slows down, via
  // its eigenfrequency, for another one ahead in its path (see speed_for_obstacle_ahead).
  bool speed_control = true;
  double corridor_m = 0.8;      // half-width of the path ahead
  double stop_gap_m = 0.6;      // gap ahead at which the slowest scale is reached
  double free_gap_m = 1.6;      // gap ahead from which the avatar walks at full speed
  double clearance_m = 0.8;     // a predicted closest approach below this is a predicted collision
  double horizon_s = 2.5;       // predicted collisions later than this are ignored
  double stop_time_s = 0.3;     // predicted collision this soon: the slowest scale
  double min_speed = 0.3;       // slowest omega0 scale (the gait stays a walk)
  double slow_down_cycles = 0.25, speed_up_cycles = 1.0;  // time constants of the scale
  // Giving way (our addition): of two avatars on a predicted collision, only the one the other
  // will pass in front of slows; the other walks on (see speed_for_obstacle_ahead). Without it
  // both slow alike, and a symmetric encounter (four walkers meeting at right angles) stays
  // symmetric until rounding decides.
  bool give_way = true;
  double give_way_tie_m = 0.1;  // closer to a tie than this, the avatar with the lower index walks on
  // Reciprocal sides (our addition): where eq. 12-13 push with the clearance floor (the other
  // nearly dead ahead), the two avatars of a pair agree on which side they pass each other on
  // (see passing_side) instead of each going by where the other appears to it; two walkers
  // whose headings differ by a few degrees otherwise both swerve to the same side and block.
  bool reciprocal_sides = true;
  double pass_tie_m = 0.6;  // a predicted miss this far on the wrong side is still passed keeping right
};

// Speed scale for one other avatar at `offset` (p_j - p_i) with relative velocity `vrel`
// (v_j - v_i), for a walker heading along the unit vector `heading`. Only another AHEAD
// (offset . heading > 0) counts: whoever has the other in front gives way, so of two side by
// side the one slightly behind slows and the other walks on. The scale is the smaller of
//   - the gap rule: the other within corridor_m of the walker's line, the scale falls linearly
//     from 1 at a gap (along the heading) of free_gap_m to min_speed at stop_gap_m;
//   - the predicted-collision rule (eq. 13's tau): approaching, closest approach
//     |offset + tau vrel| below clearance_m within horizon_s, the scale falls linearly from 1 at
//     tau = horizon_s to min_speed at tau = stop_time_s. With give_way, only if the walker
//     gives way: the other's offset at the closest approach lies ahead along the heading by more
//     than give_way_tie_m (the other passes in front), or within that tie band and
//     `other_first_on_tie` (the simulation: the other has the lower index).
double speed_for_obstacle_ahead(const Eigen::Vector2d& heading, const Eigen::Vector2d& offset,
                                const Eigen::Vector2d& vrel, const NavigationParams& n, bool other_first_on_tie = true);

// Which way an avatar heading along the unit vector `heading` swerves for another at `offset`
// (p_j - p_i) with relative velocity `vrel` (v_j - v_i) when the other is nearly dead ahead:
// +1 left, -1 right, 0 when they hardly move relative to each other (then: away from where the
// other appears, as eq. 12 has it). Both of a pair decide alike: the other's offset at the
// closest approach, m (the part of `offset` across `vrel`), says on which side they will pass,
// and each swerves away from it (i along -m, j along +m). Ties go to keeping right (passing
// left shoulder to left shoulder): a predicted miss up to pass_tie_m on the other side, times
// min(1, tau / horizon_s) with tau the time to the closest approach, is still passed that way
// (early on there is time to swap sides; close by, the pair passes as it comes).
int passing_side(const Eigen::Vector2d& heading, const Eigen::Vector2d& offset, const Eigen::Vector2d& vrel,
                 const NavigationParams& n);

// The goal term of eq. 11: sin(phi_goal - phi).
double h_goal(double phi, const Eigen::Vector2d& p, const Eigen::Vector2d& goal);
// The same for the unit heading (cos phi, sin phi).
double h_goal(const Eigen::Vector2d& heading, const Eigen::Vector2d& p, const Eigen::Vector2d& goal);

// Eq. 12: obstacle / avatar avoidance. `d_m` is the distance used in the Gaussian (for an avatar
// the distance between the two roots; for a circular obstacle the distance to its surface),
// `direction` the vector from p_i toward the other (any length > 0).
//
// With clearance_m > 0 (the simulation passes NavigationParams::avoid_clearance_m), |sin(Delta
// phi)| is raised to at least min(1, clearance_m / |direction|): the other is repelled as if it
// were that wide, so an obstacle or avatar straight ahead (sin(Delta phi) = 0, eq. 12 zero) is
// still avoided, to the right when exactly ahead (two avatars head-on both keep right).
// Without a side given, that raised push goes away from the side the other appears on; see the
// overloads below for another avatar's side (passing_side).
double h_avoid(double phi, const Eigen::Vector2d& direction, double d_m, const NavigationParams& n,
               double clearance_m = 0);

// Eq. 13: predicted-collision avoidance. The avatars approach only if v_ij . d_ij < 0 (v_ij =
// v_j - v_i, d_ij = p_j - p_i); then tau = -v_ij.d_ij / |v_ij|^2, p_j^pc = p_j + tau v_j and the
// term is eq. 12's with the direction and distance from p_i to p_j^pc (as the paper writes it).
// clearance_m as for h_avoid, relative to the distance d_pc.
double h_pcoll(double phi, const Eigen::Vector2d& pi, const Eigen::Vector2d& vi, const Eigen::Vector2d& pj,
               const Eigen::Vector2d& vj, const NavigationParams& n, double clearance_m = 0);

// The same two terms with the heading given as its unit vector (cos phi, sin phi), computed once
// per avatar instead of once per neighbour; identical results.
double h_avoid(const Eigen::Vector2d& heading, const Eigen::Vector2d& direction, double d_m, const NavigationParams& n,
               double clearance_m = 0);
double h_pcoll(const Eigen::Vector2d& heading, const Eigen::Vector2d& pi, const Eigen::Vector2d& vi,
               const Eigen::Vector2d& pj, const Eigen::Vector2d& vj, const NavigationParams& n,
               double clearance_m = 0, bool reciprocal_sides = false);
// h_avoid with |direction| given too (the simulation has it from the neighbour search); identical.
// For another avatar, `direction` its offset p_j - p_i and `vrel` (v_j - v_i) given, the raised
// push goes to passing_side's side; h_pcoll does the same with reciprocal_sides.
double h_avoid(const Eigen::Vector2d& heading, const Eigen::Vector2d& direction, double direction_norm, double d_m,
               const NavigationParams& n, double clearance_m = 0, const Eigen::Vector2d* vrel = nullptr);

// The heading controller's state (all angles unwrapped, radians).
struct HeadingState {
  double desired_rad = 0;   // phi_i of the navigation dynamics (eq. 11 integrated)
  double filtered_rad = 0;  // phi_i low-pass filtered with a time constant of one gait cycle
  double integral = 0;      // integral part of the turn command
};

struct HeadingStep {
  HeadingState state;
  double turn = 0;  // the turn morph for turn_mix, in [-1, 1] (positive = left)
};

// One step of the heading control. `rate_rad_s` is dphi/dt of eq. 11 evaluated at the current
// desired heading; `actual_rad` the heading the legs have actually produced (the direction of the
// avatar's motion, see NavigationParams::heading_from_velocity).
//   desired  += rate dt
//   filtered += (desired - filtered) dt / cycle_s                 (low-pass, section 4.3)
//   error     = wrap(filtered - actual)
//   turn      = clamp((dfiltered/dt + heading_gain error) / max_turn_rate + integral, -1, 1)
// i.e. mu of the curved walk proportional to the commanded |dphi/dt|, normalised so that the
// largest rate gives mu = 1, plus feedback on the heading error: what drift the synthesized
// straight walks keep (a few deg/cycle with eq. 14's automatic beta, docs/drive.md), the feedback
// and its integral cancel.
HeadingStep heading_control(const HeadingState& s, double rate_rad_s, double actual_rad, double cycle_s,
                            double dt, const NavigationParams& n);

// Distance-driven morph, mu = g(d): 1 at d <= threshold, 0 at d >= threshold + ramp, smooth
// (cubic smoothstep) in between.
double emotion_of_distance(double d_m, double threshold_m, double ramp_m);

// The follower's eigenfrequency scale (section 3.4, Figure 5): a PD law on the relative distance
// error around a feed-forward, with an integral that only runs while the output is not saturated
// (no wind-up during the catch-up):
//   e = (d - d_set) / d_set,  de = (dd/dt) / d_set
//   u = feedforward + kp e + kd de + integral,  scale = clamp(u, lo, hi)
//   integral += ki e dt  only while lo < u < hi (clamped to +-0.5)
// `feedforward` is the scale at which the follower would walk as fast as its leader (see
// follower_feedforward); `rate_m_s` the rate of change of the distance (positive: falling behind).
struct FollowerParams {
  double kp = 2.5;  // per unit of relative error
  double kd = 3.0;  // s: per unit of relative error rate
  double ki = 1.0;  // 1/s
  double lo = 0.5, hi = 1.9;  // the omega0 scales the gait stays a gait in
};
struct FollowerStep {
  double integral = 0;
  double omega_scale = 1;
};
FollowerStep follower_control(double integral, double d_m, double rate_m_s, double set_m, double feedforward,
                              double dt, const FollowerParams& p = {});

// Feed-forward of the follower law: the scale that matches the leader's speed, from the actual
// speeds (a gait's speed is proportional to omega0: the cycle is the same, only faster):
// scale_now * |v_leader| / |v_follower|, clamped to [lo, hi]; `fallback` while the follower
// hardly moves (|v_follower| < 0.05 m/s).
double follower_feedforward(double scale_now, double leader_speed_m_s, double follower_speed_m_s, double fallback,
                            const FollowerParams& p = {});

// Angle in (-pi, pi].
double wrap_angle(double a);

}  // namespace synergy
