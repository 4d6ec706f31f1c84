#include "crowd/scenario.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <stdexcept>

#include "mocap/error.h"
#include "util/file_io.h"

namespace synergy {

ScenarioError::ScenarioError(const std::string& file, const std::string& field, const std::string& reason)
    : std::runtime_error(file + ": " + (field.empty() ? "" : field + ": ") + reason) {}

namespace {

using nlohmann::json;
const char* kFormat = "synergy-scenario";
constexpr int kVersion = 1;

// A plaza's avatars x goals: 10 million goals are 160 MB; more would let a small file exhaust memory.
constexpr long long kMaxPlazaGoals = 10'000'000;
std::string plaza_goals_message(int avatars, int goals) {
  return std::to_string(avatars) + " avatars x " + std::to_string(goals) + " goals is more than " +
         std::to_string(kMaxPlazaGoals) + " goals in all";
}

// Walks the document with a path for messages ("avatars[3].goal").
class Field {
 public:
  Field(const json* j, std::string path, const std::string& file) : j_(j), path_(std::move(path)), file_(file) {}

  [[noreturn]] void fail(const std::string& reason) const { throw ScenarioError(file_, path_, reason); }
  bool present() const { return j_ != nullptr; }

  // A member (absent members are not present(); reading one fails with "missing").
  Field operator[](const char* key) const {
    if (!j_->is_object()) fail("expected an object");
    const std::string p = path_.empty() ? key : path_ + "." + key;
    auto it = j_->find(key);
    return Field(it == j_->end() ? nullptr : &*it, p, file_);
  }
  Field at(size_t i) const { return Field(&(*j_)[i], path_ + "[" + std::to_string(i) + "]", file_); }
  size_t size() const {
    need();
    if (!j_->is_array()) fail("expected an array");
    return j_->size();
  }
  double number(double lo, double hi) const {
    need();
    if (!j_->is_number()) fail("expected a number");
    const double v = j_->get<double>();
    if (!std::isfinite(v) || v < lo || v > hi) fail("expected a number in " + fmt(lo) + " .. " + fmt(hi) + ", found " + fmt(v));
    return v;
  }
  double number(double fallback, double lo, double hi) const { return present() ? number(lo, hi) : fallback; }
  long long integer(long long lo, long long hi) const {
    need();
    if (!j_->is_number_integer()) fail("expected an integer");
    const long long v = j_->get<long long>();
    if (v < lo || v > hi) fail("expected an integer in " + std::to_string(lo) + " .. " + std::to_string(hi) + ", found " + std::to_string(v));
    return v;
  }
  long long integer(long long fallback, long long lo, long long hi) const { return present() ? integer(lo, hi) : fallback; }
  std::string string() const {
    need();
    if (!j_->is_string() || j_->get<std::string>().empty()) fail("expected a non-empty string");
    return j_->get<std::string>();
  }
  std::string string(const std::string& fallback) const { return present() ? string() : fallback; }
  bool is_string() const { return present() && j_->is_string(); }
  bool boolean(bool fallback) const {
    if (!present()) return fallback;
    if (!j_->is_boolean()) fail("expected true or false");
    return j_->get<bool>();
  }
  // A point [x, y] in metres.
  Eigen::Vector2d point() const {
    need();
    if (!j_->is_array() || j_->size() != 2 || !(*j_)[0].is_number() || !(*j_)[1].is_number()) fail("expected [x, y]");
    const Eigen::Vector2d p((*j_)[0].get<double>(), (*j_)[1].get<double>());
    if (!p.allFinite() || p.cwiseAbs().maxCoeff() > 1e6) fail("expected [x, y] within 1e6 m");
    return p;
  }
  const std::string& path() const { return path_; }

 private:
  void need() const {
    if (!j_) fail("missing");
  }
  static std::string fmt(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return b;
  }
  const json* j_;
  std::string path_;
  const std::string& file_;
};

void read_avatar(const Field& f, ScenarioAvatar& a) {
  if (!f.present()) f.fail("missing");
  a.start_m = f["start"].point();
  if (f["heading_deg"].present()) a.heading_rad = f["heading_deg"].number(-3600, 3600) * std::numbers::pi / 180;
  if (f["goal"].present() && f["goals"].present()) f.fail("give either goal or goals, not both");
  if (f["goal"].present()) a.goals_m.push_back(f["goal"].point());
  if (f["goals"].present())
    for (size_t i = 0, n = f["goals"].size(); i < n; ++i) a.goals_m.push_back(f["goals"].at(i).point());
  a.style = f["style"].string("normal");
  a.scale = f["scale"].number(1, 0.2, 5);
  a.group = static_cast<int>(f["group"].integer(0, 0, 1000000));
  a.speed = f["speed"].number(1, 0.2, 5);
  if (f["phase"].present()) a.phase_cycles = f["phase"].number(0, 1);
  const Field follow = f["follow"];
  if (follow.present()) {
    a.follow = static_cast<int>(follow["leader"].integer(0, 10000000));
    a.follow_distance_m = follow["distance_m"].number(2, 0.5, 100);
  }
}

void read_coupling(const Field& f, Coupling& c) {
  c.group = static_cast<int>(f["group"].integer(0, 0, 1000000));
  const std::string mode = f["mode"].string("symmetric");
  if (mode == "symmetric")
    c.mode = Coupling::Mode::symmetric;
  else if (mode == "leader")
    c.mode = Coupling::Mode::leader;
  else
    f["mode"].fail("expected \"symmetric\" or \"leader\", found \"" + mode + "\"");
  if (c.mode == Coupling::Mode::leader) c.leader = static_cast<int>(f["leader"].integer(0, 10000000));
  c.strength = f["strength"].number(2, 0, 100);
  c.phase_gain = f["phase_gain"].number(0, 0, 0.5);
  c.start_s = f["start_s"].number(0, 0, 1e6);
}

void read_emotion(const Field& f, EmotionRule& e) {
  e.from = f["from"].string();
  e.to = f["to"].string();
  e.threshold_m = f["threshold_m"].number(2.5, 0, 100);
  e.ramp_m = f["ramp_m"].number(1.5, 0, 100);
  e.latch = f["latch"].boolean(true);
  const std::string among = f["among"].string("other-groups");
  if (among != "other-groups" && among != "all") f["among"].fail("expected \"other-groups\" or \"all\", found \"" + among + "\"");
  e.other_groups_only = among == "other-groups";
}

void read_generator(const Field& f, ScenarioGenerator& g) {
  g.type = f["type"].string();
  if (g.type != "circle-swap" && g.type != "plaza")
    f["type"].fail("expected \"circle-swap\" or \"plaza\", found \"" + g.type + "\"");
  g.avatars = static_cast<int>(f["avatars"].integer(16, 1, 1000000));
  g.spacing_m = f["spacing_m"].number(1.5, 0.5, 100);
  g.size_m = f["size_m"].number(40, 2, 1e5);
  g.goals = static_cast<int>(f["goals"].integer(3, 1, 1000));
  if (g.type == "plaza" && static_cast<long long>(g.avatars) * g.goals > kMaxPlazaGoals)
    f["goals"].fail(plaza_goals_message(g.avatars, g.goals));
  if (f["styles"].present()) {
    g.styles.clear();
    for (size_t i = 0, n = f["styles"].size(); i < n; ++i) g.styles.push_back(f["styles"].at(i).string());
    if (g.styles.empty()) f["styles"].fail("expected at least one style");
  }
}

// Cross-references: leaders and followers exist, coupled groups have members.
void check_references(const Scenario& s, const Field& root) {
  const int n = static_cast<int>(s.avatars.size());
  for (int i = 0; i < n; ++i) {
    const int l = s.avatars[i].follow;
    if (l >= n || l == i)
      root["avatars"].at(static_cast<size_t>(i))["follow"]["leader"].fail(
          l == i ? "an avatar cannot follow itself" : "no avatar " + std::to_string(l) + " (there are " + std::to_string(n) + ")");
  }
  for (size_t c = 0; c < s.couplings.size(); ++c) {
    const Coupling& k = s.couplings[c];
    if (k.mode == Coupling::Mode::leader && k.leader >= n)
      root["couplings"].at(c)["leader"].fail("no avatar " + std::to_string(k.leader) + " (there are " + std::to_string(n) + ")");
    if (k.mode == Coupling::Mode::leader && s.avatars[static_cast<size_t>(k.leader)].group != k.group)
      root["couplings"].at(c)["leader"].fail("avatar " + std::to_string(k.leader) + " is not in group " + std::to_string(k.group));
  }
}

}  // namespace

Scenario scenario_from_json(const std::string& text, const std::string& file) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {  // parse errors, and numbers too large for a double (406)
    throw ScenarioError(file, "", std::string("not valid JSON (") + e.what() + ")");
  }
  const Field root(&doc, "", file);
  if (!doc.is_object()) root.fail("expected a JSON object");
  if (root["format"].string() != kFormat) root["format"].fail("not a scenario (expected \"synergy-scenario\")");
  const long long version = root["version"].integer(1, 1000000);
  if (version > kVersion) root["version"].fail("version " + std::to_string(version) + " is newer than this program reads (1)");
  Scenario s;
  s.source = file;
  s.name = root["name"].string(file_name_of(file));
  s.duration_s = root["duration_s"].number(20, 0.01, 1e6);
  s.seed = static_cast<std::uint64_t>(root["seed"].integer(1, 0, 1ll << 53));
  s.dt_s = root["dt_s"].number(1.0 / 120, 1e-4, 0.1);
  s.left_style = root["turn_left_style"].string("turn-left");
  s.right_style = root["turn_right_style"].string("turn-right");
  // "auto" (the default): each style's own straight_beta.
  if (root["beta"].is_string()) {
    if (root["beta"].string() != "auto") root["beta"].fail("expected a number in -1 .. 1 or \"auto\"");
  } else if (root["beta"].present()) {
    s.beta = root["beta"].number(-1, 1);
    s.beta_auto = false;
  }
  if (root["alpha"].present()) s.alpha = root["alpha"].number(0, 100);
  if (root["speed_control"].present()) s.speed_control = root["speed_control"].boolean(true);
  if (root["speed_min"].present()) s.speed_min = root["speed_min"].number(0.1, 1);
  if (root["give_way"].present()) s.give_way = root["give_way"].boolean(true);
  if (root["reciprocal_sides"].present()) s.reciprocal_sides = root["reciprocal_sides"].boolean(true);
  if (root["generator"].present()) {
    if (root["avatars"].present()) root["avatars"].fail("give either avatars or a generator, not both");
    ScenarioGenerator g;
    read_generator(root["generator"], g);
    s.avatars = generate_avatars(g, s.seed);
    s.generator = g;
  } else {
    const Field avatars = root["avatars"];
    const size_t n = avatars.size();
    if (n == 0) avatars.fail("expected at least one avatar");
    s.avatars.resize(n);
    for (size_t i = 0; i < n; ++i) read_avatar(avatars.at(i), s.avatars[i]);
  }
  if (root["obstacles"].present())
    for (size_t i = 0, n = root["obstacles"].size(); i < n; ++i) {
      const Field o = root["obstacles"].at(i);
      s.obstacles.push_back({o["center"].point(), o["radius_m"].number(0.01, 1000)});
    }
  if (root["couplings"].present())
    for (size_t i = 0, n = root["couplings"].size(); i < n; ++i) read_coupling(root["couplings"].at(i), s.couplings.emplace_back());
  if (root["emotions"].present())
    for (size_t i = 0, n = root["emotions"].size(); i < n; ++i) read_emotion(root["emotions"].at(i), s.emotions.emplace_back());
  check_references(s, root);
  return s;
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
  if (g.avatars < 1 || g.avatars > 1000000) throw std::invalid_argument("generate_avatars: 1..1000000 avatars");
  if (g.styles.empty()) throw std::invalid_argument("generate_avatars: no styles");
  if (g.type == "plaza" && static_cast<long long>(g.avatars) * g.goals > kMaxPlazaGoals)
    throw std::invalid_argument("generate_avatars: " + plaza_goals_message(g.avatars, g.goals));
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
    throw std::invalid_argument("generate_avatars: unknown generator '" + g.type + "'");
  }
  return out;
}

Scenario walking_grid_scenario(const std::vector<std::string>& styles, int avatars, double spacing_m,
                               std::uint64_t seed) {
  if (avatars < 0 || avatars > 1000000) throw std::invalid_argument("walking_grid_scenario: 0..1000000 avatars");
  if (styles.empty()) throw std::invalid_argument("walking_grid_scenario: no styles");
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
  // the jam in the middle. Measured (docs/scenarios.md): 95 % of 50, 100 and 200 avatars arrive
  // after 50, 85 and 139 s, where the earlier 2 r 1.35 + 10 s gave 43, 75 and 139 s.
  const double r = std::max(5.0, spacing_m * avatars / (2 * std::numbers::pi));
  return std::ceil(2 * r * 1.5 + 30);
}

Scenario with_avatar_count(const Scenario& s, int avatars, const std::string& file) {
  if (!s.generator) throw ScenarioError(file, "generator", "this scenario lists its avatars; --avatars needs a generated scenario (circle-swap, plaza)");
  if (avatars < 1 || avatars > 1000000) throw ScenarioError(file, "generator.avatars", "expected 1 .. 1000000 avatars");
  if (s.generator->type == "plaza" && static_cast<long long>(avatars) * s.generator->goals > kMaxPlazaGoals)
    throw ScenarioError(file, "generator.goals", plaza_goals_message(avatars, s.generator->goals));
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
  if (run < 0) throw std::invalid_argument("perturbed_scenario: run must be >= 0");
  if (!(jitter_m >= 0) || !std::isfinite(jitter_m)) throw std::invalid_argument("perturbed_scenario: jitter must be >= 0");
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
