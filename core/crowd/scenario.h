// Scenario files (*.json, see docs/scenarios.md): the avatars of a crowd simulation with their
// start, goals, styles, size and group; the couplings between avatars' oscillators; the emotion
// rules; static obstacles (circles and walls); duration and seed. One place knows the format: this file.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "crowd/navigation.h"
#include "util/error.h"

namespace synergy {

struct Model;

// A scenario could not be read, or does not fit the model: a FieldError (util/error.h). what()
// is "file: field: expected E, found F", e.g.
// "crossing.json: avatars[3].goal: expected [x, y], found [5]".
class ScenarioError : public FieldError {
 public:
  using FieldError::FieldError;
};

struct ScenarioAvatar {
  Eigen::Vector2d start_m{0, 0};
  std::optional<double> heading_rad;    // default: toward the first goal (else 0)
  std::vector<Eigen::Vector2d> goals_m; // visited in order; none: walk straight on
  std::string style = "normal";         // straight style it starts in
  double scale = 1;                     // size of the figure (1 = the model's skeleton)
  int group = 0;
  double speed = 1;                     // omega0 scale (eq. 10's omega0 times this)
  std::optional<double> phase_cycles;   // start phase of the oscillators, [0, 1); default: random
  int follow = -1;                      // index of the leader it follows, -1 none
  double follow_distance_m = 2;
  bool loop = false;                    // the goals visited over and over (a showcase's lap)
};

struct Obstacle {
  Eigen::Vector2d center_m{0, 0};
  double radius_m = 0.5;
};

// A wall: the straight segment from `from_m` to `to_m` (metres; "walls" in the file). The
// planner and the heading mode avoid its nearest point (plan.h, steer.h); the metrics count a
// root closer than SimulationOptions::wall_contact_m to it (measure.h).
struct Wall {
  Eigen::Vector2d from_m{0, 0};
  Eigen::Vector2d to_m{0, 0};
};

// The point of `w` nearest `p`.
Eigen::Vector2d nearest_point(const Wall& w, const Eigen::Vector2d& p);

// Coupling of the lowest-frequency oscillators (Oc1) between the avatars of a group (section 3.3):
// "symmetric" (every member to the group's mean Oc1 velocity, i.e. all-to-all divided by the
// group size) or "leader" (one-way, from `leader` to every other member). Off before `start_s`.
// `phase_gain` adds a phase term through the eigenfrequency (section 3.4: "the eigenfrequency can
// be made dependent on ... other agents"): omega0_i is scaled by 1 + phase_gain * R sin(psi -
// theta_i), theta_i avatar i's Oc1 phase, psi the leader's Oc1 phase (R = 1) or the group's
// circular mean (R its length, the Kuramoto mean field normalised by the member count). It moves
// the phase of the whole gait (all three oscillators share omega0), so the pose stays a gait.
struct Coupling {
  enum class Mode { symmetric, leader };
  int group = 0;
  Mode mode = Mode::symmetric;
  int leader = -1;        // avatar index, for Mode::leader
  double strength = 2.0;  // 1/s, eq. 8's velocity coupling on Oc1
  double phase_gain = 0;  // dimensionless, 0 .. 0.5
  double start_s = 0;
};

// mu = g(d) (section 3.4): avatars walking style `from` morph toward `to` as the nearest other
// avatar (of another group, or any) comes within threshold + ramp; `latch` keeps the largest mu
// reached (the emotion stays switched after the meeting).
struct EmotionRule {
  std::string from, to;
  double threshold_m = 2.5;
  double ramp_m = 1.5;
  bool latch = true;
  bool other_groups_only = true;
};

// The avatars of a generated scenario: "circle-swap" (N on a circle, spacing_m apart, each
// walking to the opposite point) or "plaza" (N at random places in a size_m square, each with
// `goals` random goals there); styles cycle through `styles`. Or "showcase": the model's own
// styles side by side, made when the model is known (showcase_avatars).
struct ScenarioGenerator {
  std::string type;
  int avatars = 16;
  double spacing_m = 1.5;
  double size_m = 40;
  int goals = 3;
  std::vector<std::string> styles = {"normal"};
};

struct Scenario {
  std::string name;
  std::string source;  // the file it was read from (names it in errors), "" if generated in code
  double duration_s = 20;
  std::uint64_t seed = 1;
  double dt_s = 1.0 / 120;
  // The curved walks the avatars morph toward to turn (eq. 14). "": the model's first style of
  // the role turn-left (turn-right); without both, the avatars turn by pivoting on the stance
  // foot (SynthesisContext::pivot_rate_rad_s).
  std::string left_style, right_style;
  // Eq. 14's balance of the left and right curved walks: with beta_auto (the default, "beta":
  // "auto"), each style's straight_beta, interpolated by the emotion; else `beta` for all.
  double beta = 0;
  bool beta_auto = true;
  std::optional<double> alpha;  // intra-avatar coupling of eq. 8 (default: SimulationOptions)
  std::optional<bool> speed_control;  // speed modulation on/off (default: NavigationParams)
  std::optional<double> speed_min;    // its slowest omega0 scale (default: NavigationParams)
  std::optional<bool> give_way;          // giving way on/off (default: NavigationParams)
  std::optional<bool> reciprocal_sides;  // reciprocal passing sides on/off (default: NavigationParams)
  std::optional<Navigation> navigation;  // "heading" or "planner" (default: NavigationParams)
  std::vector<ScenarioAvatar> avatars;
  std::vector<Obstacle> obstacles;
  std::vector<Wall> walls;
  std::vector<Coupling> couplings;
  std::vector<EmotionRule> emotions;
  // Generated scenarios (circle-swap, plaza) can be regenerated with another avatar count.
  std::optional<ScenarioGenerator> generator;
};

// Parses and validates a scenario. `file` names it in messages. Throws ScenarioError.
Scenario scenario_from_json(const std::string& text, const std::string& file);
// Reads and parses a file (ScenarioError, naming the file, also when it cannot be read).
Scenario load_scenario(const std::string& path);

// The avatars a generator makes (deterministic in `seed`). Circle: radius spacing * N / (2 pi),
// at least 5 m, everyone facing the centre. Throws std::invalid_argument for an unknown type or
// a count outside 1..1,000,000, and for a plaza of more than 10,000,000 goals (avatars x goals).
std::vector<ScenarioAvatar> generate_avatars(const ScenarioGenerator& g, std::uint64_t seed);

// The avatars of a "showcase" generator for `model`: one per straight style that walks forwards
// (StyleRole::straight, travel_deg 0), in the model's order, at most g.avatars, side by side on
// concentric circles about the origin (radii g.size_m, + g.spacing_m, ...), all starting on the
// negative y axis facing +x and walking their own circle anticlockwise, lap after lap (a lap of
// goals about 2 m apart, ScenarioAvatar::loop): lanes that never cross, whatever the styles'
// speeds.
// Start phases from the seed; every avatar its own group. Any model with such a style can run
// it. Throws std::invalid_argument when the model has none.
std::vector<ScenarioAvatar> showcase_avatars(const ScenarioGenerator& g, const Model& model);

// `s` ready to run with `model`: a showcase's avatars made (showcase_avatars), any other
// scenario as it is.
Scenario for_model(const Scenario& s, const Model& model);

// The circle-swap scenario for N avatars, with circle_swap_duration_s.
Scenario circle_swap_scenario(int avatars, double spacing_m = 1.5);
// Time to cross the circle's diameter at 1 m/s with half as much again for the detours, plus
// 30 s for the jam in the middle.
double circle_swap_duration_s(int avatars, double spacing_m);

// `avatars` on a square grid `spacing_m` apart, all facing +x with no goals (they walk straight
// on), styles cycling through `styles`, start phases drawn from `seed`: the crowd `synergy bench
// runtime` steps (with SimulationOptions::interaction off). Throws std::invalid_argument for a
// count outside 0..1,000,000 or no styles.
Scenario walking_grid_scenario(const std::vector<std::string>& styles, int avatars, double spacing_m,
                               std::uint64_t seed);

// A generated scenario again with another avatar count (everything else kept; a circle-swap
// gets circle_swap_duration_s for the new count). Throws
// ScenarioError(file, "generator", ...) if the scenario is not generated.
Scenario with_avatar_count(const Scenario& s, int avatars, const std::string& file);

// The scenario started slightly differently, to see how robust its outcome is (synergy bench
// avoidance): run 0 is `s` unchanged; run r > 0 has the seed s.seed + r (start phases the file
// does not give are drawn anew from it) and every start moved by up to jitter_m along x and
// along y (uniform, drawn from that seed). Goals, headings, styles and the rest are kept.
// Throws std::invalid_argument for a negative run or jitter.
Scenario perturbed_scenario(const Scenario& s, int run, double jitter_m);

}  // namespace synergy
