// synergy simulate: run a crowd scenario (docs/scenarios.md) and print its metrics.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>

#include "args.h"
#include "commands.h"
#include "common_options.h"
#include "resources.h"
#include "crowd/crowd_skate.h"
#include "crowd/export.h"
#include "crowd/simulation.h"

namespace synergy::cli {

namespace {

nlohmann::json optional_number(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(); }

std::string formatted(const std::optional<double>& v, const char* format) {
  if (!v) return "null";
  char b[64];
  std::snprintf(b, sizeof b, format, *v);
  return b;
}

int run_simulate(const Args& args) {
  if (args.positional().size() != 1) throw UsageError("expected one scenario file");
  const std::string path = args.positional()[0];
  BvhExport bvh;
  bvh.file_units_per_m = bvh_file_units_per_m(args);
  const std::string format = args.value("--format");
  if (format != "bvh" && format != "glb" && format != "gltf")
    throw UsageError("--format: expected bvh, glb or gltf, found \"" + format + "\"");
  if (format != "bvh" && args.value("--units") != "m")
    throw UsageError("--units: glTF is in metres (the specification's unit); --units is for --format bvh");
  Scenario scenario = load_scenario(path);
  if (args.has("--avatars")) scenario = with_avatar_count(scenario, args.integer("--avatars", 0), path);
  if (args.has("--duration")) scenario.duration_s = args.number("--duration", 0);
  const std::string model_path = args.value("--model", default_model_path());
  const Model model = load_crowd_model(model_path);
  const int reference = neutral_style(model);
  const std::vector<PhaseMaps> maps = train_maps(model, style_mix(model, reference));
  SimulationOptions options;
  options.navigation.sensing_hz = args.number("--sensing-hz");
  if (args.has("--navigation")) {
    const std::string mode = args.value("--navigation");
    if (mode != "heading" && mode != "planner")
      throw UsageError("--navigation: expected heading or planner, found \"" + mode + "\"");
    scenario.navigation = mode == "planner" ? Navigation::planner : Navigation::heading;
  }
  const char* navigation =
      scenario.navigation.value_or(options.navigation.mode) == Navigation::planner ? "planner" : "heading";
  Simulation sim(model, scenario, maps, options);
  bvh.model_units_per_m = sim.units_per_m();
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = args.integer("--threads", hw);
  const long long steps = std::llround(scenario.duration_s / scenario.dt_s);
  std::optional<CrowdRecorder> recorder;
  if (args.has("--out")) {
    const double fps = args.number("--fps");
    recorder.emplace(sim, fps, std::llround(scenario.duration_s * fps) + 2);
    recorder->record(sim);  // frame 0: the start state
  }
  const auto t0 = std::chrono::steady_clock::now();
  for (long long k = 0; k < steps; ++k) {
    sim.step(threads);
    if (recorder) recorder->record(sim);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (recorder) {
    if (format == "bvh") recorder->write(sim, args.value("--out"), bvh);
    else recorder->write_gltf(sim, args.value("--out"), format == "glb");
  }
  const SimulationMetrics m = sim.metrics();
  // The crowd's foot skate, from the recorded walks (the captures' rule, crowd_skate.h).
  std::optional<CrowdSkate> skate;
  if (recorder && recorder->frames() >= 2) skate = crowd_foot_skate(*recorder, sim);
  if (args.flag("--json")) {
    nlohmann::json j{{"scenario", scenario.name},
                                {"model", model_path},
                                {"avatars", m.avatars},
                                {"steps", m.steps},
                                {"navigation", navigation},
                                {"collisions", m.collisions},
                                {"close_events", m.close_events},
                                {"wall_contacts", m.wall_contacts},
                                {"min_distance_m", optional_number(m.min_distance_m)},
                                {"deepest_penetration_m", optional_number(m.deepest_penetration_m)},
                                {"goals_reached", m.goals_reached},
                                {"goals_total", m.goals_total},
                                {"home_95_s", optional_number(m.home_95_s)},
                                {"path_ratio", optional_number(m.path_ratio)},
                                {"sync_cycles", optional_number(m.sync_cycles)},
                                {"follow_distance_error", optional_number(m.follow_distance_error)},
                                {"oscillator_resets", m.guard.resets()},
                                {"substepped_steps", m.guard.substepped_steps},
                                {"sensing_hz", sim.sensing_hz()},
                                {"seconds", m.seconds},
                                {"wall_seconds", wall}};
    if (skate) {
      j["foot_skate_worst_cm_s"] = optional_number(skate->worst_cm_s);
      j["foot_skate_worst_avatar"] = skate->worst_avatar;
      j["foot_skate_mean_cm_s"] = optional_number(skate->mean_cm_s);
      j["foot_skate_measured"] = skate->measured;
    }
    std::cout << j.dump() << "\n";
    return 0;
  }
  std::printf("scenario               %s\n", scenario.name.c_str());
  std::printf("model                  %s\n", model_path.c_str());
  std::printf("avatars                %d\n", m.avatars);
  std::printf("steps                  %lld (%.1f s simulated in %.1f s, %d thread(s))\n", m.steps, m.seconds, wall, threads);
  std::printf("navigation             %s (avatars sense the others at %.3g Hz)\n", navigation, sim.sensing_hz());
  std::printf("collisions             %lld (pair events of roots closer than 0.5 m, counted at every step)\n",
              m.collisions);
  std::printf("close_events           %lld (pair events closer than 0.45 m)\n", m.close_events);
  std::printf("wall_contacts          %lld (times a root came closer than 0.25 m to a wall)\n", m.wall_contacts);
  std::printf("min_distance_m         %s\n", formatted(m.min_distance_m, "%.3f").c_str());
  std::printf("deepest_penetration_m  %s (0.5 m - min_distance_m)\n", formatted(m.deepest_penetration_m, "%.3f").c_str());
  std::printf("goals_reached          %d of %d\n", m.goals_reached, m.goals_total);
  std::printf("home_95_s              %s (95 %% of the avatars with goals reached their last)\n",
              formatted(m.home_95_s, "%.1f").c_str());
  std::printf("path_ratio             %s (root path to the last goal over the straight line, mean)\n",
              formatted(m.path_ratio, "%.3f").c_str());
  std::printf("sync_cycles            %s\n", formatted(m.sync_cycles, "%.2f").c_str());
  std::printf("follow_distance_error  %s\n", formatted(m.follow_distance_error, "%.3f").c_str());
  std::printf("oscillator_resets      %lld (%lld non-finite, %lld diverged); %lld step(s) sub-stepped\n",
              m.guard.resets(), m.guard.non_finite_resets, m.guard.diverged_resets, m.guard.substepped_steps);
  if (skate) {
    std::printf("foot_skate_cm_s        worst %s (avatar %d), mean %s; %d of %d avatars measured (recorded frames)\n",
                formatted(skate->worst_cm_s, "%.2f").c_str(), skate->worst_avatar, formatted(skate->mean_cm_s, "%.2f").c_str(),
                skate->measured, m.avatars);
    for (int a = 0; a < m.avatars; ++a)
      if (!skate->cm_s[static_cast<size_t>(a)]) {
        std::printf("                       avatar %d not measured: %s\n", a, skate->reason[static_cast<size_t>(a)].c_str());
        break;  // one reason says it; the count above says how many
      }
  }
  if (recorder && format == "bvh")
    std::printf("wrote                  %d BVH files and paths.csv to %s\n", m.avatars, args.value("--out").c_str());
  else if (recorder)
    std::printf("wrote                  crowd.%s (%d avatars, %d frames at %g fps) and paths.csv to %s\n", format.c_str(),
                m.avatars, recorder->frames(), recorder->fps(), args.value("--out").c_str());
  return 0;
}

}  // namespace

const Command& simulate_command() {
  static const Command c{
      .name = "simulate",
      .summary = "Run a crowd scenario: coupled, navigating, emotional avatars; print metrics",
      .operands = "SCENARIO",
      .about = "Runs a crowd scenario (JSON, see docs/scenarios.md): avatars driven by coupled oscillators and the "
               "synergy model, navigating to their goals, avoiding each other and the obstacles, synchronising and "
               "changing emotion as the scenario says. Prints the metrics, counted at every step whatever the "
               "sensing rate: collisions (two roots closer than 0.5 m, counted per pair and approach), close_events "
               "(the same closer than 0.45 m), wall_contacts (times a root came closer than 0.25 m to one of the "
               "scenario's walls, counted per avatar and approach), min_distance_m (the closest two roots ever were, within 2.5 m), "
               "deepest_penetration_m (0.5 m - min_distance_m, 0 if none touched), goals_reached (of goals_total "
               "avatars with goals), home_95_s (seconds until 95 % of them reached their last goal; null if not "
               "within the run), path_ratio (mean of the root's path to its last goal over the straight line, over "
               "the avatars that reached it), "
               "sync_cycles (gait cycles from the coupling's switch-on until the Oc1 phase spread stays below 0.1 "
               "rad; null without coupling or if never synchronised), follow_distance_error (largest |d - d_set| / "
               "d_set of a follower after first coming within 10 % of d_set; null without followers), "
               "oscillator_resets (oscillators the numerical guard put back on their limit cycle after a non-finite "
               "or runaway value) and substepped_steps (oscillator steps split for stiff settings), seconds "
               "(simulated) and wall_seconds. With --out also the crowd's foot skate from the recorded walks "
               "(stance from the foot's own state, skate the horizontal speed of the held point, as synergy info and "
               "evaluate measure it): foot_skate_worst_cm_s and its avatar, foot_skate_mean_cm_s, and "
               "foot_skate_measured (avatars with a figure).",
      .options = {model_option(), scenario_avatars_option(), duration_option(1e6),
                  text("--out", "DIR",
                       "Write the crowd's animation (--format) and paths.csv of the root paths to DIR")
                      .completes(Complete::directory),
                  text("--format", "FORMAT", "bvh",
                       "What --out writes: bvh, avatar_<i>.bvh per avatar (standard BVH: Y up, the floor's x along X "
                       "and its y along -Z, a T-pose rest pose); glb or gltf, crowd.glb / crowd.gltf holding every "
                       "avatar as a skinned mannequin in its colour (glTF 2.0, metres, Y up); docs/export.md")
                      .completes(Complete::words, "bvh glb gltf"),
                  export_fps_option(), bvh_units_option(), threads_option(),
                  sensing_hz_option(),
                  text("--navigation", "MODE",
                       "How the avatars navigate: heading (eq. 11-13 and the speed rule) or planner (the velocity "
                       "planner the legs follow); default: the scenario's \"navigation\", else heading")
                      .completes(Complete::words, "heading planner"),
                  flag("--json",
                       "One JSON object: {\"scenario\", \"model\", \"avatars\", \"steps\", \"navigation\", "
                       "\"collisions\", \"close_events\", \"wall_contacts\", \"min_distance_m\", \"deepest_penetration_m\", "
                       "\"goals_reached\", \"goals_total\", \"home_95_s\", \"path_ratio\", \"sync_cycles\", "
                       "\"follow_distance_error\", \"oscillator_resets\", \"substepped_steps\", \"sensing_hz\", "
                       "\"seconds\", \"wall_seconds\"} and with --out \"foot_skate_worst_cm_s\", "
                       "\"foot_skate_worst_avatar\", \"foot_skate_mean_cm_s\", \"foot_skate_measured\"")},
      .run = run_simulate,
      .operand_completion = {Complete::json}};
  return c;
}

}  // namespace synergy::cli
