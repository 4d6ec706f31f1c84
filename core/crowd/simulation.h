// An interactive crowd (paper sections 3.3, 3.4, 4.2, 4.3, 5): every avatar is three coupled
// Van der Pol oscillators driving the synergy model, moved over the floor by its legs
// (propagation, 4.1); avatars interact through
//   - coupling of their lowest-frequency oscillators Oc1 (lock-step, leader -> followers),
//   - heading navigation (eq. 11-13: goals, static obstacles, other avatars, predicted
//     collisions), turning by morphing toward the curved walks (eq. 14, turn_mix),
//   - distance-driven emotion mu = g(d) and a follower's eigenfrequency from its distance to the
//     leader.
//
// One step: (1) the positions of the previous step go into a uniform grid; (2) navigation,
// emotion, follower speed and the Oc1 coupling forces for every avatar, from those positions
// only; (3) synthesis, propagation and the oscillator step for every avatar. Each avatar writes
// only its own state, in a fixed order of fixed blocks per thread, so results are bit-identical
// for any thread count. No allocation per step once the arrays are built (the grid's arrays grow
// only when the crowd spreads over more cells than before).
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "crowd/grid.h"
#include "crowd/navigation.h"
#include "crowd/scenario.h"
#include "drive/guard.h"
#include "drive/oscillator.h"
#include "drive/phase_map.h"
#include "mocap/clip.h"
#include "mocap/kinematics.h"
#include "model/model.h"
#include "synthesis/propagation.h"
#include "synthesis/synthesis.h"
#include "util/worker_pool.h"

namespace synergy {

struct SimulationOptions {
  double alpha = 0.5;        // coupling of an avatar's own three oscillators (eq. 8)
  DriveParameters drive;
  double units_per_m = 100;  // model length units per metre (the bundled model is in cm)
  NavigationParams navigation;
  FollowerParams follower;
  double emotion_time_constant_cycles = 1;  // mu follows g(d) through this low-pass
  double collision_m = 0.5;                 // roots closer than this: a collision
  double sync_threshold_rad = 0.1;          // Oc1 phase spread below this: synchronised
};

// What `synergy simulate` prints (docs/scenarios.md).
struct SimulationMetrics {
  int avatars = 0;
  long long steps = 0;
  double seconds = 0;           // simulated time
  long long collisions = 0;     // times two roots came closer than collision_m (pair events)
  std::optional<double> min_distance_m;  // closest two roots ever were (within the search radius)
  int goals_reached = 0;        // avatars that reached their last goal
  int goals_total = 0;          // avatars with goals
  // Gait cycles from the coupling's switch-on until the Oc1 phase spread of the coupled groups
  // stayed below the threshold; empty without coupling or while not (yet) synchronised.
  std::optional<double> sync_cycles;
  // Followers: the largest |d - d_set| / d_set after first coming within 10 % of d_set.
  std::optional<double> follow_distance_error;
  double phase_spread_rad = 0;  // now, over the coupled groups (0 without coupling)
  GuardCounts guard;            // oscillator resets and sub-steps of the numerical guard
};

// Seconds spent in the parts of the steps so far (steady clock).
struct SimulationTiming {
  double grid_s = 0, navigation_s = 0, synthesis_s = 0, metrics_s = 0;
  long long steps = 0;
};

class Simulation {
 public:
  // `maps`: trained for the model (train_maps), kept by reference like the model. Throws
  // ScenarioError naming the scenario's file and field when the scenario does not fit the model
  // (unknown style, missing turn-left/turn-right), std::invalid_argument for bad maps.
  Simulation(const Model& model, const Scenario& scenario, const std::vector<PhaseMaps>& maps,
             const SimulationOptions& options = {});
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // Advances every avatar by one step of dt_s using `threads` worker threads (>= 1).
  void step(int threads = 1);

  double time_s() const { return time_s_; }
  // How often each avatar senses the others (NavigationParams::sensing_hz rounded to whole steps).
  double sensing_hz() const { return 1 / (sensing_every_ * dt_); }
  double dt_s() const { return dt_; }
  int size() const { return n_; }

  // --- per avatar, for drawing ---
  const Pose& pose(int a) const { return poses_[idx(a)]; }  // world joints, model units (scaled)
  Eigen::Vector2d root_m(int a) const { return pos_[idx(a)]; }     // root on the floor, metres
  double heading_rad(int a) const { return props_[idx(a)].heading_rad; }  // the legs' heading
  double desired_heading_rad(int a) const { return heading_[idx(a)].filtered_rad; }
  double scale(int a) const { return scale_[idx(a)]; }
  int group(int a) const { return group_[idx(a)]; }
  // Emotion: mu in [0, 1] from style_from (0) to style_to (1).
  double emotion(int a) const { return mu_[idx(a)]; }
  const std::string& style_from(int a) const { return style_names_[idx(style_a_[idx(a)])]; }
  const std::string& style_to(int a) const { return style_names_[idx(style_b_[idx(a)])]; }
  double turn(int a) const { return turn_[idx(a)]; }  // the turn morph, -1 (right) .. 1 (left)
  const Triple& oscillators(int a) const { return osc_[idx(a)]; }
  double oc1_phase_rad(int a) const;  // phase of Oc1, atan2(-y'/omega0, y)
  double omega0(int a) const { return omega_[idx(a)]; }
  double speed_scale(int a) const { return speed_scale_[idx(a)]; }  // speed modulation, min_speed .. 1
  double cycle_s(int a) const { return cycle_[idx(a)]; }  // current gait period
  const std::vector<Eigen::Vector2d>& goals(int a) const { return goals_[idx(a)]; }
  int current_goal(int a) const { return goal_index_[idx(a)]; }  // == goals(a).size() when done
  bool goal_reached(int a) const { return reached_[idx(a)] != 0; }
  const std::vector<Obstacle>& obstacles() const { return scenario_.obstacles; }
  const Scenario& scenario() const { return scenario_; }
  const Model& model() const { return model_; }
  // The avatars' local joint transforms of the last step, one frame per avatar, unscaled (for
  // export: scale the skeleton's offsets and the root translation by scale(a)).
  const Clip& frames() const { return frames_; }

  // --- live controls ---
  // Intra-avatar coupling alpha (eq. 8), clamped to 0 .. 100 (the scenario file's range; NaN: 0).
  void set_alpha(double alpha);              // every avatar's
  void set_alpha(int a, double alpha);
  double alpha(int a) const { return alpha_[idx(a)]; }
  // Oc1 coupling between avatars: on/off and strength of every coupling of the scenario. Without
  // any, switching on adds a symmetric coupling for every group of two or more avatars.
  void set_coupling(bool on);
  void set_coupling_strength(double strength);
  void set_coupling_phase_gain(double gain);  // every coupling's phase term (0 .. 0.5)
  bool coupling_on() const { return coupling_on_; }
  // Emotion morph mu forced to a value (or back to g(d) with std::nullopt).
  void set_emotion_override(std::optional<double> mu);
  void set_emotion_override(int a, std::optional<double> mu);
  void set_speed(double omega_scale);        // omega0 scale of every avatar
  void set_speed(int a, double omega_scale);
  // The two styles an avatar morphs between (mu = 0: `from`, 1: `to`), for every avatar or one.
  // The avatar's distance rule no longer applies (mu follows the override, else stays). Throws
  // std::invalid_argument for a style the model does not have.
  void set_styles(const std::string& from, const std::string& to);
  void set_styles(int a, const std::string& from, const std::string& to);
  // Spread of the Oc1 phases of a group: the largest distance (rad) of a member's phase from the
  // group's circular mean; 0 for groups of fewer than two.
  double phase_spread(int group) const;

  SimulationMetrics metrics() const;
  const SimulationTiming& timing() const { return timing_; }

 private:
  static size_t idx(int a) { return static_cast<size_t>(a); }
  struct Scratch;
  void build_styles();
  int style_index(const std::string& name);  // adds the style's mix on first use; -1 if absent
  double straight_beta_of(int style) const;
  void build_avatars();
  void run_blocks(int threads, void (Simulation::*part)(int, int, Scratch&));
  void navigate_range(int begin, int end, Scratch& s);
  void synthesize_range(int begin, int end, Scratch& s);
  void update_coupling_targets();
  void update_metrics();
  double coupled_spread() const;

  const Model& model_;
  FootContacts feet_;  // the feet of model_ (propagation)
  Scenario scenario_;
  const std::vector<PhaseMaps>& maps_;
  SimulationOptions options_;
  int n_ = 0;
  double dt_ = 1.0 / 120;
  double time_s_ = 0;
  long long steps_ = 0;

  // Styles: the table of mixes the avatars blend (straight styles, then left, right).
  std::vector<StyleMix> styles_;
  std::vector<std::string> style_names_;
  std::vector<double> style_period_s_;
  std::vector<double> style_beta_;  // eq. 14's beta per style (straight_beta, or the scenario's)
  int left_ = -1, right_ = -1;

  // Per avatar (structure of arrays).
  std::vector<Triple> osc_;
  std::vector<PropagationState> props_;
  std::vector<Pose> poses_;
  Clip frames_;
  std::vector<int> style_a_, style_b_, rule_, group_, follow_, goal_index_;
  std::vector<double> scale_, speed_, alpha_, mu_, mu_target_, mu_override_, turn_, omega_, cycle_;
  std::vector<double> follow_distance_, follow_integral_, follow_scale_, follow_scale_lp_, follow_ff_, oc1_force_;
  std::vector<std::vector<Eigen::Vector2d>> goals_;
  std::vector<Eigen::Vector2d> goal_now_;  // goals_[a][goal_index_[a]], flat (one cache miss less)
  std::vector<int> goal_count_;            // goals_[a].size()
  std::vector<char> reached_, caught_up_;
  // Orbit breaking (navigate_range): full-turn heading change near the goal, until when to walk
  // straight on, and the legs' heading of the step before.
  std::vector<double> orbit_rad_, straight_until_s_, last_heading_rad_;
  std::vector<HeadingState> heading_;
  std::vector<Eigen::Vector2d> pos_, pos_next_, vel_;
  std::vector<double> nearest_m_, follow_error_;
  // What an avatar sensed of the others when it last did (NavigationParams::sensing_hz): the
  // avoidance and predicted-collision part of eq. 11's rate, the speed rule's scale and the
  // nearest distance that drives the emotion (nearest_m_ and contacts_ are held likewise).
  std::vector<double> sensed_rate_, sensed_speed_, sensed_emotion_m_;
  int sensing_every_ = 1;  // steps between two senses of one avatar
  std::vector<int> new_collisions_;
  std::vector<std::array<int, 4>> contacts_;  // partners j > a closer than collision_m

  // Oc1 coupling: per coupling, its target velocity this step (group mean or leader's).
  std::vector<double> coupling_target_;
  std::vector<double> coupling_phase_, coupling_order_;  // psi and R of the phase term
  std::vector<int> coupling_members_;
  std::vector<double> phase_scale_;  // per avatar: omega0 scale from the phase term
  std::vector<double> speed_scale_;  // per avatar: omega0 scale of the speed modulation
  bool coupling_on_ = true;
  std::optional<double> coupling_since_s_;  // when the coupling last became active
  std::optional<double> last_unsynced_s_;
  double sync_cycle_s_ = 1;

  UniformGrid grid_;
  std::vector<Eigen::Vector2d> sorted_vel_;  // vel_ in the grid's cell order
  std::vector<Scratch> scratch_;
  std::unique_ptr<WorkerPool> pool_;  // persistent workers for the steps
  SimulationTiming timing_;
  OscillatorGuard guard_;  // every oscillator step goes through it (drive/guard.h)
  // Running metrics.
  long long collisions_ = 0;
  double min_distance_m_ = 1e300;
  double max_follow_error_ = -1;
};

// Coefficients (a, b, left, right) of the four mixes an avatar blends: straight styles a and b
// with emotion mu (0 = a, eq. 9), eq. 14's balance beta and the turn morph (section 4.3), i.e.
// turn_mix(balanced_mix(morph(b, a, mu), L, R, beta), L, R, turn) written as one linear blend.
std::array<double, 4> mix_coefficients(double mu, double beta, double turn);

// Reads a scenario file; see load_scenario (scenario.h). Throws ScenarioError.
inline Scenario load_scenario_file(const std::string& path) { return load_scenario(path); }

}  // namespace synergy
