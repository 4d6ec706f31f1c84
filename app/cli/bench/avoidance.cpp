// synergy bench avoidance: one scenario run many times from slightly different starts: how robust
// its collision avoidance is.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <mutex>
#include <thread>

#include "../common_options.h"
#include "../resources.h"
#include "bench.h"
#include "crowd/simulation.h"

namespace synergy::cli {

namespace {

// One scenario run many times from slightly different starts (perturbed_scenario): how robust
// its collision avoidance is.
int bench_avoidance(const Args& args) {
  if (args.positional().size() != 1) throw UsageError("expected one scenario file");
  const std::string path = args.positional()[0];
  Scenario base = load_scenario(path);
  if (args.has("--avatars")) base = with_avatar_count(base, args.integer("--avatars", 0), path);
  if (args.has("--duration")) base.duration_s = args.number("--duration", 0);
  const int runs = args.integer("--runs");
  const double jitter = args.number("--jitter");
  const Model model = load_crowd_model(args.value("--model", default_model_path()));
  const std::vector<PhaseMaps> maps = train_maps(model, style_mix(model, neutral_style(model)));
  SimulationOptions options;
  options.navigation.sensing_hz = args.number("--sensing-hz");
  options.navigation.give_way = !args.flag("--no-give-way");
  options.navigation.reciprocal_sides = !args.flag("--no-reciprocal-sides");
  const int threads = std::min(args.integer("--threads", hardware_threads()), runs);
  std::vector<SimulationMetrics> metrics(static_cast<size_t>(runs));
  std::vector<std::uint64_t> seeds(static_cast<size_t>(runs));
  // The scenario's own problems (a style the model lacks, ...) are reported before any run starts.
  const double sensing_hz = Simulation(model, base, maps, options).sensing_hz();
  if (!args.flag("--json")) print_machine();
  std::atomic<int> next{0};
  std::mutex failure_mutex;
  std::exception_ptr failure;  // the first run that threw; the others stop taking runs
  auto work = [&] {
    try {
      for (int r = next++; r < runs; r = next++) {
        const Scenario s = perturbed_scenario(base, r, jitter);
        Simulation sim(model, s, maps, options);
        const long long steps = std::llround(s.duration_s / s.dt_s);
        for (long long k = 0; k < steps; ++k) sim.step(1);
        metrics[static_cast<size_t>(r)] = sim.metrics();
        seeds[static_cast<size_t>(r)] = s.seed;
      }
    } catch (...) {
      const std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      next = runs;
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  nlohmann::json results = nlohmann::json::array();
  int with_collisions = 0, missing = 0, worst_run = -1;
  long long collisions = 0;
  double worst = 1e300;
  for (int r = 0; r < runs; ++r) {
    const SimulationMetrics& m = metrics[static_cast<size_t>(r)];
    with_collisions += m.collisions > 0;
    collisions += m.collisions;
    missing += m.goals_reached < m.goals_total;
    if (m.min_distance_m && *m.min_distance_m < worst) {
      worst = *m.min_distance_m;
      worst_run = r;
    }
    results.push_back({{"run", r}, {"seed", seeds[static_cast<size_t>(r)]}, {"collisions", m.collisions},
                       {"min_distance_m", m.min_distance_m ? nlohmann::json(*m.min_distance_m) : nlohmann::json()},
                       {"goals_reached", m.goals_reached}, {"goals_total", m.goals_total}});
  }
  const nlohmann::json worst_json = worst_run >= 0 ? nlohmann::json(worst) : nlohmann::json();
  if (args.flag("--json")) {
    print_json({{"bench", "avoidance"},
                {"scenario", base.name},
                {"avatars", base.avatars.size()},
                {"runs", runs},
                {"jitter_m", jitter},
                {"sensing_hz", sensing_hz},
                {"give_way", options.navigation.give_way},
                {"reciprocal_sides", options.navigation.reciprocal_sides},
                {"results", results},
                {"runs_with_collisions", with_collisions},
                {"collisions", collisions},
                {"worst_min_distance_m", worst_json},
                {"runs_missing_goals", missing}},
               2);
    return 0;
  }
  auto metres = [](const nlohmann::json& v) {
    char b[32] = "null";
    if (!v.is_null()) std::snprintf(b, sizeof b, "%.3f", v.get<double>());
    return std::string(b);
  };
  std::printf("avoidance: %s, %zu avatars, %d runs (run 0 as in the file; run r: seed + r, starts moved by up to"
              " %.2f m), sensing at %.3g Hz; give-way %s, reciprocal sides %s\n",
              base.name.c_str(), base.avatars.size(), runs, jitter, sensing_hz, options.navigation.give_way ? "on" : "off",
              options.navigation.reciprocal_sides ? "on" : "off");
  for (const auto& r : results)
    std::printf("run %4d  seed %llu  collisions %lld  closest %s m  goals %d of %d\n", r["run"].get<int>(),
                static_cast<unsigned long long>(r["seed"].get<std::uint64_t>()), r["collisions"].get<long long>(),
                metres(r["min_distance_m"]).c_str(), r["goals_reached"].get<int>(), r["goals_total"].get<int>());
  std::printf("runs with collisions: %d of %d (%lld collisions in all); worst closest approach %s m (run %d);"
              " runs missing a goal: %d\n",
              with_collisions, runs, collisions, metres(worst_json).c_str(), worst_run, missing);
  return 0;
}

}  // namespace

const Command& avoidance_benchmark() {
  static const Command c{
      .name = "avoidance",
      .summary = "Collisions of a scenario from perturbed starts",
      .operands = "SCENARIO",
      .about = "How robust a scenario's collision avoidance is: runs it (synergy simulate's simulation) N times, run "
               "0 as in the file, run r with the seed plus r (new random start phases) and every start moved by up "
               "to M metres along x and y; per run collisions, min_distance_m and goals reached, then the runs with "
               "a collision, the worst closest approach and the runs that missed a goal. Runs go in parallel on T "
               "threads.",
      .options = {integer("--runs", "N", 1, 10000, 20, "Runs of the scenario"),
                  number("--jitter", "M", 0, 100, 0.3, "Largest start displacement in metres"),
                  scenario_avatars_option(), duration_option(1e6), model_option(), threads_option(),
                  sensing_hz_option(), give_way_option(), reciprocal_sides_option(), json_option()},
      .run = bench_avoidance,
      .operand_completion = {Complete::json}};
  return c;
}

}  // namespace synergy::cli
