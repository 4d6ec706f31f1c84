// An interactive crowd (paper sections 3.3, 3.4, 4.2, 4.3, 5): every avatar is three coupled
// Van der Pol oscillators driving the synergy model, moved over the floor by its legs
// (propagation, 4.1); avatars interact through
//   - coupling of their lowest-frequency oscillators Oc1 (lock-step, leader -> followers),
//   - heading navigation (eq. 11-13: goals, static obstacles, other avatars, predicted
//     collisions), turning by morphing toward the curved walks (eq. 14, mix_coefficients),
//   - distance-driven emotion mu = g(d) and a follower's eigenfrequency from its distance to the
//     leader.
//
// Simulation owns the crowd's state (crowd_state.h), the worker threads and the order of the
// stages of one step:
//   1. sense (sense.h): the step's positions into a grid; each avatar due senses its neighbours;
//   2. steer (steer.h): goals, obstacles, heading and speed;
//   3. social (social.h): the couplings' targets, then emotion, follower and Oc1 force;
//   4. synthesize (synthesize.h): mix, oscillators, maps, pose, propagation;
//   5. measure (measure.h): the new positions, the clock and the metrics.
// Stages 2 and 3 read only the positions and velocities of the step's start, and every avatar
// writes only its own state: the avatars are split into chunks that the threads take in turn,
// and the results are bit-identical for any thread count. No allocation per step once the
// arrays are built (the grid's arrays grow only when the crowd spreads over more cells than
// before).
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "crowd/crowd_state.h"
#include "crowd/measure.h"
#include "crowd/navigation.h"
#include "crowd/options.h"
#include "crowd/scenario.h"
#include "crowd/sense.h"
#include "crowd/synthesize.h"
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

// Seconds spent in the parts of the steps so far (steady clock).
struct SimulationTiming {
  double grid_s = 0, navigation_s = 0, synthesis_s = 0, metrics_s = 0;
  long long steps = 0;
};

class Simulation {
 public:
  // `maps`: trained for the model (train_maps), kept by reference like the model. Throws
  // ScenarioError naming the scenario's file and field when the scenario does not fit the model
  // (unknown style, missing turn-left/turn-right), std::invalid_argument for bad maps or a model
  // whose hip height fits no length unit (units_per_metre).
  Simulation(const Model& model, const Scenario& scenario, const std::vector<PhaseMaps>& maps,
             const SimulationOptions& options = {});
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // Advances every avatar by one step of dt_s using `threads` worker threads (>= 1).
  void step(int threads = 1);

  // The whole state, for reading (crowd_state.h); the accessors below read from it.
  const CrowdState& state() const { return s_; }

  double time_s() const { return s_.time_s; }
  // How often each avatar senses the others (NavigationParams::sensing_hz rounded to whole steps).
  double sensing_hz() const { return 1 / (s_.sensing_every * s_.dt_s); }
  double dt_s() const { return s_.dt_s; }
  Navigation navigation() const { return options_.navigation.mode; }  // the options' mode after the scenario's
  double units_per_m() const { return options_.units_per_m; }  // model units per metre (resolved)
  int size() const { return s_.size; }

  // --- per avatar, for drawing ---
  const Pose& pose(int a) const { return s_.poses[idx(a)]; }  // world joints, model units (scaled)
  Eigen::Vector2d root_m(int a) const { return s_.position_m[idx(a)]; }  // root on the floor, metres
  double heading_rad(int a) const { return s_.propagation[idx(a)].heading_rad; }  // the legs' heading
  double desired_heading_rad(int a) const { return s_.heading[idx(a)].filtered_rad; }
  double scale(int a) const { return s_.scale[idx(a)]; }
  int group(int a) const { return s_.social.group[idx(a)]; }
  // Emotion: mu in [0, 1] from style_from (0) to style_to (1).
  double emotion(int a) const { return s_.mu[idx(a)]; }
  const std::string& style_from(int a) const { return s_.styles.names[idx(s_.style_a[idx(a)])]; }
  const std::string& style_to(int a) const { return s_.styles.names[idx(s_.style_b[idx(a)])]; }
  double turn(int a) const { return s_.turn[idx(a)]; }  // the turn morph, -1 (right) .. 1 (left)
  const Triple& oscillators(int a) const { return s_.oscillators[idx(a)]; }
  double oc1_phase_rad(int a) const { return synergy::oc1_phase_rad(s_, a); }  // atan2(-y'/omega0, y)
  double omega0(int a) const { return s_.omega0[idx(a)]; }
  double speed_scale(int a) const { return s_.speed_scale[idx(a)]; }  // speed modulation, 0 .. 1 (below min_speed: shorter strides)
  double cycle_s(int a) const { return s_.cycle_s[idx(a)]; }          // current gait period
  const std::vector<Eigen::Vector2d>& goals(int a) const { return s_.goals.points_m[idx(a)]; }
  int current_goal(int a) const { return s_.goals.index[idx(a)]; }  // == goals(a).size() when done
  bool goal_reached(int a) const { return s_.goals.reached[idx(a)] != 0; }
  const std::vector<Obstacle>& obstacles() const { return scenario_.obstacles; }
  // The scenario as given; its couplings as they are now (set_coupling may add some): couplings().
  const Scenario& scenario() const { return scenario_; }
  const std::vector<Coupling>& couplings() const { return s_.coupling.couplings; }
  const Model& model() const { return model_; }
  // The avatars' local joint transforms of the last step, one frame per avatar, unscaled (for
  // export: scale the skeleton's offsets and the root translation by scale(a)).
  const Clip& frames() const { return s_.frames; }

  // --- live controls ---
  // Intra-avatar coupling alpha (eq. 8), clamped to 0 .. 100 (the scenario file's range; NaN: 0).
  void set_alpha(double alpha);              // every avatar's
  void set_alpha(int a, double alpha);
  double alpha(int a) const { return s_.alpha[idx(a)]; }
  // Oc1 coupling between avatars: on/off and strength of every coupling of the scenario. Without
  // any, switching on adds a symmetric coupling for every group of two or more avatars.
  void set_coupling(bool on);
  void set_coupling_strength(double strength);
  void set_coupling_phase_gain(double gain);  // every coupling's phase term (0 .. 0.5)
  bool coupling_on() const { return s_.coupling.on; }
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
  double phase_spread(int group) const { return synergy::phase_spread(s_, group); }

  SimulationMetrics metrics() const;
  const SimulationTiming& timing() const { return timing_; }

 private:
  static size_t idx(int a) { return static_cast<size_t>(a); }
  // Calls part(begin, end, thread) over the avatars in chunks that `threads` threads take in turn
  // (a template, so the stages' lambdas are not wrapped in a std::function every step).
  template <class Part>
  void for_chunks(int threads, const Part& part);

  const Model& model_;
  FootContacts feet_;       // foot_contacts(model_): eq. 14's beta
  FootContacts walk_feet_;  // the same with SimulationOptions::lock_feet: the propagation
  Scenario scenario_;
  const std::vector<PhaseMaps>& maps_;
  SimulationOptions options_;
  CrowdState s_;
  NeighbourGrid grid_;
  UniformGrid contact_grid_;  // the metrics' (measure.h)
  std::vector<std::unique_ptr<SynthesisScratch>> scratch_;  // one per thread, allocated by it
  std::unique_ptr<WorkerPool> pool_;       // persistent workers for the steps
  SimulationTiming timing_;
  OscillatorGuard guard_;                  // every oscillator step goes through it (drive/guard.h)
};

// Reads a scenario file; see load_scenario (scenario.h). Throws ScenarioError.
inline Scenario load_scenario_file(const std::string& path) { return load_scenario(path); }

}  // namespace synergy
