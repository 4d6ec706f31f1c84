#include "crowd/setup.h"

#include <algorithm>
#include <cmath>

#include "crowd/measure.h"
#include "synthesis/synthesis.h"
#include "util/random.h"

namespace synergy {

namespace {

double beta_of(const StyleTable& t, const StyleSource& src, int style) {
  if (t.pivots()) return 0;  // no curved walks to balance
  if (!src.scenario.beta_auto) return src.scenario.beta;
  const int n = src.model.sample_count();
  const auto i = [](int s) { return static_cast<size_t>(s); };
  return straight_beta(src.model, src.feet, maps_cycle(src.maps, t.mixes[i(style)], n),
                       maps_cycle(src.maps, t.mixes[i(t.left)], n), maps_cycle(src.maps, t.mixes[i(t.right)], n));
}

void add_styles(CrowdState& s, const StyleSource& src) {
  const Scenario& sc = src.scenario;
  const std::string file = sc.source.empty() ? sc.name : sc.source;
  auto add = [&](const std::string& name, const std::string& field) {
    const int k = add_style(s.styles, src, name);
    if (k < 0) {
      std::string have;
      for (const auto& st : src.model.styles) have += (have.empty() ? "" : ", ") + st.name;
      throw ScenarioError(file, field,
                          "expected a style of the model (" + have + "), found \"" + name +
                              "\" (the bundled showcase scenario walks any model's own styles)");
    }
    // The crowd's steering takes the heading for the direction of travel (steer.h, plan.h): a
    // style that walks backwards would turn on the spot. Refused until the legs are told apart.
    if (const StyleModel& st = src.model.styles[static_cast<size_t>(src.model.find_style(name))]; st.travel_deg != 0)
      throw ScenarioError(file, field,
                          "expected a style that walks forwards, found \"" + name + "\", which travels at " +
                              std::to_string(static_cast<int>(std::lround(st.travel_deg))) +
                              " degrees to its heading (backward styles walk in synergy evaluate, not yet in crowds)");
    return k;
  };
  // The curved walks: the scenario's, else the model's first of each turn role. A model without
  // both pivots (StyleTable::pivots); a scenario that names one needs the other too.
  const auto curved = [&](const std::string& named, StyleRole role) {
    const int k = named.empty() ? src.model.find_role(role) : -1;
    return k >= 0 ? src.model.styles[static_cast<size_t>(k)].name : named;
  };
  const std::string left = curved(sc.left_style, StyleRole::turn_left);
  const std::string right = curved(sc.right_style, StyleRole::turn_right);
  if (left.empty() != right.empty() && (!sc.left_style.empty() || !sc.right_style.empty())) {
    const bool no_left = left.empty();
    throw ScenarioError(file, no_left ? "turn_left_style" : "turn_right_style",
                        std::string("expected a curved walk to go with ") +
                            (no_left ? "turn_right_style" : "turn_left_style") + " (a style of the role " +
                            (no_left ? "turn-left" : "turn-right") + "), found none in the model");
  }
  if (!left.empty() && !right.empty()) {
    s.styles.left = add(left, "turn_left_style");
    s.styles.right = add(right, "turn_right_style");
  }
  // From here on the table's mode is known: a pivoting crowd measures its styles' drift.
  s.styles.measure_drift = s.styles.pivots();
  // The curved walks came in before both were known: their beta now.
  for (size_t k = 0; k < s.styles.mixes.size(); ++k) s.styles.beta[k] = beta_of(s.styles, src, static_cast<int>(k));
  const size_t n = static_cast<size_t>(s.size);
  s.style_a.resize(n);
  s.style_b.resize(n);
  s.social.rule.assign(n, -1);
  for (size_t a = 0; a < n; ++a) {
    const std::string field = "avatars[" + std::to_string(a) + "].style";
    s.style_a[a] = s.style_b[a] = add(sc.avatars[a].style, field);
    for (size_t r = 0; r < sc.emotions.size(); ++r)
      if (sc.emotions[r].from == sc.avatars[a].style) {
        s.social.rule[a] = static_cast<int>(r);
        s.style_b[a] = add(sc.emotions[r].to, "emotions[" + std::to_string(r) + "].to");
        break;
      }
  }
}

void place_avatars(CrowdState& s, const StyleSource& src, const SimulationOptions& options) {
  const Scenario& sc = src.scenario;
  const Model& model = src.model;
  const size_t n = static_cast<size_t>(s.size);
  resize(s, s.size);
  s.frames.skeleton = model.skeleton;
  s.frames.up_axis = model.up_axis;
  s.frames.frame_time_s = s.dt_s;
  s.frames.resize(s.size);
  s.alpha.assign(n, sc.alpha ? *sc.alpha : options.alpha);
  Goals& g = s.goals;
  Social& so = s.social;
  const double upm = options.units_per_m > 0 ? options.units_per_m : units_per_metre(src.model);
  for (size_t i = 0; i < n; ++i) {
    const ScenarioAvatar& av = sc.avatars[i];
    so.group[i] = av.group;
    so.leader[i] = av.follow;
    so.follow_distance_m[i] = av.follow_distance_m;
    s.scale[i] = av.scale;
    s.speed[i] = av.speed;
    g.points_m[i] = av.goals_m;
    g.count[i] = static_cast<int>(av.goals_m.size());
    g.loop[i] = av.loop && !av.goals_m.empty();
    g.current_m[i] = av.goals_m.empty() ? Eigen::Vector2d::Zero() : av.goals_m.front();
    double heading = 0;
    if (av.heading_rad)
      heading = *av.heading_rad;
    else if (!av.goals_m.empty() && (av.goals_m[0] - av.start_m).norm() > 1e-9)
      heading = std::atan2(av.goals_m[0].y() - av.start_m.y(), av.goals_m[0].x() - av.start_m.x());
    s.heading[i] = {heading, heading, 0};
    // The figure walks unscaled in its own floor coordinates; world = scale x those.
    s.propagation[i].ground = av.start_m * upm / av.scale;
    s.propagation[i].heading_rad = heading;
    g.last_heading_rad[i] = heading;
    s.position_m[i] = av.start_m;
    s.contacts.straight_m[i] = av.follow < 0 && !av.loop ? straight_line_m(av.start_m, av.goals_m, options.navigation.goal_radius_m) : 0;
    const size_t style = static_cast<size_t>(s.style_a[i]);
    s.omega0[i] = s.styles.mixes[style].omega0 * av.speed;
    s.cycle_s[i] = s.styles.period_s[style] / av.speed;
    const double u = av.phase_cycles ? *av.phase_cycles : unit_random(sc.seed, static_cast<std::uint64_t>(i));
    for (size_t j = 0; j < 3; ++j) {
      const PhaseMaps& p = src.maps[j];
      s.oscillators[i][j] = p.cycle_state(static_cast<int>(u * p.cycle_samples()) % p.cycle_samples(), s.omega0[i]);
    }
    s.poses[i].positions.resize(model.skeleton.joints.size());
    s.poses[i].orientations.resize(model.skeleton.joints.size());
  }
}

}  // namespace

int add_style(StyleTable& t, const StyleSource& src, const std::string& name) {
  for (size_t i = 0; i < t.names.size(); ++i)
    if (t.names[i] == name) return static_cast<int>(i);
  const int s = src.model.find_style(name);
  if (s < 0) return -1;
  t.mixes.push_back(style_mix(src.model, s, src.drive));
  t.names.push_back(name);
  t.period_s.push_back(1.0 / src.model.styles[static_cast<size_t>(s)].frequency_hz);
  t.speed_units_s.push_back(src.model.styles[static_cast<size_t>(s)].speed);
  const int added = static_cast<int>(t.mixes.size()) - 1;
  // The style's own turn a cycle, walked from its maps: what pivot turning cancels.
  t.drift_rad.push_back(t.measure_drift ? cycle_turn_rad(src.model, src.feet,
                                                         maps_cycle(src.maps, t.mixes.back(), src.model.sample_count()))
                                        : 0.0);
  t.beta.push_back(t.left >= 0 && t.right >= 0 ? beta_of(t, src, added) : 0.0);
  return added;
}

CrowdState make_crowd_state(const StyleSource& src, const SimulationOptions& options) {
  const Scenario& sc = src.scenario;
  CrowdState s;
  s.size = static_cast<int>(sc.avatars.size());
  s.dt_s = sc.dt_s;
  add_styles(s, src);
  place_avatars(s, src, options);
  {
    const double hz = options.navigation.sensing_hz;
    const double every = hz > 0 ? std::round(1 / (hz * s.dt_s)) : 1;
    s.sensing_every = static_cast<int>(std::clamp(every, 1.0, 1000.0));
  }
  CouplingState& c = s.coupling;
  c.couplings = sc.couplings;
  c.target_v.assign(c.couplings.size(), 0);
  c.phase_rad.assign(c.couplings.size(), 0);
  c.order.assign(c.couplings.size(), 0);
  c.members.assign(c.couplings.size(), 0);
  for (size_t k = 0; k < c.couplings.size(); ++k)
    for (int a = 0; a < s.size; ++a) c.members[k] += s.social.group[static_cast<size_t>(a)] == c.couplings[k].group;
  double period = 0;
  for (int a = 0; a < s.size; ++a) period += s.cycle_s[static_cast<size_t>(a)];
  c.sync_cycle_s = s.size > 0 ? period / s.size : 1;
  return s;
}

}  // namespace synergy
