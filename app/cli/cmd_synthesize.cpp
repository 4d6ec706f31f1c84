// synergy synthesize: one figure's walk, as the crowd plays it, to a BVH or glTF file (docs/export.md).
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "args.h"
#include "commands.h"
#include "common_options.h"
#include "crowd/export.h"
#include "crowd/navigation.h"
#include "crowd/simulation.h"
#include "mocap/bvh.h"
#include "resources.h"

namespace synergy::cli {

namespace {

constexpr double kPi = std::numbers::pi;

std::string style_names(const Model& model) {
  std::string s;
  for (const StyleModel& st : model.styles) s += (s.empty() ? "" : ", ") + st.name;
  return s;
}

int checked_style(const Model& model, const std::string& option, const std::string& name) {
  const int s = model.find_style(name);
  if (s < 0)
    throw std::invalid_argument(option + " " + name + ": the model has " + style_names(model));
  return s;
}

// Heading rate of the model's curved walk `style` at its own frequency, deg/s (positive: left).
double curved_rate_deg_s(const Model& model, int style) {
  const StyleModel& st = model.styles[static_cast<size_t>(style)];
  return st.turn_deg_per_cycle * st.frequency_hz;
}

// One avatar at the origin facing the floor's +x, walking straight on (radius 0), or along a
// circle of `radius_m` (positive: to the left): goals 2 m apart on it (the goal radius is 1 m, so
// the walker always aims 1 to 2 m ahead), more of them than the walk reaches.
Scenario one_walker(const Model& model, int style, double speed, double radius_m,
                    double duration_s) {
  Scenario s;
  s.name = "synthesize";
  s.duration_s = duration_s;
  s.avatars.resize(1);
  ScenarioAvatar& a = s.avatars[0];
  a.style = model.styles[static_cast<size_t>(style)].name;
  a.speed = speed;
  a.heading_rad = 0;
  a.phase_cycles = 0.0;
  if (radius_m != 0) {
    const double r = std::abs(radius_m), side = radius_m > 0 ? 1 : -1;
    const double length = 5 * speed * duration_s + 10;  // 5 m/s at --speed 1 is beyond any walk
    for (double arc = 2; arc <= length; arc += 2)
      a.goals_m.emplace_back(r * std::sin(arc / r), side * r * (1 - std::cos(arc / r)));
  }
  return s;
}

struct Walk {
  Clip clip;  // the model's form, frame 0 the start
  double seconds = 0;
  double turned_rad = 0;    // heading change over the walk
  double steady_rad_s = 0;  // heading rate after the first 2 s (the whole walk if shorter)
};

// `mu` of the morph toward `to`; without a morph `to` is empty.
Walk walk(const Model& model, const std::vector<PhaseMaps>& maps, const Scenario& scenario,
          const std::string& to, double mu, double fps) {
  Simulation sim(model, scenario, maps, SimulationOptions{});
  if (!to.empty()) {
    sim.set_styles(0, scenario.avatars[0].style, to);
    sim.set_emotion_override(0, mu);
  }
  const long long steps = std::llround(scenario.duration_s / scenario.dt_s);
  CrowdRecorder recorder(sim, fps, std::llround(scenario.duration_s * fps) + 2);
  recorder.record(sim);
  Walk w;
  const double settle_s = scenario.duration_s > 4 ? 2 : 0;
  double previous = sim.heading_rad(0), steady = 0;
  for (long long k = 0; k < steps; ++k) {
    sim.step(1);
    recorder.record(sim);
    const double d = wrap_angle(sim.heading_rad(0) - previous);
    w.turned_rad += d;
    if (sim.time_s() > settle_s) steady += d;
    previous = sim.heading_rad(0);
  }
  w.seconds = sim.time_s();
  w.steady_rad_s = steady / (w.seconds - settle_s);
  w.clip = recorder.clip(sim, 0);
  return w;
}

int run_synthesize(const Args& args) {
  if (!args.positional().empty())
    throw UsageError("unexpected operand \"" + args.positional()[0] + "\"");
  const std::string out = args.value("--output");
  const bool gltf = is_gltf_path(out);
  if (!gltf && (out.size() < 5 || out.substr(out.size() - 4) != ".bvh"))
    throw UsageError("-o: expected a file name ending in .bvh, .glb or .gltf, found \"" + out + "\"");
  BvhExport how;
  how.file_units_per_m = bvh_file_units_per_m(args);
  if (gltf && how.file_units_per_m != 1)
    throw UsageError("--units: glTF is in metres (the specification's unit); --units is for .bvh");
  const std::string model_path = args.value("--model", default_model_path());
  const Model model = load_crowd_model(model_path);
  const int style = checked_style(model, "--style", args.value("--style"));
  const bool morphing = args.has("--to");
  const int to = morphing ? checked_style(model, "--to", args.value("--to")) : style;
  if (args.has("--mu") && !morphing)
    throw UsageError("--mu: needs --to, the style to morph toward");
  const double speed = args.number("--speed");
  const double turn = args.number("--turn");
  // The crowd's heading controller reaches the full curved walk at most (the styles of the turn
  // roles, which scale with omega0 as --speed does); without both, the pivot's rate.
  const int left_style = model.find_role(StyleRole::turn_left), right_style = model.find_role(StyleRole::turn_right);
  const bool pivots = left_style < 0 || right_style < 0;
  const double pivot_deg_s = NavigationParams{}.max_turn_rate_rad_s * 180 / kPi;
  const double left = pivots ? pivot_deg_s : curved_rate_deg_s(model, left_style) * speed,
               right = pivots ? -pivot_deg_s : curved_rate_deg_s(model, right_style) * speed;
  if (turn > left || turn < right) {
    char b[200];
    std::snprintf(b, sizeof b, "--turn: %g is outside the model's range %.1f..%.1f deg/s at --speed %g (%s)", turn,
                  right, left, speed, pivots ? "pivoting on the stance foot: it has no curved walks" : "its curved walks");
    throw std::invalid_argument(b);
  }
  const double duration = args.number("--duration");
  const double fps = args.number("--fps");

  const std::vector<PhaseMaps> maps = train_maps(model, style_mix(model, neutral_style(model)));
  const double units_per_m = units_per_metre(model);
  how.model_units_per_m = units_per_m;
  const double mu = args.number("--mu");
  const std::string to_name = morphing ? model.styles[static_cast<size_t>(to)].name : "";
  // A curved path: the circle's radius from the style's captured speed, then corrected by the
  // heading rate the walk reaches (the synthesized speed and the goals' chords differ a little),
  // until within 2 % of --turn (three walks at most).
  double radius = 0;
  if (turn != 0)
    radius = model.styles[static_cast<size_t>(style)].speed / units_per_m * speed /
             (turn * kPi / 180);
  Walk w = walk(model, maps, one_walker(model, style, speed, radius, duration), to_name, mu, fps);
  for (int k = 0; k < 2 && turn != 0; ++k) {
    const double reached = w.steady_rad_s * 180 / kPi;
    if (std::abs(reached - turn) <= 0.02 * std::abs(turn) || reached * turn <= 0) break;
    radius *= reached / turn;
    w = walk(model, maps, one_walker(model, style, speed, radius, duration), to_name, mu, fps);
  }
  const double turned_rad = w.turned_rad, seconds = w.seconds;
  Clip clip = std::move(w.clip);
  const int pelvis = model.pelvis, up = clip.up_axis;
  const Eigen::Vector3d start = clip.translation(0, pelvis),
                        end = clip.translation(clip.frame_count() - 1, pelvis);
  double walked_m = 0;
  for (int f = 1; f < clip.frame_count(); ++f) {
    Eigen::Vector3d step = clip.translation(f, pelvis) - clip.translation(f - 1, pelvis);
    step(up) = 0;
    walked_m += step.norm() / units_per_m;
  }
  if (args.flag("--in-place"))  // the pelvis kept over the start: the floor axes' motion removed
    for (int f = 0; f < clip.frame_count(); ++f)
      for (int axis : {(up + 1) % 3, (up + 2) % 3}) clip.translation(f, pelvis)(axis) = start(axis);
  const std::string& style_name = model.styles[static_cast<size_t>(style)].name;
  if (gltf)
    write_gltf({gltf_figure(model, clip, units_per_m, 1, style_name,
                            mix_colour(style_colour(style_name), style_colour(morphing ? to_name : style_name), mu))},
               out, model.data_attribution);
  else
    write_bvh(export_bvh_clip(model, clip, how), out);
  Eigen::Vector3d moved = end - start;
  moved(up) = 0;
  std::printf("model     %s\n", model_path.c_str());
  std::printf("style     %s", model.styles[static_cast<size_t>(style)].name.c_str());
  if (morphing)
    std::printf(" morphed toward %s by mu %g", model.styles[static_cast<size_t>(to)].name.c_str(),
                args.number("--mu"));
  std::printf(
      "\nwalk      %.2f m in %.2f s (%.3f m/s), %.2f m from the start; turned %.1f deg, %.2f deg/s "
      "after the first "
      "%s%s\n",
      walked_m, seconds, walked_m / seconds, moved.norm() / units_per_m,
      turned_rad * 180 / kPi, w.steady_rad_s * 180 / kPi, duration > 4 ? "2 s" : "0 s",
      args.flag("--in-place") ? "; written in place" : "");
  std::printf("wrote     %s: %d frames at %g fps, %s%s\n", out.c_str(), clip.frame_count(), fps,
              how.file_units_per_m == 1 ? "metres" : "centimetres", gltf ? ", a skinned mannequin (glTF 2.0)" : "");
  return 0;
}

}  // namespace

const Command& synthesize_command() {
  static const Command c{
      .name = "synthesize",
      .summary = "Write one figure's synthesized walk (a style, a morph, a turn) as BVH or glTF",
      .about =
          "Walks one figure as the crowd runtime plays it, with no scenario: the oscillators and "
          "the phase-space "
          "maps of the model drive the style (or a morph of two), the legs carry it over the floor "
          "from the "
          "origin along the floor's +x, straight or along a circle turning --turn degrees a "
          "second. Writes the "
          "walk as standard BVH (docs/export.md: Y up, the floor's x along X and its y along -Z, a "
          "T-pose rest "
          "pose), or as glTF 2.0 (.glb, .gltf: the same skeleton as a skin, a mannequin skinned to it, "
          "metres) and prints the distance walked, the speed and the heading change.",
      .options = {model_option(),
                  text("--style", "STYLE", "The style to walk (one of the model's)")
                      .required("--style: which style?"),
                  text("--to", "STYLE", "Morph toward this style (with --mu)"),
                  number("--mu", "X", 0, 1, 0.5,
                         "How far toward --to: 0 the --style, 1 the --to style"),
                  number("--turn", "DEG_S", -360, 360, 0,
                         "Heading rate of a curved path, degrees a second (positive: left) at the "
                         "style's speed; "
                         "within the model's curved walks"),
                  number("--speed", "X", 0.2, 5, 1,
                         "Scale of the walk's frequency omega0 (a scenario's \"speed\")"),
                  number("--duration", "S", 0.1, 3600, 10, "Seconds to walk"), export_fps_option(),
                  bvh_units_option(),
                  flag(
                      "--in-place",
                      "Keep the pelvis over the start: the walk without its travel over the floor"),
                  text("--output", "OUT", "The file to write (atomically): OUT.bvh, OUT.glb or OUT.gltf")
                      .with_alias("-o")
                      .required("-o: which file to write? (-o OUT.bvh, OUT.glb or OUT.gltf)")
                      .completes(Complete::file)},
      .run = run_synthesize};
  return c;
}

}  // namespace synergy::cli
