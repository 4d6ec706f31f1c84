// synergy bench soak: a long run of a coupled crowd (not part of the tests): numerical health,
// phase spread and memory over simulated time.
#include <cmath>
#include <cstdio>
#include <optional>

#include "../common_options.h"
#include "../resources.h"
#include "bench.h"
#include "crowd/simulation.h"

namespace synergy::cli {

namespace {

// Resident and peak resident memory of this process, MB (/proc/self/status VmRSS, VmHWM).
std::pair<double, double> rss_mb() {
  double rss = 0, peak = 0;
  std::FILE* f = std::fopen("/proc/self/status", "r");
  if (!f) return {0, 0};
  char line[256];
  while (std::fgets(line, sizeof line, f)) {
    long kb = 0;
    if (std::sscanf(line, "VmRSS: %ld kB", &kb) == 1) rss = kb / 1024.0;
    if (std::sscanf(line, "VmHWM: %ld kB", &kb) == 1) peak = kb / 1024.0;
  }
  std::fclose(f);
  return {rss, peak};
}

// The soak's crowd: a plaza of n avatars with 100 goals each, in groups of 100 led by their
// first member (the lock-step scenario's coupling).
Scenario soak_scenario(int n, double seconds) {
  Scenario s;
  s.name = "soak-plaza";
  s.duration_s = seconds;
  s.alpha = 2.0;
  ScenarioGenerator g;
  g.type = "plaza";
  g.avatars = n;
  g.size_m = std::sqrt(25.0 * n);
  g.goals = 100;
  s.avatars = generate_avatars(g, s.seed);
  s.generator = g;
  for (int a = 0; a < n; ++a) s.avatars[static_cast<size_t>(a)].group = a / 100;
  // Each group locked to its first avatar as lockstep-crowd locks (velocity term 1/s, phase term
  // 0.4). Speed modulation is off: it sets an avatar's eigenfrequency, so one that slows for
  // another ahead falls out of step (measured, 60 s: spread 1.2-3.1 rad with it, 0.02-0.03 without).
  s.speed_control = false;
  for (int leader = 0; leader < n; leader += 100) {
    if (leader + 1 >= n) continue;
    Coupling c;
    c.group = leader / 100;
    c.mode = Coupling::Mode::leader;
    c.leader = leader;
    c.strength = 1.0;
    c.phase_gain = 0.4;
    s.couplings.push_back(c);
  }
  return s;
}

bool all_finite(const Simulation& sim, bool joints) {
  for (int a = 0; a < sim.size(); ++a) {
    if (!sim.root_m(a).allFinite()) return false;
    for (const OscState& o : sim.oscillators(a))
      if (!std::isfinite(o.y) || !std::isfinite(o.v)) return false;
    if (joints)
      for (const Eigen::Vector3d& q : sim.pose(a).positions)
        if (!q.allFinite()) return false;
  }
  return true;
}

int bench_soak(const Args& args) {
  const Model m = load_model(args.value("--model", default_model_path()));
  const int n = args.integer("--avatars");
  const double seconds = args.number("--simulated-seconds");
  const int threads = args.integer("--threads", hardware_threads());
  const bool json = args.flag("--json");
  const std::vector<PhaseMaps> maps = train_maps(m, style_mix(m, neutral_style(m)));
  const Scenario s = soak_scenario(n, seconds);
  Simulation sim(m, s, maps);
  const long long steps = std::llround(seconds / sim.dt_s());
  const long long per_second = std::llround(1 / sim.dt_s());
  const long long per_report = 600 * per_second;
  long long bad_steps = 0;
  double first_bad_s = -1;
  std::optional<double> locked_since_s;  // first check with the spread below the threshold
  double worst_spread_locked = 0;        // largest spread at the checks after that
  const double threshold = SimulationOptions{}.sync_threshold_rad;
  std::pair<double, double> start_rss{0, 0};
  nlohmann::json reports = nlohmann::json::array();
  if (!json) {
    print_machine();
    std::printf("soak: %d avatars in %zu coupled groups, %.0f s simulated = %lld steps of %.4f s, %d thread(s)\n", n,
                s.couplings.size(), seconds, steps, sim.dt_s(), threads);
  }
  const auto t0 = std::chrono::steady_clock::now();
  for (long long k = 1; k <= steps; ++k) {
    sim.step(threads);
    const bool second = k % per_second == 0;
    if (!all_finite(sim, second)) {
      if (bad_steps++ == 0) first_bad_s = sim.time_s();
    }
    if (!second && k != steps) continue;
    const double spread = sim.metrics().phase_spread_rad;
    if (locked_since_s) worst_spread_locked = std::max(worst_spread_locked, spread);
    else if (!s.couplings.empty() && spread < threshold) locked_since_s = sim.time_s();
    if (k == per_second) {
      start_rss = rss_mb();
      if (!json)  // printed at once, so that a run stopped early still has it
        std::printf("  start (after 1 simulated s): RSS %.1f MB, peak %.1f MB\n", start_rss.first, start_rss.second);
    }
    if (k % per_report == 0 || k == steps) {
      const auto [rss, peak] = rss_mb();
      const GuardCounts g = sim.metrics().guard;
      reports.push_back({{"simulated_s", sim.time_s()}, {"wall_s", seconds_since(t0)}, {"rss_mb", rss},
                         {"peak_rss_mb", peak}, {"phase_spread_rad", spread}, {"non_finite_steps", bad_steps},
                         {"oscillator_resets", g.resets()}});
      if (!json)
        std::printf("  t %7.0f s  wall %7.1f s  RSS %7.1f MB  peak %7.1f MB  spread %.4f rad  non-finite steps %lld"
                    "  resets %lld\n",
                    sim.time_s(), seconds_since(t0), rss, peak, spread, bad_steps, g.resets());
      std::fflush(stdout);
    }
  }
  const auto end_rss = rss_mb();
  const SimulationMetrics mt = sim.metrics();
  if (json) {
    print_json({{"bench", "soak"},
                {"avatars", n},
                {"simulated_s", sim.time_s()},
                {"steps", mt.steps},
                {"threads", threads},
                {"wall_s", seconds_since(t0)},
                {"non_finite_steps", bad_steps},
                {"first_non_finite_s", bad_steps ? nlohmann::json(first_bad_s) : nlohmann::json()},
                {"sync_threshold_rad", threshold},
                {"locked_since_s", locked_since_s ? nlohmann::json(*locked_since_s) : nlohmann::json()},
                {"worst_spread_after_lock_rad", worst_spread_locked},
                {"end_spread_rad", mt.phase_spread_rad},
                {"oscillator_resets", mt.guard.resets()},
                {"substepped_steps", mt.guard.substepped_steps},
                {"start_peak_rss_mb", start_rss.second},
                {"end_peak_rss_mb", end_rss.second},
                {"end_rss_mb", end_rss.first},
                {"reports", reports}},
               2);
  } else {
    std::printf("NaN/inf: %s\n", bad_steps ? ("in " + std::to_string(bad_steps) + " steps, first at " +
                                               std::to_string(first_bad_s) + " s").c_str()
                                            : "none (roots and oscillators every step, all joints every second)");
    if (locked_since_s)
      std::printf("phase spread: below %.2f rad from %.0f s; largest since %.4f rad, %.4f rad at the end\n", threshold,
                  *locked_since_s, worst_spread_locked, mt.phase_spread_rad);
    else
      std::printf("phase spread: never below %.2f rad; %.4f rad at the end\n", threshold, mt.phase_spread_rad);
    std::printf("oscillator guard: %lld resets, %lld steps sub-stepped\n", mt.guard.resets(),
                mt.guard.substepped_steps);
    std::printf("peak RSS: %.1f MB at the start (after 1 simulated s), %.1f MB at the end (RSS now %.1f MB)\n",
                start_rss.second, end_rss.second, end_rss.first);
    std::printf("goals reached: %d of %d avatars; collisions %lld; wall %.1f s\n", mt.goals_reached, mt.goals_total,
                mt.collisions, seconds_since(t0));
  }
  return bad_steps == 0 ? 0 : 1;
}

}  // namespace

const Command& soak_benchmark() {
  static const Command c{
      .name = "soak",
      .summary = "A long run: numerical health, phase spread and memory",
      .about = "A long run (not part of the tests): N avatars in a plaza with 100 goals each, in groups of 100 whose "
               "Oc1 follow the group's first avatar (leader coupling: velocity term 1/s, phase term 0.4, alpha 2, as "
               "lockstep-crowd; no speed modulation, which would take avatars out of step), for S simulated seconds. "
               "Checks every step that no root or oscillator is NaN or infinite and every simulated second all "
               "joints (exit status 1 if any was); prints, every simulated 10 minutes and at the end, the coupled "
               "groups' Oc1 phase spread, the guard's resets, the resident and peak memory (RSS) and the wall time; "
               "then when the spread first fell below the simulation's sync threshold (0.1 rad) and the largest "
               "spread after that, and the peak RSS at the start (after the first simulated second) and end.",
      .options = {model_option(),
                  integer("--avatars", "N", 1, 1000000, 1000, "Avatars"),
                  number("--simulated-seconds", "S", 1, 1e6, 3600, "Simulated time"), threads_option(),
                  json_option()},
      .run = bench_soak};
  return c;
}

}  // namespace synergy::cli
