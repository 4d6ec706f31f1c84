#include "crowd/scenario.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include "mocap/error.h"
#include "model/model.h"
#include "util/file_io.h"
#include "util/json_fields.h"

namespace synergy {

namespace {

const char* kFormat = "synergy-scenario";
constexpr int kVersion = 1;

// A plaza's avatars x goals: 10 million goals are 160 MB; more would let a small file exhaust memory.
constexpr long long kMaxPlazaGoals = 10'000'000;
std::string plaza_goals_expected() {
  return "at most " + std::to_string(kMaxPlazaGoals) + " goals in all (avatars x goals)";
}
std::string plaza_goals_found(int avatars, int goals) {
  return std::to_string(avatars) + " x " + std::to_string(goals) + " = " +
         std::to_string(static_cast<long long>(avatars) * goals);
}

// A point [x, y] in metres.
Eigen::Vector2d read_point(const JsonField& f) {
  if (!f.is_array() || f.size() != 2 || !f.at(0).is_number() || !f.at(1).is_number()) f.reject("[x, y]");
  const Eigen::Vector2d p(f.at(0).number(), f.at(1).number());
  if (!p.allFinite() || p.cwiseAbs().maxCoeff() > 1e6) f.reject("[x, y] within 1e6 m");
  return p;
}

// A wall {"from": [x, y], "to": [x, y]}: two distinct points.
Wall read_wall(const JsonField& f) {
  Wall w{read_point(f["from"]), read_point(f["to"])};
  if ((w.to_m - w.from_m).norm() < 1e-3) f["to"].reject("a point at least 1 mm from \"from\"");
  return w;
}

void read_avatar(const JsonField& f, ScenarioAvatar& a) {
  a.start_m = read_point(f["start"]);
  if (f["heading_deg"].present()) a.heading_rad = f["heading_deg"].number(-3600, 3600) * std::numbers::pi / 180;
  if (f["goal"].present() && f["goals"].present()) f["goals"].fail("no \"goals\" beside a \"goal\"", f["goals"].found());
  if (f["goal"].present()) a.goals_m.push_back(read_point(f["goal"]));
  if (f["goals"].present())
    for (size_t i = 0, n = f["goals"].size(); i < n; ++i) a.goals_m.push_back(read_point(f["goals"].at(i)));
  a.style = f["style"].nonempty_string_or("normal");
  a.scale = f["scale"].number_or(1, 0.2, 5);
  a.group = static_cast<int>(f["group"].integer_or(0, 0, 1000000));
  a.speed = f["speed"].number_or(1, 0.2, 5);
  if (f["phase"].present()) a.phase_cycles = f["phase"].number(0, 1);
  const JsonField follow = f["follow"];
  if (follow.present()) {
    a.follow = static_cast<int>(follow["leader"].integer(0, 10000000));
    a.follow_distance_m = follow["distance_m"].number_or(2, 0.5, 100);
  }
}

void read_coupling(const JsonField& f, Coupling& c) {
  c.group = static_cast<int>(f["group"].integer_or(0, 0, 1000000));
  c.mode = f["mode"].choice_or("symmetric", {"symmetric", "leader"}) == "leader" ? Coupling::Mode::leader
                                                                                 : Coupling::Mode::symmetric;
  if (c.mode == Coupling::Mode::leader) c.leader = static_cast<int>(f["leader"].integer(0, 10000000));
  c.strength = f["strength"].number_or(2, 0, 100);
  c.phase_gain = f["phase_gain"].number_or(0, 0, 0.5);
  c.start_s = f["start_s"].number_or(0, 0, 1e6);
}

void read_emotion(const JsonField& f, EmotionRule& e) {
  e.from = f["from"].nonempty_string();
  e.to = f["to"].nonempty_string();
  e.threshold_m = f["threshold_m"].number_or(2.5, 0, 100);
  e.ramp_m = f["ramp_m"].number_or(1.5, 0, 100);
  e.latch = f["latch"].boolean_or(true);
  e.other_groups_only = f["among"].choice_or("other-groups", {"other-groups", "all"}) == "other-groups";
}

void read_generator(const JsonField& f, ScenarioGenerator& g) {
  g.type = f["type"].choice({"circle-swap", "plaza", "showcase"});
  g.avatars = static_cast<int>(f["avatars"].integer_or(16, 1, 1000000));
  g.spacing_m = f["spacing_m"].number_or(1.5, 0.5, 100);
  g.size_m = f["size_m"].number_or(40, 2, 1e5);
  g.goals = static_cast<int>(f["goals"].integer_or(3, 1, 1000));
  if (g.type == "plaza" && static_cast<long long>(g.avatars) * g.goals > kMaxPlazaGoals)
    f["goals"].fail(plaza_goals_expected(), plaza_goals_found(g.avatars, g.goals));
  if (f["styles"].present()) {
    g.styles.clear();
    for (size_t i = 0, n = f["styles"].size(); i < n; ++i) g.styles.push_back(f["styles"].at(i).nonempty_string());
    if (g.styles.empty()) f["styles"].fail("at least one style", "[]");
  }
}

// Cross-references: leaders and followers exist, coupled groups have members.
void check_references(const Scenario& s, const JsonField& root) {
  const int n = static_cast<int>(s.avatars.size());
  const std::string avatars = "an avatar's index (0 .. " + std::to_string(n - 1) + ")";
  for (int i = 0; i < n; ++i) {
    const int l = s.avatars[i].follow;
    if (l != i && l < n) continue;
    const JsonField leader = root["avatars"].at(static_cast<size_t>(i))["follow"]["leader"];
    if (l == i) leader.fail("another avatar's index", std::to_string(l) + ", the avatar itself");
    leader.fail(avatars, std::to_string(l));
  }
  for (size_t c = 0; c < s.couplings.size(); ++c) {
    const Coupling& k = s.couplings[c];
    if (k.mode != Coupling::Mode::leader) continue;
    const JsonField leader = root["couplings"].at(c)["leader"];
    if (k.leader >= n) leader.fail(avatars, std::to_string(k.leader));
    const int group = s.avatars[static_cast<size_t>(k.leader)].group;
    if (group != k.group)
      leader.fail("an avatar of group " + std::to_string(k.group),
                  std::to_string(k.leader) + ", an avatar of group " + std::to_string(group));
  }
}

}  // namespace

Scenario scenario_from_json(const std::string& text, const std::string& file) {
  const JsonDocument doc(text, file, throw_field_error<ScenarioError>);
  const JsonField root = doc.root();
  read_format_version(root, kFormat, kVersion);
  Scenario s;
  s.source = file;
  s.name = root["name"].nonempty_string_or(file_name_of(file));
  s.duration_s = root["duration_s"].number_or(20, 0.01, 1e6);
  s.seed = static_cast<std::uint64_t>(root["seed"].integer_or(1, 0, 1ll << 53));
  s.dt_s = root["dt_s"].number_or(1.0 / 120, 1e-4, 0.1);
  s.left_style = root["turn_left_style"].nonempty_string_or("");
  s.right_style = root["turn_right_style"].nonempty_string_or("");
  // "auto" (the default): each style's own straight_beta.
  const JsonField beta = root["beta"];
  if (beta.is_string()) {
    if (beta.string() != "auto") beta.reject("a number in -1 .. 1 or \"auto\"");
  } else if (beta.present()) {
    s.beta = beta.number(-1, 1);
    s.beta_auto = false;
  }
  if (root["alpha"].present()) s.alpha = root["alpha"].number(0, 100);
  if (root["speed_control"].present()) s.speed_control = root["speed_control"].boolean();
  if (root["speed_min"].present()) s.speed_min = root["speed_min"].number(0.1, 1);
  if (root["give_way"].present()) s.give_way = root["give_way"].boolean();
  if (root["reciprocal_sides"].present()) s.reciprocal_sides = root["reciprocal_sides"].boolean();
  if (root["navigation"].present())
    s.navigation = root["navigation"].choice({"heading", "planner"}) == "planner" ? Navigation::planner : Navigation::heading;
  if (root["generator"].present()) {
    if (root["avatars"].present()) root["avatars"].fail("no \"avatars\" beside a \"generator\"", root["avatars"].found());
    ScenarioGenerator g;
    read_generator(root["generator"], g);
    s.avatars = generate_avatars(g, s.seed);
    s.generator = g;
  } else {
    const JsonField avatars = root["avatars"];
    const size_t n = avatars.size();
    if (n == 0) avatars.fail("at least one avatar", "[]");
    s.avatars.resize(n);
    for (size_t i = 0; i < n; ++i) read_avatar(avatars.at(i), s.avatars[i]);
  }
  if (const JsonField obstacles = root["obstacles"]; obstacles.present())
    for (size_t i = 0, n = obstacles.size(); i < n; ++i) {
      const JsonField o = obstacles.at(i);
      s.obstacles.push_back({read_point(o["center"]), o["radius_m"].number(0.01, 1000)});
    }
  if (const JsonField walls = root["walls"]; walls.present())
    for (size_t i = 0, n = walls.size(); i < n; ++i) s.walls.push_back(read_wall(walls.at(i)));
  if (const JsonField couplings = root["couplings"]; couplings.present())
    for (size_t i = 0, n = couplings.size(); i < n; ++i) read_coupling(couplings.at(i), s.couplings.emplace_back());
  if (const JsonField emotions = root["emotions"]; emotions.present())
    for (size_t i = 0, n = emotions.size(); i < n; ++i) read_emotion(emotions.at(i), s.emotions.emplace_back());
  check_references(s, root);
  return s;
}

Eigen::Vector2d nearest_point(const Wall& w, const Eigen::Vector2d& p) {
  const Eigen::Vector2d d = w.to_m - w.from_m;
  const double l2 = d.squaredNorm();
  const double t = l2 > 0 ? std::clamp((p - w.from_m).dot(d) / l2, 0.0, 1.0) : 0.0;
  return w.from_m + t * d;
}

Scenario load_scenario(const std::string& path) {
  std::string text;
  try {
    text = read_text_file(path, 256ull << 20);
  } catch (const MocapError& e) {
    throw ScenarioError(path, "", e.reason());
  }
  return scenario_from_json(text, path);
}

namespace {
// SplitMix64 stream: the k-th uniform number in [0, 1) of `seed`.
double uniform(std::uint64_t seed, std::uint64_t k) {
  std::uint64_t z = seed * 0xd1b54a32d192ed03ull + 0x9e3779b97f4a7c15ull * (k + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) / static_cast<double>(1ull << 53);
}
}  // namespace

std::vector<ScenarioAvatar> generate_avatars(const ScenarioGenerator& g, std::uint64_t seed) {
  if (g.avatars < 1 || g.avatars > 1000000)
    throw std::invalid_argument("generate_avatars: expected 1 .. 1000000 avatars, found " + std::to_string(g.avatars));
  if (g.styles.empty()) throw std::invalid_argument("generate_avatars: expected at least one style, found none");
  if (g.type == "plaza" && static_cast<long long>(g.avatars) * g.goals > kMaxPlazaGoals)
    throw std::invalid_argument("generate_avatars: expected " + plaza_goals_expected() + ", found " +
                                plaza_goals_found(g.avatars, g.goals));
  if (g.type == "showcase") return {};  // made from the model: showcase_avatars
  std::vector<ScenarioAvatar> out(static_cast<size_t>(g.avatars));
  const double pi = std::numbers::pi;
  if (g.type == "circle-swap") {
    const double r = std::max(5.0, g.spacing_m * g.avatars / (2 * pi));
    for (int i = 0; i < g.avatars; ++i) {
      const double a = 2 * pi * i / g.avatars;
      ScenarioAvatar& v = out[static_cast<size_t>(i)];
      v.start_m = {r * std::cos(a), r * std::sin(a)};
      v.goals_m = {-v.start_m};
      v.heading_rad = std::remainder(a + pi, 2 * pi);
      v.style = g.styles[static_cast<size_t>(i) % g.styles.size()];
      v.group = i;
    }
  } else if (g.type == "plaza") {
    std::uint64_t k = 0;
    for (int i = 0; i < g.avatars; ++i) {
      ScenarioAvatar& v = out[static_cast<size_t>(i)];
      v.start_m = {(uniform(seed, k) - 0.5) * g.size_m, (uniform(seed, k + 1) - 0.5) * g.size_m};
      k += 2;
      for (int q = 0; q < g.goals; ++q, k += 2)
        v.goals_m.emplace_back((uniform(seed, k) - 0.5) * g.size_m, (uniform(seed, k + 1) - 0.5) * g.size_m);
      v.style = g.styles[static_cast<size_t>(uniform(seed, k++) * static_cast<double>(g.styles.size())) % g.styles.size()];
      v.group = i;
    }
  } else {
    throw std::invalid_argument("generate_avatars: expected the generator \"circle-swap\", \"plaza\" or \"showcase\", found \"" +
                                g.type + "\"");
  }
  return out;
}

Scenario walking_grid_scenario(const std::vector<std::string>& styles, int avatars, double spacing_m,
                               std::uint64_t seed) {
  if (avatars < 0 || avatars > 1000000)
    throw std::invalid_argument("walking_grid_scenario: expected 0 .. 1000000 avatars, found " + std::to_string(avatars));
  if (styles.empty()) throw std::invalid_argument("walking_grid_scenario: expected at least one style, found none");
  Scenario s;
  s.name = "walking-grid";
  s.seed = seed;
  const int side = std::max(1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(avatars)))));
  s.avatars.resize(static_cast<size_t>(avatars));
  for (int a = 0; a < avatars; ++a) {
    ScenarioAvatar& v = s.avatars[static_cast<size_t>(a)];
    v.start_m = {(a % side) * spacing_m, (a / side) * spacing_m};
    v.heading_rad = 0;
    v.style = styles[static_cast<size_t>(a) % styles.size()];
    v.group = a;
  }
  return s;
}

Scenario circle_swap_scenario(int avatars, double spacing_m) {
  Scenario s;
  s.name = "circle-swap";
  ScenarioGenerator g;
  g.type = "circle-swap";
  g.avatars = avatars;
  g.spacing_m = spacing_m;
  s.avatars = generate_avatars(g, s.seed);
  s.generator = g;
  s.duration_s = circle_swap_duration_s(avatars, spacing_m);
  return s;
}

double circle_swap_duration_s(int avatars, double spacing_m) {
  // Crossing the diameter at about 1 m/s, with half as much again for the detours and 30 s for
  // the jam in the middle (docs/scenarios.md has the measured arrival times).
  const double r = std::max(5.0, spacing_m * avatars / (2 * std::numbers::pi));
  return std::ceil(2 * r * 1.5 + 30);
}

std::vector<ScenarioAvatar> showcase_avatars(const ScenarioGenerator& g, const Model& model) {
  std::vector<std::string> styles;
  for (const StyleModel& st : model.styles)
    if (st.role == StyleRole::straight && st.travel_deg == 0 && static_cast<int>(styles.size()) < g.avatars)
      styles.push_back(st.name);
  if (styles.empty())
    throw std::invalid_argument("showcase: expected a straight style that walks forwards in the model, found none");
  // One lap of goals about 2 m of arc apart (the goal radius is 1 m: the walker aims 1 to 2 m
  // ahead on its circle), walked over and over.
  constexpr double kArc_m = 2;
  std::vector<ScenarioAvatar> out(styles.size());
  for (size_t i = 0; i < styles.size(); ++i) {
    ScenarioAvatar& v = out[i];
    const double r = g.size_m + static_cast<double>(i) * g.spacing_m;
    const int n = std::max(8, static_cast<int>(std::round(2 * std::numbers::pi * r / kArc_m)));
    v.start_m = {0, -r};
    v.heading_rad = 0;
    for (int k = 1; k <= n; ++k) {
      const double a = 2 * std::numbers::pi * k / n;
      v.goals_m.emplace_back(r * std::sin(a), -r * std::cos(a));
    }
    v.loop = true;
    v.style = styles[i];
    v.group = static_cast<int>(i);
  }
  return out;
}

Scenario for_model(const Scenario& s, const Model& model) {
  if (!s.generator || s.generator->type != "showcase") return s;
  Scenario out = s;
  try {
    out.avatars = showcase_avatars(*s.generator, model);
  } catch (const std::invalid_argument&) {
    throw ScenarioError(s.source.empty() ? s.name : s.source, "generator.type",
                        "expected a model with a straight style that walks forwards for \"showcase\", found none");
  }
  return out;
}

Scenario with_avatar_count(const Scenario& s, int avatars, const std::string& file) {
  if (!s.generator)
    throw ScenarioError(file, "generator",
                        "expected a generator (\"circle-swap\", \"plaza\" or \"showcase\") to change the avatar count, found "
                        "nothing (the scenario lists its " + std::to_string(s.avatars.size()) + " avatars)");
  if (avatars < 1 || avatars > 1000000)
    throw ScenarioError(file, "generator.avatars", "expected 1 .. 1000000 avatars, found " + std::to_string(avatars));
  if (s.generator->type == "plaza" && static_cast<long long>(avatars) * s.generator->goals > kMaxPlazaGoals)
    throw ScenarioError(file, "generator.goals",
                        "expected " + plaza_goals_expected() + ", found " + plaza_goals_found(avatars, s.generator->goals));
  Scenario out = s;
  if (out.generator->type == "circle-swap" && avatars != s.generator->avatars)
    out.duration_s = circle_swap_duration_s(avatars, out.generator->spacing_m);
  out.generator->avatars = avatars;
  out.avatars = generate_avatars(*out.generator, s.seed);
  out.couplings.erase(std::remove_if(out.couplings.begin(), out.couplings.end(),
                                     [&](const Coupling& c) { return c.leader >= avatars; }),
                      out.couplings.end());
  return out;
}

Scenario perturbed_scenario(const Scenario& s, int run, double jitter_m) {
  if (run < 0) throw std::invalid_argument("perturbed_scenario: expected a run >= 0, found " + std::to_string(run));
  if (!(jitter_m >= 0) || !std::isfinite(jitter_m))
    throw std::invalid_argument("perturbed_scenario: expected a finite jitter >= 0 m, found " + number_text(jitter_m));
  Scenario out = s;
  if (run == 0) return out;
  out.seed = s.seed + static_cast<std::uint64_t>(run);
  std::mt19937_64 rng(out.seed);
  // Uniform in [-1, 1) from 53 random bits (the same on every standard library).
  auto uniform = [&] { return static_cast<double>(rng() >> 11) * 0x1p-52 - 1; };
  for (ScenarioAvatar& a : out.avatars) {
    a.start_m.x() += jitter_m * uniform();
    a.start_m.y() += jitter_m * uniform();
  }
  return out;
}

}  // namespace synergy
