// The state of a crowd: plain arrays, one entry per avatar (a structure of arrays), plus the few
// things the crowd shares (the styles it blends, the Oc1 couplings between avatars, the running
// metrics). The stages of a step (sense.h, steer.h, social.h, synthesize.h, measure.h) are free
// functions over it; Simulation (simulation.h) owns one, builds it (setup.h) and runs the stages
// in order.
//
// Units: floor positions and velocities in metres and m/s on the floor plane (the model's two
// non-up axes, navigation.h's conventions), angles in radians (unwrapped where they accumulate),
// times in seconds; poses in model units (the bundled model: centimetres), scaled by the
// avatar's size.
//
// Who writes what in one step (each avatar writes only its own entries, so any split of the
// avatars over threads gives the same numbers):
//   sense      -> Sensed (held between an avatar's senses)
//   plan       -> planned_velocity_m_s (held between an avatar's senses; planner navigation only)
//   steer      -> Goals, heading, speed_scale, turn
//   social     -> Social (emotion mu, follower state, Oc1 coupling force), CouplingState targets
//   synthesize -> Body (oscillators, propagation, poses, frames), omega0, cycle_s, next_position_m,
//                 velocity_m_s
//   measure    -> position_m (from next_position_m), time_s, steps, StepContacts (per avatar, from
//                 the new positions), CrowdMetricsState (the crowd's totals, serially)
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "crowd/navigation.h"
#include "crowd/scenario.h"
#include "drive/oscillator.h"
#include "mocap/clip.h"
#include "mocap/kinematics.h"
#include "synthesis/propagation.h"
#include "synthesis/synthesis.h"

namespace synergy {

// The style mixes the crowd blends (eq. 9, 14): every straight style an avatar uses, and the
// curved walks `left` and `right`, each added once on first use.
struct StyleTable {
  std::vector<StyleMix> mixes;
  std::vector<std::string> names;
  std::vector<double> period_s;  // the style's captured gait period (1 / frequency)
  std::vector<double> beta;      // eq. 14's left/right balance for the style
  // The style's own heading change a cycle, walked from the maps (radians, positive left):
  // pivot turning (pivots()) cancels it, as eq. 14's beta cancels it in the balanced mix.
  // Measured (about 40 ms a style) only once setup has found the crowd pivots (measure_drift);
  // 0 otherwise.
  std::vector<double> drift_rad;
  bool measure_drift = false;
  std::vector<double> speed_units_s;  // the style's captured walking speed, model units per second
  int left = -1, right = -1;     // indices of the curved walks; -1: none (the avatars pivot)
  bool pivots() const { return left < 0 || right < 0; }
};

// Goals per avatar: visited in order; a follower's goal is its leader instead.
struct Goals {
  std::vector<std::vector<Eigen::Vector2d>> points_m;
  std::vector<Eigen::Vector2d> current_m;  // points_m[a][index[a]], kept flat for the hot loop
  std::vector<int> index;                  // the goal walked to; == count[a] when all are reached
  std::vector<int> count;                  // points_m[a].size()
  std::vector<char> reached;               // 1 once the last goal is reached (never when looping)
  std::vector<char> loop;                  // 1: after the last goal the first again (ScenarioAvatar::loop)
  // Orbit breaking (steer.h): signed heading change walked at the full turn near the goal, the
  // time until which the avatar walks straight on, and the legs' heading of the step before.
  std::vector<double> orbit_rad, straight_until_s, last_heading_rad;
};

// What an avatar sensed of the others the last time it sensed (NavigationParams::sensing_hz);
// held in between.
struct Sensed {
  std::vector<double> rate_rad_s;  // the avoidance and predicted-collision part of eq. 11's rate
  std::vector<double> speed;       // the speed rule's or planner's scale, 0 .. 1 (heading mode: min_speed .. 1)
  std::vector<double> emotion_m;   // nearest distance that drives the emotion rule
};

// What the metrics see of each avatar at every step, from the positions at the step's end
// (measure.h measure_contacts), whatever the sensing rate: its nearest other root, the pair
// events with higher-index avatars that began this step, and those avatars.
constexpr int kContactSlots = 8;
struct StepContacts {
  std::vector<double> nearest_m;    // nearest other root within contact_search_m (1e300: none)
  std::vector<int> new_collisions;  // partners j > a that came closer than collision_m this step
  std::vector<int> new_close;       // partners j > a that came closer than close_m this step
  // Partners j > a closer than collision_m: 2 j, plus 1 if also closer than close_m (-1: none).
  std::vector<std::array<int, kContactSlots>> partners;
  // Closer than wall_contact_m to a wall (scenario.h Wall): 0 no, 1 yes, 2 yes and not at the
  // step before (a wall contact began).
  std::vector<char> at_wall;
  std::vector<double> path_m;       // root path walked until the avatar reached its last goal
  std::vector<double> straight_m;   // the straight line of that walk (measure.h)
};

// The avatar's social state (sections 3.3, 3.4).
struct Social {
  std::vector<int> group;
  std::vector<int> rule;             // emotion rule of the scenario, -1 none
  std::vector<double> mu_target;     // g(d), latched if the rule says so
  std::vector<double> mu_override;   // a forced mu (NaN: none)
  // Follower (section 3.4, Figure 5): leader index (-1 none), set distance, the PD law's
  // integral, its output, that output low-passed like the velocities, the feed-forward, whether
  // it has once come within 10 % of the set distance, and the largest relative error since.
  std::vector<int> leader;
  std::vector<double> follow_distance_m, follow_integral, follow_scale, follow_scale_lp, follow_ff;
  std::vector<char> caught_up;
  std::vector<double> follow_error;  // -1 before catching up
  std::vector<double> oc1_force;     // eq. 8's velocity coupling on Oc1 from the other avatars
  std::vector<double> phase_scale;   // omega0 scale of the couplings' phase term
};

// The Oc1 couplings between avatars (scenario.h Coupling) and, per coupling, this step's target:
// the leader's Oc1 velocity or the group's mean (NaN while off), and the phase term's psi and R.
struct CouplingState {
  std::vector<Coupling> couplings;
  std::vector<double> target_v, phase_rad, order;
  std::vector<int> members;
  bool on = true;                          // the live switch
  std::optional<double> since_s;           // when the coupling last became active
  std::optional<double> last_unsynced_s;   // last time the coupled groups' spread was >= threshold
  double sync_cycle_s = 1;                 // the crowd's mean gait period at the start
};

// Running totals of the metrics (measure.h).
struct CrowdMetricsState {
  double collision_m = 0.5, close_m = 0.45;  // the pair distances counted (SimulationOptions)
  double wall_contact_m = 0.25;                // and a root's distance to a wall
  long long collisions = 0;    // pair events closer than collision_m
  long long close_events = 0;  // pair events closer than close_m
  long long wall_contacts = 0; // times a root came closer than wall_contact_m to a wall
  double min_distance_m = 1e300;
  double max_follow_error = -1;
  double home_95_s = -1;       // when 95 % of the avatars with goals had reached them (-1: not yet)
};

struct CrowdState {
  int size = 0;           // avatars
  double dt_s = 1.0 / 120;
  double time_s = 0;
  long long steps = 0;
  int sensing_every = 1;  // steps between two senses of one avatar

  StyleTable styles;

  // Body: the three coupled oscillators (eq. 8), the propagation over the floor (4.1), the
  // posed skeleton (world joints, model units, scaled) and the local joint transforms of the
  // last step (one frame per avatar, unscaled).
  std::vector<Triple> oscillators;
  std::vector<PropagationState> propagation;
  std::vector<Pose> poses;
  Clip frames;
  std::vector<double> scale;     // size of the figure (1 = the model's skeleton)
  std::vector<double> alpha;     // eq. 8's intra-avatar coupling
  std::vector<double> speed;     // the user's omega0 scale
  std::vector<double> omega0;    // the eigenfrequency the oscillators ran at in the last step
  std::vector<double> cycle_s;   // the current gait period

  // Style: the two straight styles an avatar morphs between (eq. 9, mu = 0: a, 1: b) and the
  // turn morph toward the curved walks (section 4.3, -1 right .. 1 left).
  std::vector<int> style_a, style_b;
  std::vector<double> mu, turn;

  // On the floor: the root's position (metres), the next step's, and the velocity low-passed
  // over half a gait cycle (eq. 13 uses the avatars' actual motion).
  std::vector<Eigen::Vector2d> position_m, next_position_m, velocity_m_s;

  // Navigation: the heading controller's state (navigation.h), the speed modulation's omega0
  // scale (0 .. 1; below min_speed the stride shortens: synthesize.h), and the goals.
  std::vector<HeadingState> heading;
  std::vector<double> speed_scale;
  // The velocity planner's choice (plan.h; planner navigation only): what the legs follow.
  std::vector<Eigen::Vector2d> planned_velocity_m_s;
  Goals goals;
  Sensed sensed;
  StepContacts contacts;
  Social social;
  CouplingState coupling;
  CrowdMetricsState metrics;
};

// Sizes every per-avatar array for `avatars` (size included); new entries get what an avatar
// has before a scenario places it: at the origin, heading 0, standing (no velocity), first
// style, mu 0, scales 1, alpha 0.5, omega0 2 pi, a 1 s cycle, no goals, leader or rule, nothing
// sensed. Existing entries are kept. make_crowd_state (setup.h) builds on it; tests use it for a
// state by hand.
void resize(CrowdState& s, int avatars);

// Phase of avatar a's Oc1, atan2(-y'/omega0, y).
double oc1_phase_rad(const CrowdState& s, int a);

// Spread of the Oc1 phases of a group: the largest distance (rad) of a member's phase from the
// group's circular mean; 0 for groups of fewer than two.
double phase_spread(const CrowdState& s, int group);

// The largest phase_spread over the groups of the couplings.
double coupled_spread(const CrowdState& s);

// Bytes of per-avatar state (every array above, the pose and frame arrays included).
std::size_t bytes_per_avatar(const CrowdState& s);

}  // namespace synergy
