#include "crowd/simulation.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>

#include "synthesis/pose_batch.h"
#include "util/fast_math.h"
#include "util/file_io.h"
#include "util/random.h"

namespace synergy {

namespace {

constexpr double kPi = std::numbers::pi;
const double kNone = std::numeric_limits<double>::quiet_NaN();

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

// Coefficients of the four mixes an avatar blends: its two straight styles a and b (emotion
// mu: 0 = a, 1 = b, eq. 9), the balanced mix with the curved walks (eq. 14) and the turn morph
// (section 4.3, piecewise linear in turn). The composition is linear, so
//   turn_mix(balanced_mix(morph(b, a, mu), L, R, beta), L, R, turn) = ca A + cb B + cl L + cr R.
std::array<double, 4> mix_coefficients(double mu, double beta, double turn) {
  turn = std::clamp(turn, -1.0, 1.0);
  beta = std::clamp(beta, -1.0, 1.0);
  const double keep = 1 - std::abs(turn);  // share of the balanced mix
  std::array<double, 4> c = {keep * 0.75 * (1 - mu), keep * 0.75 * mu, keep * (1 + beta) / 8, keep * (1 - beta) / 8};
  if (turn >= 0)
    c[2] += turn;
  else
    c[3] -= turn;
  return c;
}

struct Simulation::Scratch {
  StyleMix mix;
  std::array<Eigen::VectorXd, kPoseLanes> signals;  // of a group of avatars posed at once
  std::array<PoseRequest, kPoseLanes> group;
  Eigen::MatrixXd maps;
  std::vector<OscState> states = std::vector<OscState>(3);
};

Simulation::Simulation(const Model& model, const Scenario& scenario, const std::vector<PhaseMaps>& maps,
                       const SimulationOptions& options)
    : model_(model), feet_(foot_contacts(model)), scenario_(scenario), maps_(maps), options_(options) {
  if (maps_.size() != 3 || model.source_count() != 3)
    throw std::invalid_argument("Simulation: needs a 3-source model and its 3 oscillators' maps");
  n_ = static_cast<int>(scenario_.avatars.size());
  dt_ = scenario_.dt_s;
  if (scenario_.speed_control) options_.navigation.speed_control = *scenario_.speed_control;
  if (scenario_.speed_min) options_.navigation.min_speed = *scenario_.speed_min;
  if (scenario_.give_way) options_.navigation.give_way = *scenario_.give_way;
  if (scenario_.reciprocal_sides) options_.navigation.reciprocal_sides = *scenario_.reciprocal_sides;
  build_styles();
  build_avatars();
  scratch_.resize(1);
  update_metrics();
}

Simulation::~Simulation() = default;

void Simulation::build_styles() {
  const std::string file = scenario_.source.empty() ? scenario_.name : scenario_.source;
  auto add = [&](const std::string& name, const std::string& field) {
    const int s = style_index(name);
    if (s < 0) {
      std::string have;
      for (const auto& st : model_.styles) have += (have.empty() ? "" : ", ") + st.name;
      throw ScenarioError(file, field, "no style '" + name + "' in the model (it has " + have + ")");
    }
    return s;
  };
  left_ = add(scenario_.left_style, "turn_left_style");
  right_ = add(scenario_.right_style, "turn_right_style");
  for (size_t s = 0; s < styles_.size(); ++s) style_beta_[s] = straight_beta_of(static_cast<int>(s));
  style_a_.resize(idx(n_));
  style_b_.resize(idx(n_));
  rule_.assign(idx(n_), -1);
  for (int a = 0; a < n_; ++a) {
    const std::string field = "avatars[" + std::to_string(a) + "].style";
    style_a_[idx(a)] = style_b_[idx(a)] = add(scenario_.avatars[idx(a)].style, field);
    for (size_t r = 0; r < scenario_.emotions.size(); ++r)
      if (scenario_.emotions[r].from == scenario_.avatars[idx(a)].style) {
        rule_[idx(a)] = static_cast<int>(r);
        style_b_[idx(a)] = add(scenario_.emotions[r].to, "emotions[" + std::to_string(r) + "].to");
        break;
      }
  }
}

int Simulation::style_index(const std::string& name) {
  for (size_t i = 0; i < style_names_.size(); ++i)
    if (style_names_[i] == name) return static_cast<int>(i);
  const int s = model_.find_style(name);
  if (s < 0) return -1;
  styles_.push_back(style_mix(model_, s, options_.drive));
  style_names_.push_back(name);
  style_period_s_.push_back(1.0 / model_.styles[static_cast<size_t>(s)].frequency_hz);
  const int added = static_cast<int>(styles_.size()) - 1;
  style_beta_.push_back(left_ >= 0 && right_ >= 0 ? straight_beta_of(added) : 0.0);
  return added;
}

double Simulation::straight_beta_of(int style) const {
  if (!scenario_.beta_auto) return scenario_.beta;
  const int n = model_.sample_count();
  return straight_beta(model_, feet_, maps_cycle(maps_, styles_[idx(style)], n), maps_cycle(maps_, styles_[idx(left_)], n),
                       maps_cycle(maps_, styles_[idx(right_)], n));
}

void Simulation::set_styles(const std::string& from, const std::string& to) {
  for (int a = 0; a < n_; ++a) set_styles(a, from, to);
}

void Simulation::set_styles(int a, const std::string& from, const std::string& to) {
  const int f = style_index(from), t = style_index(to);
  if (f < 0 || t < 0)
    throw std::invalid_argument("no style '" + (f < 0 ? from : to) + "' in the model");
  style_a_.at(idx(a)) = f;
  style_b_.at(idx(a)) = t;
  rule_.at(idx(a)) = -1;
}

void Simulation::build_avatars() {
  const size_t n = idx(n_);
  osc_.resize(n);
  props_.resize(n);
  poses_.resize(n);
  frames_.skeleton = model_.skeleton;
  frames_.up_axis = model_.up_axis;
  frames_.frame_time_s = dt_;
  frames_.resize(n_);
  group_.resize(n);
  follow_.resize(n);
  goal_index_.assign(n, 0);
  scale_.resize(n);
  speed_.resize(n);
  alpha_.assign(n, scenario_.alpha ? *scenario_.alpha : options_.alpha);
  mu_.assign(n, 0);
  mu_target_.assign(n, 0);
  mu_override_.assign(n, kNone);
  turn_.assign(n, 0);
  omega_.resize(n);
  cycle_.resize(n);
  follow_distance_.resize(n);
  follow_integral_.assign(n, 0);
  follow_scale_.assign(n, 1);
  follow_scale_lp_.assign(n, 1);
  follow_ff_.assign(n, 1);
  oc1_force_.assign(n, 0);
  goals_.resize(n);
  goal_now_.resize(n);
  goal_count_.assign(n, 0);
  reached_.assign(n, 0);
  orbit_rad_.assign(n, 0);
  straight_until_s_.assign(n, -1);
  last_heading_rad_.assign(n, 0);
  caught_up_.assign(n, 0);
  heading_.resize(n);
  pos_.resize(n);
  pos_next_.resize(n);
  vel_.assign(n, Eigen::Vector2d::Zero());
  nearest_m_.assign(n, 1e300);
  sensed_rate_.assign(n, 0);
  sensed_speed_.assign(n, 1);
  sensed_emotion_m_.assign(n, 1e300);
  {
    const double hz = options_.navigation.sensing_hz;
    const double every = hz > 0 ? std::round(1 / (hz * dt_)) : 1;
    sensing_every_ = static_cast<int>(std::clamp(every, 1.0, 1000.0));
  }
  follow_error_.assign(n, -1);
  new_collisions_.assign(n, 0);
  contacts_.assign(n, {-1, -1, -1, -1});
  const double upm = options_.units_per_m;
  for (int a = 0; a < n_; ++a) {
    const ScenarioAvatar& s = scenario_.avatars[idx(a)];
    const size_t i = idx(a);
    group_[i] = s.group;
    follow_[i] = s.follow;
    follow_distance_[i] = s.follow_distance_m;
    scale_[i] = s.scale;
    speed_[i] = s.speed;
    goals_[i] = s.goals_m;
    goal_count_[i] = static_cast<int>(s.goals_m.size());
    goal_now_[i] = s.goals_m.empty() ? Eigen::Vector2d::Zero() : s.goals_m.front();
    double heading = 0;
    if (s.heading_rad)
      heading = *s.heading_rad;
    else if (!s.goals_m.empty() && (s.goals_m[0] - s.start_m).norm() > 1e-9)
      heading = std::atan2(s.goals_m[0].y() - s.start_m.y(), s.goals_m[0].x() - s.start_m.x());
    heading_[i] = {heading, heading, 0};
    // The figure walks unscaled in its own floor coordinates; world = scale x those.
    props_[i].ground = s.start_m * upm / s.scale;
    props_[i].heading_rad = heading;
    last_heading_rad_[i] = heading;
    pos_[i] = s.start_m;
    const StyleMix& mix = styles_[idx(style_a_[i])];
    omega_[i] = mix.omega0 * s.speed;
    cycle_[i] = style_period_s_[idx(style_a_[i])] / s.speed;
    const double u = s.phase_cycles ? *s.phase_cycles : unit_random(scenario_.seed, static_cast<std::uint64_t>(a));
    for (int j = 0; j < 3; ++j) {
      const PhaseMaps& p = maps_[idx(j)];
      osc_[i][idx(j)] = p.cycle_state(static_cast<int>(u * p.cycle_samples()) % p.cycle_samples(), omega_[i]);
    }
    poses_[i].positions.resize(model_.skeleton.joints.size());
    poses_[i].orientations.resize(model_.skeleton.joints.size());
  }
  coupling_target_.assign(scenario_.couplings.size(), 0);
  coupling_phase_.assign(scenario_.couplings.size(), 0);
  coupling_order_.assign(scenario_.couplings.size(), 0);
  phase_scale_.assign(n, 1);
  speed_scale_.assign(n, 1);
  coupling_members_.assign(scenario_.couplings.size(), 0);
  for (size_t c = 0; c < scenario_.couplings.size(); ++c)
    for (int a = 0; a < n_; ++a) coupling_members_[c] += group_[idx(a)] == scenario_.couplings[c].group;
  double period = 0;
  for (int a = 0; a < n_; ++a) period += cycle_[idx(a)];
  sync_cycle_s_ = n_ > 0 ? period / n_ : 1;
}

void Simulation::run_blocks(int threads, void (Simulation::*part)(int, int, Scratch&)) {
  threads = std::max(1, std::min(threads, n_ / 32 + 1));
  if (static_cast<int>(scratch_.size()) < threads) scratch_.resize(idx(threads));
  for (Scratch& s : scratch_)
    if (s.signals[0].size() != model_.signal_count()) {
      for (Eigen::VectorXd& x : s.signals) x.resize(model_.signal_count());
      s.maps.resize(model_.signal_count(), 3);
      s.mix = styles_[0];
    }
  if (threads == 1) {
    (this->*part)(0, n_, scratch_[0]);
    return;
  }
  if (!pool_) pool_ = std::make_unique<WorkerPool>();
  pool_->run(threads, [this, part, threads](int t) {
    const int b = static_cast<int>(static_cast<long long>(n_) * t / threads);
    const int e = static_cast<int>(static_cast<long long>(n_) * (t + 1) / threads);
    (this->*part)(b, e, scratch_[idx(t)]);
  });
}

void Simulation::update_coupling_targets() {
  const bool any = coupling_on_ && !scenario_.couplings.empty();
  bool active = false;
  for (size_t c = 0; c < scenario_.couplings.size(); ++c) {
    const Coupling& k = scenario_.couplings[c];
    if (!coupling_on_ || time_s_ < k.start_s) {
      coupling_target_[c] = kNone;
      continue;
    }
    active = true;
    if (k.mode == Coupling::Mode::leader) {
      coupling_target_[c] = osc_[idx(k.leader)][0].v;
      coupling_phase_[c] = oc1_phase_rad(k.leader);
      coupling_order_[c] = 1;
    } else {
      // The group's mean Oc1 velocity and its Oc1 mean field R e^{i psi}, in avatar order.
      double sum = 0, re = 0, im = 0;
      for (int a = 0; a < n_; ++a)
        if (group_[idx(a)] == k.group) {
          sum += osc_[idx(a)][0].v;
          const double theta = oc1_phase_rad(a);
          re += std::cos(theta), im += std::sin(theta);
        }
      const double m = std::max(coupling_members_[c], 1);
      coupling_target_[c] = sum / m;
      coupling_phase_[c] = std::atan2(im, re);
      coupling_order_[c] = std::hypot(re, im) / m;
    }
  }
  if (any && active && !coupling_since_s_) {
    coupling_since_s_ = time_s_;
    last_unsynced_s_ = time_s_;
  }
  if (!active) coupling_since_s_.reset();
}

void Simulation::navigate_range(int begin, int end, Scratch&) {
  const NavigationParams& nav = options_.navigation;
  const double radius = nav.neighbour_radius_m;
  // Avatars in their own order: the twenty-odd per-avatar arrays read and written here stream
  // through the cache, while the neighbours' positions and velocities, kept in cell order, fit in
  // it (10,000 avatars: 0.3 MB). Cell order, tried first, missed the cache on every one of those
  // arrays (bench navigation, 10,000 avatars, 1 thread: 9.4 ms a step in cell order, 6.8 ms in
  // avatar order). Each avatar's results depend only on the step's positions and velocities.
  for (int a = begin; a < end; ++a) {
    const size_t i = idx(a);
    const Eigen::Vector2d p = pos_[i];
    const double phi = heading_[i].desired_rad;
    const Eigen::Vector2d hv(std::cos(phi), std::sin(phi));  // once, not per neighbour
    // The avatar's actual motion (low-passed velocity): orbit breaking, speed modulation and the
    // heading the legs produce look along it.
    const Eigen::Vector2d vi = vel_[i];
    const double vn = vi.norm();
    // Goal (a follower's goal is its leader), then neighbours and obstacles.
    double rate = 0;
    const int leader = follow_[i];
    if (leader >= 0) {
      rate += nav.goal_gain * h_goal(hv, p, pos_[idx(leader)]);
    } else if (goal_index_[i] < goal_count_[i]) {
      const Eigen::Vector2d g = goal_now_[i];
      if ((g - p).norm() <= nav.goal_radius_m) {
        if (++goal_index_[i] == goal_count_[i]) {
          reached_[i] = 1;
        } else {
          goal_now_[i] = goals_[i][idx(goal_index_[i])];
        }
      } else if (time_s_ < straight_until_s_[i]) {
        // Breaking an orbit (below): the desired heading goes back to the direction of travel.
        if (vn > 0.3) rate += nav.goal_gain * (hv.x() * vi.y() - hv.y() * vi.x()) / vn;  // sin(travel - desired)
      } else {
        rate += nav.goal_gain * h_goal(hv, p, g);
        // A goal inside the circle the legs walk at the full turn is circled for ever (slowing
        // does not help: omega0 scales stride and turn alike). Once an avatar near its goal has
        // turned a full revolution at the full turn, it walks straight on for a few cycles and
        // comes back from farther out (NavigationParams::orbit_m).
        // Signed: the heading's swing within each step cancels out.
        if ((g - p).norm() < nav.orbit_m && std::abs(turn_[i]) > 0.99) {
          orbit_rad_[i] += props_[i].heading_rad - last_heading_rad_[i];
          if (std::abs(orbit_rad_[i]) > 2 * kPi) {
            straight_until_s_[i] = time_s_ + nav.orbit_straight_cycles * cycle_[i];
            orbit_rad_[i] = 0;
          }
        } else {
          orbit_rad_[i] = 0;
        }
      }
    }
    last_heading_rad_[i] = props_[i].heading_rad;
    const int rule = rule_[i];
    // The others, sensed on this avatar's turn (staggered by index; every avatar on the first
    // step) and held in between (NavigationParams::sensing_hz).
    if (steps_ == 0 || (steps_ + a) % sensing_every_ == 0) {
      const bool other_groups = rule >= 0 && scenario_.emotions[idx(rule)].other_groups_only;
      double nearest = 1e300, nearest_for_emotion = 1e300;
      // Speed modulation looks along the motion (the desired heading while it hardly moves).
      const Eigen::Vector2d walk = vn > 0.05 ? Eigen::Vector2d(vi / vn) : hv;
      double sensed = 0, speed = 1;
      int new_hits = 0;
      std::array<int, 4> contacts = {-1, -1, -1, -1};
      int n_contacts = 0;
      double strongest_pcoll = 0;
      grid_.for_each_neighbour_sorted(a, radius, [&](int j, int k) {
        const Eigen::Vector2d& pj = grid_.sorted_position(k);
        const Eigen::Vector2d& vj = sorted_vel_[idx(k)];
        const Eigen::Vector2d d = pj - p;
        const double dist = d.norm();
        nearest = std::min(nearest, dist);
        if (!other_groups || group_[idx(j)] != group_[i]) nearest_for_emotion = std::min(nearest_for_emotion, dist);
        const Eigen::Vector2d vr = vj - vi;
        sensed += nav.avoid_gain *
                  h_avoid(hv, d, dist, dist, nav, nav.avoid_clearance_m, nav.reciprocal_sides ? &vr : nullptr);
        const double hp = h_pcoll(hv, p, vi, pj, vj, nav, nav.avoid_clearance_m, nav.reciprocal_sides);
        if (!nav.strongest_pcoll_only) {
          sensed += nav.pcoll_gain * hp;
        } else if (std::abs(hp) > std::abs(strongest_pcoll)) {
          strongest_pcoll = hp;
        }
        if (nav.speed_control) speed = std::min(speed, speed_for_obstacle_ahead(walk, d, vr, nav, j < a));
        if (j > a && dist < options_.collision_m) {
          const auto& old = contacts_[i];
          if (std::find(old.begin(), old.end(), j) == old.end()) ++new_hits;
          if (n_contacts < 4) contacts[idx(n_contacts++)] = j;
        }
      });
      sensed_rate_[i] = sensed + nav.pcoll_gain * strongest_pcoll;
      sensed_speed_[i] = speed;
      sensed_emotion_m_[i] = nearest_for_emotion;
      nearest_m_[i] = nearest;
      new_collisions_[i] = new_hits;
      contacts_[i] = contacts;
    } else {
      new_collisions_[i] = 0;
    }
    rate += sensed_rate_[i];
    const double speed = sensed_speed_[i];
    for (const Obstacle& o : scenario_.obstacles) {
      const Eigen::Vector2d d = o.center_m - p;
      const double surface = std::max(0.0, d.norm() - o.radius_m);
      rate += nav.avoid_gain * h_avoid(hv, d, surface, nav, o.radius_m + nav.avoid_clearance_m);
    }
    {  // slow down at once, speed up over about a cycle
      const double tau = (speed < speed_scale_[i] ? nav.slow_down_cycles : nav.speed_up_cycles) * cycle_[i];
      speed_scale_[i] += (speed - speed_scale_[i]) * std::min(1.0, dt_ / std::max(tau, dt_));
    }
    // The heading the legs produce: the direction the avatar actually moves in (its velocity over
    // about half a cycle), the pelvis's yaw while it hardly moves. The yaw swings with every step
    // and differs from the direction of travel by a degree or so; fed back, that offset walks a
    // "straight" avatar sideways.
    double actual = props_[i].heading_rad;
    if (nav.heading_from_velocity && vn > 0.3) actual += wrap_angle(fast_atan2(vi.y(), vi.x()) - actual);
    const HeadingStep h = heading_control(heading_[i], rate, actual, cycle_[i], dt_, nav);
    heading_[i] = h.state;
    turn_[i] = h.turn;

    // Emotion mu = g(d), latched if the rule says so, low-passed over about one cycle.
    if (rule >= 0) {
      const EmotionRule& r = scenario_.emotions[idx(rule)];
      const double g = emotion_of_distance(sensed_emotion_m_[i], r.threshold_m, r.ramp_m);
      mu_target_[i] = r.latch ? std::max(mu_target_[i], g) : g;
    }
    const double target = std::isnan(mu_override_[i]) ? mu_target_[i] : mu_override_[i];
    const double tau = options_.emotion_time_constant_cycles * cycle_[i];
    mu_[i] += (target - mu_[i]) * std::min(1.0, dt_ / std::max(tau, dt_));

    // Follower: eigenfrequency from the distance to the leader.
    if (leader >= 0) {
      const Eigen::Vector2d to_leader = pos_[idx(leader)] - p;
      const double d = to_leader.norm();
      // dd/dt from the actual (low-passed) velocities; the feed-forward compares the speeds with
      // the scale low-passed like the velocities (same lag), then follows over one cycle.
      const double rate = d > 1e-9 ? to_leader.dot(vel_[idx(leader)] - vel_[i]) / d : 0;
      const double half = std::min(1.0, dt_ / (0.5 * cycle_[i]));
      follow_scale_lp_[i] += (follow_scale_[i] - follow_scale_lp_[i]) * half;
      const double ff = follower_feedforward(follow_scale_lp_[i], vel_[idx(leader)].norm(), vel_[i].norm(),
                                             follow_ff_[i], options_.follower);
      follow_ff_[i] += (ff - follow_ff_[i]) * std::min(1.0, dt_ / cycle_[i]);
      const FollowerStep f =
          follower_control(follow_integral_[i], d, rate, follow_distance_[i], follow_ff_[i], dt_, options_.follower);
      follow_integral_[i] = f.integral;
      follow_scale_[i] = f.omega_scale;
      const double err = std::abs(d - follow_distance_[i]) / follow_distance_[i];
      if (err <= 0.1) caught_up_[i] = 1;
      if (caught_up_[i]) follow_error_[i] = std::max(follow_error_[i], err);
    }

    // Oc1 coupling force (eq. 8's velocity coupling, between avatars).
    // Phase term: the eigenfrequency scaled by 1 + gain R sin(psi - theta_i) (section 3.4).
    double force = 0, phase_scale = 1;
    for (size_t c = 0; c < scenario_.couplings.size(); ++c) {
      const Coupling& k = scenario_.couplings[c];
      if (std::isnan(coupling_target_[c]) || k.group != group_[i] || (k.mode == Coupling::Mode::leader && k.leader == a))
        continue;
      force += k.strength * (coupling_target_[c] - osc_[i][0].v);
      if (k.phase_gain > 0)
        phase_scale += k.phase_gain * coupling_order_[c] * std::sin(coupling_phase_[c] - oc1_phase_rad(a));
    }
    oc1_force_[i] = force;
    phase_scale_[i] = std::max(phase_scale, 0.2);
  }
}

void Simulation::synthesize_range(int begin, int end, Scratch& s) {
  const double upm = options_.units_per_m;
  const StyleMix& L = styles_[idx(left_)];
  const StyleMix& R = styles_[idx(right_)];
  // In groups of kPoseLanes avatars: their mixes and joint signals, then their poses at once
  // (the same numbers as one at a time: synthesis/pose_batch.h), then each one's propagation,
  // oscillators and motion.
  for (int g = begin; g < end; g += kPoseLanes) {
    const int count = std::min(kPoseLanes, end - g);
    for (int l = 0; l < count; ++l) {
      const int a = g + l;
      const size_t i = idx(a);
      const StyleMix& A = styles_[idx(style_a_[i])];
      const StyleMix& B = styles_[idx(style_b_[i])];
      const double beta =
          (1 - mu_[i]) * style_beta_[idx(style_a_[i])] + mu_[i] * style_beta_[idx(style_b_[i])];
      const std::array<double, 4> c = mix_coefficients(mu_[i], beta, turn_[i]);
      s.mix.weights = c[0] * A.weights + c[1] * B.weights + c[2] * L.weights + c[3] * R.weights;
      s.mix.means = c[0] * A.means + c[1] * B.means + c[2] * L.means + c[3] * R.means;
      const double omega_mix =
          c[0] * A.omega0 + c[1] * B.omega0 + c[2] * L.omega0 + c[3] * R.omega0;
      const double period_mix =
          c[0] * style_period_s_[idx(style_a_[i])] + c[1] * style_period_s_[idx(style_b_[i])] +
          c[2] * style_period_s_[idx(left_)] + c[3] * style_period_s_[idx(right_)];
      const double omega =
          omega_mix * speed_[i] * follow_scale_[i] * phase_scale_[i] * speed_scale_[i];
      s.mix.omega0 = omega;
      omega_[i] = omega;
      cycle_[i] = period_mix * omega_mix / omega;
      for (int j = 0; j < 3; ++j) s.states[idx(j)] = osc_[i][idx(j)];
      joint_signals_table(maps_, s.mix, s.states, s.signals[idx(l)], s.maps);
      s.group[idx(l)] = {&s.signals[idx(l)], props_[i].ground, props_[i].heading_rad, a,
                         &poses_[i]};
    }
    pose_frames(model_, std::span(s.group.data(), idx(count)), frames_);
    for (int a = g; a < g + count; ++a) {
      const size_t i = idx(a);
      propagate_posed(model_, feet_, props_[i], frames_, a, poses_[i]);
      const double k = scale_[i];
      if (k != 1)
        for (auto& q : poses_[i].positions) q *= k;
      const VdpParams vp{options_.drive.lambda, options_.drive.k, omega_[i]};
      osc_[i] = guard_.step(osc_[i], {vp, vp, vp}, alpha_[i], dt_, {oc1_force_[i], 0, 0});
      // Root on the floor in metres, and its velocity low-passed over half a cycle (eq. 13 uses
      // the avatars' actual motion; the low-pass removes most of the sway within a step).
      const Eigen::Vector2d next = props_[i].ground * k / upm;
      const Eigen::Vector2d v = (next - pos_[i]) / dt_;
      pos_next_[i] = next;
      vel_[i] += (v - vel_[i]) * std::min(1.0, dt_ / (0.5 * cycle_[i]));
    }
  }
}

void Simulation::step(int threads) {
  auto t0 = std::chrono::steady_clock::now();
  grid_.build(pos_, options_.navigation.neighbour_radius_m);
  sorted_vel_.resize(idx(n_));  // the velocities in the grid's cell order (sequential reads)
  for (size_t k = 0; k < idx(n_); ++k) sorted_vel_[k] = vel_[idx(grid_.order()[k])];
  timing_.grid_s += seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  update_coupling_targets();
  run_blocks(threads, &Simulation::navigate_range);
  timing_.navigation_s += seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  run_blocks(threads, &Simulation::synthesize_range);
  timing_.synthesis_s += seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  pos_.swap(pos_next_);
  time_s_ += dt_;
  ++steps_;
  update_metrics();
  timing_.metrics_s += seconds_since(t0);
  ++timing_.steps;
}

void Simulation::update_metrics() {
  for (int a = 0; a < n_; ++a) {
    collisions_ += new_collisions_[idx(a)];
    min_distance_m_ = std::min(min_distance_m_, nearest_m_[idx(a)]);
    max_follow_error_ = std::max(max_follow_error_, follow_error_[idx(a)]);
  }
  if (coupling_since_s_ && coupled_spread() >= options_.sync_threshold_rad) last_unsynced_s_ = time_s_;
}

double Simulation::oc1_phase_rad(int a) const {
  const OscState& s = osc_[idx(a)][0];
  return std::atan2(-s.v / omega_[idx(a)], s.y);
}

double Simulation::phase_spread(int group) const {
  double c = 0, s = 0;
  int members = 0;
  for (int a = 0; a < n_; ++a)
    if (group_[idx(a)] == group) {
      const double p = oc1_phase_rad(a);
      c += std::cos(p), s += std::sin(p), ++members;
    }
  if (members < 2) return 0;
  const double mean = std::atan2(s, c);
  double spread = 0;
  for (int a = 0; a < n_; ++a)
    if (group_[idx(a)] == group) spread = std::max(spread, std::abs(wrap_angle(oc1_phase_rad(a) - mean)));
  return spread;
}

double Simulation::coupled_spread() const {
  double spread = 0;
  for (const Coupling& k : scenario_.couplings) spread = std::max(spread, phase_spread(k.group));
  return spread;
}

SimulationMetrics Simulation::metrics() const {
  SimulationMetrics m;
  m.avatars = n_;
  m.steps = steps_;
  m.seconds = time_s_;
  m.collisions = collisions_;
  if (min_distance_m_ < 1e299) m.min_distance_m = min_distance_m_;
  for (int a = 0; a < n_; ++a) {
    if (!goals_[idx(a)].empty() && follow_[idx(a)] < 0) ++m.goals_total;
    if (reached_[idx(a)]) ++m.goals_reached;
  }
  if (coupling_since_s_ && last_unsynced_s_ && coupled_spread() < options_.sync_threshold_rad)
    m.sync_cycles = (*last_unsynced_s_ + dt_ - *coupling_since_s_) / sync_cycle_s_;
  if (max_follow_error_ >= 0) m.follow_distance_error = max_follow_error_;
  m.phase_spread_rad = coupling_since_s_ ? coupled_spread() : 0;
  m.guard = guard_.counts();
  return m;
}

// alpha is clamped to the scenario file's range, 0 .. 100 (docs/robustness.md); NaN gives 0.
static double alpha_in_range(double alpha) { return std::isnan(alpha) ? 0.0 : std::clamp(alpha, 0.0, 100.0); }
void Simulation::set_alpha(double alpha) { std::fill(alpha_.begin(), alpha_.end(), alpha_in_range(alpha)); }
void Simulation::set_alpha(int a, double alpha) { alpha_.at(idx(a)) = alpha_in_range(alpha); }

void Simulation::set_coupling(bool on) {
  if (on && scenario_.couplings.empty()) {
    std::vector<int> groups = group_;
    std::sort(groups.begin(), groups.end());
    for (size_t i = 0; i < groups.size(); ++i) {
      const bool first = i == 0 || groups[i] != groups[i - 1];
      const bool pair = i + 1 < groups.size() && groups[i + 1] == groups[i];
      if (first && pair) {
        Coupling k;
        k.group = groups[i];
        k.start_s = time_s_;
        scenario_.couplings.push_back(k);
      }
    }
    coupling_target_.assign(scenario_.couplings.size(), kNone);
    coupling_phase_.assign(scenario_.couplings.size(), 0);
    coupling_order_.assign(scenario_.couplings.size(), 0);
    coupling_members_.assign(scenario_.couplings.size(), 0);
    for (size_t c = 0; c < scenario_.couplings.size(); ++c)
      for (int a = 0; a < n_; ++a) coupling_members_[c] += group_[idx(a)] == scenario_.couplings[c].group;
  }
  coupling_on_ = on;
}

void Simulation::set_coupling_strength(double strength) {
  for (Coupling& c : scenario_.couplings) c.strength = strength;
}

void Simulation::set_coupling_phase_gain(double gain) {
  for (Coupling& c : scenario_.couplings) c.phase_gain = std::clamp(gain, 0.0, 0.5);
}

void Simulation::set_emotion_override(std::optional<double> mu) {
  std::fill(mu_override_.begin(), mu_override_.end(), mu ? std::clamp(*mu, 0.0, 1.0) : kNone);
}
void Simulation::set_emotion_override(int a, std::optional<double> mu) {
  mu_override_.at(idx(a)) = mu ? std::clamp(*mu, 0.0, 1.0) : kNone;
}
void Simulation::set_speed(double s) { std::fill(speed_.begin(), speed_.end(), std::clamp(s, 0.2, 5.0)); }
void Simulation::set_speed(int a, double s) { speed_.at(idx(a)) = std::clamp(s, 0.2, 5.0); }

}  // namespace synergy

