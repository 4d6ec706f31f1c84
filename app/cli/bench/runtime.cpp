// synergy bench runtime: crowd steps per second of the scenario simulation (crowd/simulation.h)
// with the avatars only walking, for several avatar counts, on one thread and on T.
#include <algorithm>
#include <cstdio>

#include "../common_options.h"
#include "../resources.h"
#include "bench.h"
#include "crowd/simulation.h"

namespace synergy::cli {

namespace {

int bench_runtime(const Args& args) {
  const Model m = load_model(args.value("--model", default_model_path()));
  const std::vector<int> counts = avatar_counts(args);
  const int threads = args.integer("--threads", hardware_threads());
  const double seconds = args.number("--seconds");
  const int repeat = args.integer("--repeat");
  std::vector<std::string> styles;
  for (const char* name : {"normal", "sad", "happy", "proud"})
    if (m.find_style(name) >= 0) styles.push_back(name);
  if (styles.empty()) styles.push_back(m.styles.front().name);
  const std::vector<PhaseMaps> maps = train_maps(m, style_mix(m, m.find_style(styles.front())));
  nlohmann::json results = nlohmann::json::array();
  std::size_t bytes = 0;
  std::vector<int> thread_counts = {1};
  if (threads > 1) thread_counts.push_back(threads);
  // The scenario simulation's own step with the avatars only walking (no sensing, steering,
  // coupling or emotion): style mix, maps, pose, propagation and the oscillators.
  SimulationOptions options;
  options.interaction = false;
  options.lock_feet = !args.flag("--no-foot-lock");
  if (!args.flag("--json")) {
    print_machine();
    std::printf("foot locking: %s\n", options.lock_feet ? "on" : "off (--no-foot-lock)");
  }
  for (int n : counts)
    for (int t : thread_counts) {
      const Scenario grid = walking_grid_scenario(styles, n, 2 * m.hip_height / units_per_metre(m), 1);
      Simulation crowd(m, grid, maps, options);
      bytes = bytes_per_avatar(crowd.state());
      crowd.step(t);  // warm-up
      // Each repeat for `seconds`: other processes on the machine only ever slow a repeat down,
      // so the best shows the machine's own rate and the median how steady it was.
      std::vector<double> rates;
      for (int r = 0; r < repeat; ++r) {
        long steps = 0;
        const auto t0 = std::chrono::steady_clock::now();
        while (seconds_since(t0) < seconds || steps == 0) {
          crowd.step(t);
          ++steps;
        }
        rates.push_back(static_cast<double>(steps) * n / seconds_since(t0));
      }
      std::sort(rates.begin(), rates.end());
      const double best = rates.back(), median = rates[rates.size() / 2];
      results.push_back({{"avatars", n}, {"threads", t}, {"avatar_steps_per_s", best},
                         {"median_avatar_steps_per_s", median}, {"repeats", repeat}});
      if (!args.flag("--json"))
        std::printf("%6d avatars, %d thread(s): %10.0f avatar-steps/s (%.1f steps/s of the crowd; "
                    "median of %d: %.0f)\n",
                    n, t, best, best / n, repeat, median);
    }
  const EvaluatorTiming timing = time_evaluators(maps.front(), "bench runtime");
  const double speedup = timing.speedup();
  if (args.flag("--json")) {
    print_json({{"bench", "runtime"}, {"results", results}, {"bytes_per_avatar", bytes},
                {"fast_vs_libsvm_speedup", speedup}, {"table_vs_libsvm_speedup", timing.table_speedup()},
                {"dt_s", Scenario{}.dt_s}, {"foot_lock", options.lock_feet}},
               2);
  } else {
    std::printf("state: %zu bytes per avatar; maps: shared kernels %.1fx faster than svm_predict per map, the"
                " crowd's table %.0fx\n",
                bytes, speedup, timing.table_speedup());
  }
  return 0;
}

}  // namespace

const Command& runtime_benchmark() {
  static const Command c{
      .name = "runtime",
      .summary = "Crowd steps per second",
      .about = "Crowd steps per second of the scenario simulation with the avatars only walking (oscillators + "
               "maps + style mix + kinematics + propagation; no sensing, steering, coupling or emotion): a grid of "
               "avatars of the model walking straight on in four styles, for each avatar count, with 1 and T "
               "threads, each measured R times for S seconds: the best and the median rate; and the bytes of state "
               "per avatar. The best is the rate the machine gives when nothing else takes its cores.",
      .options = {model_option(), avatar_counts_option("1,100,1000,10000"), threads_option(),
                  number("--seconds", "S", 0.05, 600, 1, "Seconds measured per count and repeat"),
                  integer("--repeat", "R", 1, 100, 3, "Measurements per count and thread count"),
                  flag("--no-foot-lock",
                       "Leave out the legs' IK that keeps the feet on the floor from sliding in double support"),
                  json_option()},
      .run = bench_runtime};
  return c;
}

}  // namespace synergy::cli
