#include "crowd/simulation.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>

#include "crowd/plan.h"
#include "crowd/setup.h"
#include "crowd/social.h"
#include "crowd/steer.h"

namespace synergy {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

FootContacts walking_feet(const Model& model, bool lock) {
  FootContacts f = foot_contacts(model);
  f.lock = f.lock && lock;
  return f;
}

// alpha is clamped to the scenario file's range, 0 .. 100 (docs/robustness.md); NaN gives 0.
double alpha_in_range(double alpha) { return std::isnan(alpha) ? 0.0 : std::clamp(alpha, 0.0, 100.0); }
double mu_or_none(std::optional<double> mu) {
  return mu ? std::clamp(*mu, 0.0, 1.0) : std::numeric_limits<double>::quiet_NaN();
}

// Avatars per chunk the threads take in turn.
constexpr int kChunk = 128;

}  // namespace

Simulation::Simulation(const Model& model, const Scenario& scenario, const std::vector<PhaseMaps>& maps,
                       const SimulationOptions& options)
    : model_(model),
      feet_(foot_contacts(model)),
      walk_feet_(walking_feet(model, options.lock_feet)),
      scenario_(for_model(scenario, model)),
      maps_(maps),
      options_(options) {
  if (maps_.size() != 3 || model.source_count() != 3)
    throw std::invalid_argument("Simulation: expected a 3-source model and its 3 oscillators' maps, found " +
                                std::to_string(model.source_count()) + " sources and " + std::to_string(maps_.size()) +
                                " maps");
  if (options_.units_per_m <= 0) options_.units_per_m = units_per_metre(model);
  NavigationParams& nav = options_.navigation;
  if (scenario_.speed_control) nav.speed_control = *scenario_.speed_control;
  if (scenario_.speed_min) nav.min_speed = *scenario_.speed_min;
  if (scenario_.give_way) nav.give_way = *scenario_.give_way;
  if (scenario_.reciprocal_sides) nav.reciprocal_sides = *scenario_.reciprocal_sides;
  if (scenario_.navigation) nav.mode = *scenario_.navigation;
  s_ = make_crowd_state({model_, feet_, maps_, scenario_, options_.drive}, options_);
  s_.metrics.collision_m = options_.collision_m;
  s_.metrics.close_m = options_.close_m;
  s_.metrics.wall_contact_m = options_.wall_contact_m;
  // The start is drawn posed (a pose at the start state, not a step).
  const SynthesisContext context{model_, walk_feet_, maps_, options_.drive, options_.units_per_m, guard_, nav.min_speed,
                                 nav.max_turn_rate_rad_s};
  for_chunks(1, [&](int begin, int end, int t) {
    pose_in_place(s_, context, *scratch_[static_cast<size_t>(t)], begin, end);
  });
  // The start counts as a step of the metrics; its grid is the first step's.
  if (options_.interaction) {
    build_neighbour_grid(s_, nav.neighbour_radius_m, grid_, nav.mode == Navigation::planner);
    contact_grid_.build(s_.position_m, options_.contact_search_m);
    measure_contacts(s_, contact_grid_, options_.contact_search_m, scenario_.walls, 0, s_.size);
  }
  measure(s_, options_.sync_threshold_rad);
}

Simulation::~Simulation() = default;

template <class Part>
void Simulation::for_chunks(int threads, const Part& part) {
  // The threads take chunks of avatars in turn: on a shared machine one thread may be slowed
  // for a while, and the other then steps more chunks instead of waiting for it. No more threads
  // than chunks: a thread with nothing to step would only cost its wake-up.
  const int n = s_.size;
  const int chunks = (n + kChunk - 1) / kChunk;
  threads = std::max(1, std::min(threads, chunks));
  if (static_cast<int>(scratch_.size()) < threads) scratch_.resize(static_cast<size_t>(threads));
  // Each thread's scratch is allocated by that thread, so the buffers two threads write for
  // every avatar are not neighbours on one heap (where they would share cache lines at their
  // edges) and live in memory that thread touched first.
  const auto own_scratch = [&](int t) {
    std::unique_ptr<SynthesisScratch>& sc = scratch_[static_cast<size_t>(t)];
    if (!sc) sc = std::make_unique<SynthesisScratch>();
    sc->fit(model_, s_.styles.mixes.front());
  };
  if (threads == 1) {
    own_scratch(0);
    part(0, n, 0);
    return;
  }
  if (!pool_) pool_ = std::make_unique<WorkerPool>();
  std::atomic<int> next{0};
  pool_->run(threads, [&](int t) {
    own_scratch(t);
    for (int c; (c = next.fetch_add(1, std::memory_order_relaxed)) < chunks;)
      part(c * kChunk, std::min(n, (c + 1) * kChunk), t);
  });
}

void Simulation::step(int threads) {
  // The neighbour grid of the step's start was built at the end of the last step (or by the
  // constructor), from the same positions and velocities.
  const NavigationParams& nav = options_.navigation;
  auto t0 = std::chrono::steady_clock::now();
  if (options_.interaction) {
    couple_groups(s_);
    const SocialParams social_params{scenario_.emotions, options_.follower, options_.emotion_time_constant_cycles};
    const bool planner = nav.mode == Navigation::planner;
    for_chunks(threads, [&](int begin, int end, int) {
      sense(s_, grid_, nav, scenario_.emotions, begin, end);
      if (planner) plan(s_, grid_, nav, scenario_.obstacles, scenario_.walls, options_.units_per_m, begin, end);
      steer(s_, nav, scenario_.obstacles, scenario_.walls, begin, end);
      social(s_, social_params, begin, end);
    });
  }
  timing_.navigation_s += seconds_since(t0);

  t0 = std::chrono::steady_clock::now();
  const SynthesisContext context{model_, walk_feet_, maps_, options_.drive, options_.units_per_m, guard_, nav.min_speed,
                                 nav.max_turn_rate_rad_s};
  for_chunks(threads, [&](int begin, int end, int t) {
    synthesize(s_, context, *scratch_[static_cast<size_t>(t)], begin, end);
  });
  timing_.synthesis_s += seconds_since(t0);

  advance(s_);
  t0 = std::chrono::steady_clock::now();
  if (options_.interaction) build_neighbour_grid(s_, nav.neighbour_radius_m, grid_, nav.mode == Navigation::planner);
  timing_.grid_s += seconds_since(t0);

  t0 = std::chrono::steady_clock::now();
  if (options_.interaction) {
    contact_grid_.build(s_.position_m, options_.contact_search_m);
    const double r = options_.contact_search_m;
    for_chunks(threads, [&](int begin, int end, int) {
      measure_contacts(s_, contact_grid_, r, scenario_.walls, begin, end);
    });
  }
  measure(s_, options_.sync_threshold_rad);
  timing_.metrics_s += seconds_since(t0);
  ++timing_.steps;
}

SimulationMetrics Simulation::metrics() const {
  return synergy::metrics(s_, options_.sync_threshold_rad, guard_.counts());
}

void Simulation::set_alpha(double alpha) { std::fill(s_.alpha.begin(), s_.alpha.end(), alpha_in_range(alpha)); }
void Simulation::set_alpha(int a, double alpha) { s_.alpha.at(idx(a)) = alpha_in_range(alpha); }

void Simulation::set_coupling(bool on) {
  CouplingState& c = s_.coupling;
  if (on && c.couplings.empty()) {
    std::vector<int> groups = s_.social.group;
    std::sort(groups.begin(), groups.end());
    for (size_t i = 0; i < groups.size(); ++i) {
      const bool first = i == 0 || groups[i] != groups[i - 1];
      const bool pair = i + 1 < groups.size() && groups[i + 1] == groups[i];
      if (first && pair) {
        Coupling k;
        k.group = groups[i];
        k.start_s = s_.time_s;
        c.couplings.push_back(k);
      }
    }
    c.target_v.assign(c.couplings.size(), std::numeric_limits<double>::quiet_NaN());
    c.phase_rad.assign(c.couplings.size(), 0);
    c.order.assign(c.couplings.size(), 0);
    c.members.assign(c.couplings.size(), 0);
    for (size_t k = 0; k < c.couplings.size(); ++k)
      for (int a = 0; a < s_.size; ++a) c.members[k] += s_.social.group[idx(a)] == c.couplings[k].group;
  }
  c.on = on;
}

void Simulation::set_coupling_strength(double strength) {
  for (Coupling& c : s_.coupling.couplings) c.strength = strength;
}

void Simulation::set_coupling_phase_gain(double gain) {
  for (Coupling& c : s_.coupling.couplings) c.phase_gain = std::clamp(gain, 0.0, 0.5);
}

void Simulation::set_emotion_override(std::optional<double> mu) {
  std::fill(s_.social.mu_override.begin(), s_.social.mu_override.end(), mu_or_none(mu));
}
void Simulation::set_emotion_override(int a, std::optional<double> mu) { s_.social.mu_override.at(idx(a)) = mu_or_none(mu); }
void Simulation::set_speed(double v) { std::fill(s_.speed.begin(), s_.speed.end(), std::clamp(v, 0.2, 5.0)); }
void Simulation::set_speed(int a, double v) { s_.speed.at(idx(a)) = std::clamp(v, 0.2, 5.0); }

void Simulation::set_styles(const std::string& from, const std::string& to) {
  for (int a = 0; a < s_.size; ++a) set_styles(a, from, to);
}

void Simulation::set_styles(int a, const std::string& from, const std::string& to) {
  const StyleSource source{model_, feet_, maps_, scenario_, options_.drive};
  const int f = add_style(s_.styles, source, from), t = add_style(s_.styles, source, to);
  if (f < 0 || t < 0) {
    std::string have;
    for (const auto& st : model_.styles) have += (have.empty() ? "" : ", ") + st.name;
    throw std::invalid_argument("expected a style of the model (" + have + "), found \"" + (f < 0 ? from : to) + "\"");
  }
  // As for a scenario's styles (setup.cpp): the crowd steers forward walks only.
  for (const std::string& name : {from, to})
    if (model_.styles[static_cast<size_t>(model_.find_style(name))].travel_deg != 0)
      throw std::invalid_argument("expected a style that walks forwards, found \"" + name +
                                  "\", which walks backwards (backward styles walk in synergy evaluate, not yet in crowds)");
  s_.style_a.at(idx(a)) = f;
  s_.style_b.at(idx(a)) = t;
  s_.social.rule.at(idx(a)) = -1;
}

}  // namespace synergy
