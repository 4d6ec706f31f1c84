// synergy render: a scenario to a video file, headless (VTK off-screen + OpenCV). Built into both
// programs (renderer.h): synergy-render renders, `synergy` runs synergy-render for it.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "common_options.h"
#include "renderer.h"

#ifdef SYNERGY_WITH_RENDER
#include <cmath>
#include <functional>
#include <csignal>
#include <filesystem>
#include <signal.h>

#include "crowd/scenario.h"
#include "render/video_export.h"
#include "resources.h"
#include "synthesis/evaluate.h"
#endif

namespace synergy::cli {

namespace {

#ifdef SYNERGY_WITH_RENDER

volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void on_interrupt(int) { g_interrupted = 1; }

// SIGINT and SIGTERM end the export after the current frame (the file is finalised); the handler
// is reset by the first signal, so a second one stops the program at once.
void stop_export_on_interrupt() {
  struct sigaction sa {};
  sa.sa_handler = on_interrupt;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

std::string default_codec(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".avi") return "MJPG";
  if (ext == ".webm") return "VP80";
  if (ext == ".mkv") return "FFV1";
  return "avc1";
}

// --camera overview | orbit | follow:N into the settings.
constexpr double kOrbitDegS = 10;
void parse_camera(const std::string& text, VideoSettings& s) {
  if (text == "overview") return;
  if (text == "orbit") {
    s.orbit_deg_s = kOrbitDegS;
    return;
  }
  if (text.rfind("follow:", 0) == 0 && text.size() > 7 && text.size() <= 14 &&
      text.find_first_not_of("0123456789", 7) == std::string::npos) {
    s.framed_avatar = std::stoi(text.substr(7));
    return;
  }
  throw UsageError("--camera: expected overview, orbit or follow:N (N an avatar's index), found \"" + text + "\"");
}

// Progress on stderr every 30 frames (unless --json); false (stop) once SIGINT or SIGTERM came.
std::function<bool(int, int)> frame_progress(bool tty) {
  return [tty](int frame, int total) {
    if (tty && (frame % 30 == 0 || frame == total)) {
      std::fprintf(stderr, "\rrendering frame %d of %d", frame, total);
      if (frame == total) std::fputc('\n', stderr);
    }
    return g_interrupted == 0;
  };
}

// What an interrupted export kept.
void say_interrupted(const std::string& output, const VideoResult& r, bool tty) {
  if (tty) std::fputc('\n', stderr);
  if (r.frames > 0)
    std::fprintf(stderr, "synergy render: %s: interrupted after %d of %d frames; kept as a finalised, playable video\n",
                 output.c_str(), r.frames, r.frames_planned);
  else
    std::fprintf(stderr, "synergy render: %s: interrupted before the first frame; no file was written\n", output.c_str());
}

// synergy render --compare CLIP: the clip's averaged cycle beside the model's synergies fitted
// to it (export_comparison_video).
int run_compare(const Args& args) {
  if (!args.positional().empty())
    throw UsageError("--compare renders a capture file, not a scenario: give one or the other");
  for (const char* other : {"--camera", "--avatars", "--overlay", "--threads"})
    if (other == std::string("--overlay") ? args.flag(other) : args.has(other))
      throw UsageError(std::string("--compare has its own camera and two figures: ") + other + " does not apply");
  const std::string output = args.value("--output");
  const std::string clip = args.value("--compare");
  VideoSettings s;
  s.figure = parse_figure(args.value("--figure"));
  require_display();
  s.path = output;
  parse_size(args.value("--size"), s.width, s.height);
  s.fps = args.number("--fps");
  s.codec = args.value("--codec", default_codec(output));
  s.duration_s = 1;  // checked below once the clip's period is known
  std::string bad = check_video_settings(s);
  if (!bad.empty()) throw UsageError(bad);
  const ModelData data = load_model_data(args.value("--model", default_model_path()));
  const ClipComparison c = compare_clip(*data.model, clip, args.value("--label", ""));
  s.duration_s = args.has("--duration") ? args.number("--duration") : 3 * c.cycle.period_s;  // three cycles
  bad = check_video_settings(s);
  if (!bad.empty()) throw UsageError(bad);
  const bool tty = !args.flag("--json");
  stop_export_on_interrupt();
  const VideoResult r = export_comparison_video(*data.model, c, s, frame_progress(tty));
  if (r.cancelled) say_interrupted(output, r, tty);
  const bool has_style = !std::isnan(c.cycle.vaf);
  if (args.flag("--json")) {
    std::cout << nlohmann::json{{"output", output},
                                {"compare", clip},
                                {"style", c.cycle.style},
                                {"fit_vaf", c.fit.vaf},
                                {"style_vaf", has_style ? nlohmann::json(c.cycle.vaf) : nlohmann::json()},
                                {"period_s", c.cycle.period_s},
                                {"frames", r.frames},
                                {"width", s.width},
                                {"height", s.height},
                                {"fps", s.fps},
                                {"codec", s.codec},
                                {"figure", figure_mode_name(s.figure)},
                                {"seconds", r.seconds},
                                {"render_fps", r.render_fps()},
                                {"cancelled", r.cancelled},
                                {"frames_planned", r.frames_planned}}
                     .dump()
              << "\n";
  } else if (!r.cancelled) {
    std::printf("%s: %d frames %dx%d at %g fps (%s), rendered in %.1f s (%.1f frames/s)\n", output.c_str(), r.frames,
                s.width, s.height, s.fps, s.codec.c_str(), r.seconds, r.render_fps());
    char style_vaf[64] = "none in the model";
    if (has_style) std::snprintf(style_vaf, sizeof style_vaf, "VAF %.3f", c.cycle.vaf);
    std::printf("left: %s, its averaged gait cycle (period %.2f s); right: the model's sources and delays fitted to it, "
                "VAF %.3f; the model's style \"%s\": %s\n",
                clip.c_str(), c.cycle.period_s, c.fit.vaf, c.cycle.style.c_str(), style_vaf);
  }
  return r.cancelled ? 130 : 0;
}

int run_render(const Args& args) {
  if (args.has("--compare")) return run_compare(args);
  if (args.has("--label")) throw UsageError("--label names the clip of --compare; a scenario's styles are in its file");
  if (args.positional().size() != 1) throw UsageError("expected one scenario file (or --compare CLIP)");
  const std::string output = args.value("--output");
  const std::string scenario_path = args.positional()[0];
  Scenario scenario = load_scenario(scenario_path);
  if (args.has("--avatars")) scenario = with_avatar_count(scenario, args.integer("--avatars", 0), scenario_path);
  VideoSettings s;
  s.figure = parse_figure(args.value("--figure"));  // usage errors before the display's
  parse_camera(args.value("--camera", "overview"), s);
  s.overlay = args.flag("--overlay");
  require_display();
  s.path = output;
  parse_size(args.value("--size"), s.width, s.height);
  s.fps = args.number("--fps");
  s.duration_s = args.number("--duration", scenario.duration_s);
  s.codec = args.value("--codec", default_codec(output));
  s.threads = args.integer("--threads");
  const std::string bad = check_video_settings(s);
  if (!bad.empty()) throw UsageError(bad);
  const ModelData data = load_model_data(args.value("--model", default_model_path()));
  const bool tty = !args.flag("--json");
  stop_export_on_interrupt();
  const VideoResult r = export_video(data, scenario, s, frame_progress(tty));
  if (r.cancelled) say_interrupted(output, r, tty);
  if (args.flag("--json")) {
    std::cout << nlohmann::json{{"output", output},       {"frames", r.frames}, {"width", s.width},
                                {"height", s.height},     {"fps", s.fps},       {"codec", s.codec},
                                {"figure", figure_mode_name(s.figure)},
                                {"seconds", r.seconds},   {"render_fps", r.render_fps()},
                                {"cancelled", r.cancelled}, {"frames_planned", r.frames_planned}}
                     .dump()
              << "\n";
  } else if (!r.cancelled) {
    std::printf("%s: %d frames %dx%d at %g fps (%s), rendered in %.1f s (%.1f frames/s)\n", output.c_str(), r.frames,
                s.width, s.height, s.fps, s.codec.c_str(), r.seconds, r.render_fps());
  }
  return r.cancelled ? 130 : 0;
}

#else

int run_render(const Args& args) { run_in_renderer({"render"}, args.argv()); }

#endif

}  // namespace

const Command& render_command() {
  static const Command c{
      .name = "render",
      .summary = "Render a scenario to a video file (H.264 .mp4 by default; needs an X display)",
      .operands = "SCENARIO | --compare CLIP",
      .about = "Renders the scenario offline to a video: the simulation advances a fixed number of steps per frame "
               "(not wall-clock), so the video is smooth on any machine. The file is written under a temporary name "
               "and renamed when complete; on an error no file is left (an older file of that name stays as it "
               "was). Interrupted (Ctrl-C, SIGTERM), it stops after the current frame and keeps the frames written "
               "as a finalised, playable file, says so and exits with status 130; a second Ctrl-C stops at once.\n"
               "With --compare CLIP instead of a scenario it renders a capture file beside the model: the clip's "
               "averaged gait cycle (left, grey) and the model's sources and delays fitted to it (right), the same "
               "body and camera, walking in place at the captured period (three cycles unless --duration), and "
               "prints both VAFs, as the studio's Data tab shows them.\n"
               "Needs an X display (Debian's VTK has no EGL/OSMesa): on a machine without one, run it as\n"
               "  xvfb-run -a -s '-screen 0 1280x800x24' synergy render ...",
      .options = {text("--output", "VIDEO",
                       "Output file: .mp4 (default codec avc1 = H.264), .avi (MJPG), .webm (VP80), .mkv (FFV1)")
                      .with_alias("-o")
                      .required("no output file")
                      .completes(Complete::file),
                  model_option(), size_option(), figure_option(),
                  text("--camera", "MODE",
                       "overview (every avatar in frame as the crowd moves), orbit (the same, circling at 10 deg/s) "
                       "or follow:N (avatar N close up, from where the overview starts)")
                      .default_is("overview")
                      .completes(Complete::words, "overview orbit follow:0"),
                  flag("--overlay",
                       "A line of text in the top left corner: the scenario's name and the time, and with "
                       "--camera follow:N that avatar's styles and mu"),
                  number("--fps", "F", 1, 240, 30, "Frames per second"),
                  number("--duration", "S", 0.01, 3600, "Seconds of video")
                      .default_is("the scenario's duration_s; with --compare three captured cycles"),
                  text("--codec", "FOURCC", std::string("Video codec: ") + kCodecs)
                      .default_is("by the extension")
                      .completes(Complete::words, kCodecs),
                  scenario_avatars_option(), integer("--threads", "T", 1, 64, 2, "Crowd step threads"),
                  text("--compare", "CLIP",
                       "A capture file (BVH, or ASF/AMC's .amc) to render beside the model's synergies fitted to it, "
                       "instead of a scenario")
                      .completes(Complete::capture),
                  text("--label", "STYLE", "With --compare: the clip's style label")
                      .default_is("from the file name"),
                  flag("--json", "Print the result as JSON")},
      .run = run_render,
      .operand_completion = {Complete::json}};
  return c;
}

}  // namespace synergy::cli
