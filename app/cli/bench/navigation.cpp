// synergy bench navigation: the scenario simulation's steps of a plaza crowd: neighbour grid and
// navigation, and the whole step.
#include <cmath>
#include <cstdio>

#include "../common_options.h"
#include "../resources.h"
#include "bench.h"
#include "crowd/simulation.h"

namespace synergy::cli {

namespace {

int bench_navigation(const Args& args) {
  const Model m = load_model(args.value("--model", default_model_path()));
  const int threads = args.integer("--threads", hardware_threads());
  const double seconds = args.number("--seconds");
  const std::vector<PhaseMaps> maps = train_maps(m, style_mix(m, neutral_style(m)));
  const std::vector<int> counts = avatar_counts(args);
  SimulationOptions options;
  options.navigation.sensing_hz = args.number("--sensing-hz");
  options.navigation.give_way = !args.flag("--no-give-way");
  options.navigation.reciprocal_sides = !args.flag("--no-reciprocal-sides");
  nlohmann::json results = nlohmann::json::array();
  if (!args.flag("--json")) print_machine();
  for (int n : counts) {
    Scenario s;
    s.name = "bench-plaza";
    ScenarioGenerator g;
    g.type = "plaza";
    g.avatars = n;
    g.size_m = std::sqrt(25.0 * n);
    g.styles = {"normal", "happy", "sad"};
    s.avatars = generate_avatars(g, 1);
    s.generator = g;
    Simulation sim(m, s, maps, options);
    sim.step(threads);  // warm-up
    const SimulationTiming before = sim.timing();
    const auto t0 = std::chrono::steady_clock::now();
    long steps = 0;
    while (seconds_since(t0) < seconds || steps < 3) {
      sim.step(threads);
      ++steps;
    }
    const double wall = seconds_since(t0);
    const SimulationTiming& t = sim.timing();
    const double nav_ms = 1e3 * (t.grid_s - before.grid_s + t.navigation_s - before.navigation_s) / steps;
    const double step_ms = 1e3 * wall / steps;
    results.push_back({{"avatars", n}, {"threads", threads}, {"sensing_hz", sim.sensing_hz()},
                       {"navigation_ms_per_step", nav_ms}, {"step_ms", step_ms}, {"steps_per_s", steps / wall}});
    if (!args.flag("--json"))
      std::printf("%6d avatars, %d thread(s), sensing at %.3g Hz: grid + navigation %.3f ms/step; whole step %.2f ms ="
                  " %.1f steps/s\n",
                  n, threads, sim.sensing_hz(), nav_ms, step_ms, steps / wall);
  }
  if (args.flag("--json")) print_json({{"bench", "navigation"}, {"results", results}}, 2);
  return 0;
}

}  // namespace

const Command& navigation_benchmark() {
  static const Command c{
      .name = "navigation",
      .summary = "Neighbour search and steering of a plaza crowd, ms a step",
      .about = "Crowd simulation steps (synergy simulate's) of a plaza with one avatar per 25 m2 walking between "
               "random goals: milliseconds per step of the neighbour grid plus navigation (eq. 11-13, emotion, "
               "follower, coupling forces), of the whole step (synthesis included), and whole steps per second, for "
               "each avatar count with T threads. Each avatar senses the others at HZ, staggered over the crowd.",
      .options = {model_option(), avatar_counts_option("5000,10000"), threads_option(),
                  number("--seconds", "S", 0.05, 600, 2, "Seconds measured per count"), sensing_hz_option(),
                  give_way_option(), reciprocal_sides_option(), json_option()},
      .run = bench_navigation};
  return c;
}

}  // namespace synergy::cli
