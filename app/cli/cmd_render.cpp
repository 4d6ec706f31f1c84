// synergy render: a scenario to a video file, headless (VTK off-screen + OpenCV); and
// synergy bench video: how fast that is.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <iostream>

#include "args.h"
#include "commands.h"
#include "resources.h"
#include "crowd/scenario.h"
#include "synthesis/synthesis.h"

#if defined(SYNERGY_RENDER_HELPER) && !defined(SYNERGY_WITH_RENDER)
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "util/resources.h"
#endif

#ifdef SYNERGY_WITH_RENDER
#include <X11/Xlib.h>

#include <csignal>
#include <cstdlib>
#include <signal.h>
#include <unistd.h>

#include "render/model_data.h"
#include "render/video_export.h"
#endif

namespace synergy::cli {

const char* const kRenderHelp =
    "Usage: synergy render SCENARIO -o VIDEO [--model M] [--size WxH] [--fps F] [--duration S]\n"
    "                      [--codec FOURCC] [--avatars N] [--threads T] [--json]\n"
    "\n"
    "Renders the scenario offline to a video: the simulation advances a fixed number of steps per\n"
    "frame (not wall-clock), so the video is smooth on any machine. The file is written under a\n"
    "temporary name and renamed when complete; on an error no file is left (an older file of that\n"
    "name stays as it was). Interrupted (Ctrl-C, SIGTERM), it stops after the current frame and\n"
    "keeps the frames written as a finalised, playable file, says so and exits with status 130;\n"
    "a second Ctrl-C stops at once.\n"
    "Needs an X display (Debian's VTK has no EGL/OSMesa): on a machine without one, run it as\n"
    "  xvfb-run -a -s '-screen 0 1280x800x24' synergy render ...\n"
    "\n"
    "Options:\n"
    "  -o, --output VIDEO  Output file: .mp4 (default codec avc1 = H.264), .avi (MJPG), .webm (VP80),\n"
    "                      .mkv (FFV1)\n"
    "  --model M           Model file (default: the bundled default model)\n"
    "  --size WxH          Frame size, even numbers (default 1280x720)\n"
    "  --fps F             Frames per second, 1..240 (default 30)\n"
    "  --duration S        Simulated seconds (default: the scenario's duration)\n"
    "  --codec FOURCC      avc1, mp4v, MJPG, VP80, FFV1 (default: by the extension)\n"
    "  --avatars N         Avatar count of a generated scenario (circle-swap, plaza)\n"
    "  --threads T         Crowd step threads (default 2)\n"
    "  --json              Print the result as JSON\n";

#ifdef SYNERGY_WITH_RENDER

namespace {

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

void parse_size(const std::string& text, int& w, int& h) {
  const size_t x = text.find('x');
  try {
    if (x == std::string::npos) throw std::invalid_argument("no x");
    size_t used = 0;
    w = std::stoi(text.substr(0, x), &used);
    if (used != x) throw std::invalid_argument("width");
    const std::string hs = text.substr(x + 1);
    h = std::stoi(hs, &used);
    if (used != hs.size()) throw std::invalid_argument("height");
  } catch (const std::exception&) {
    throw UsageError("--size: expected WxH (e.g. 1280x720), got '" + text + "'");
  }
}

ModelData load_model_data(const std::string& path) {
  auto model = std::make_shared<const Model>(load_crowd_model(path));
  const int reference = neutral_style(*model);
  auto maps = std::make_shared<const std::vector<PhaseMaps>>(train_maps(*model, style_mix(*model, reference)));
  return {model, maps};
}

// VTK aborts the process when it cannot reach an X server: check first and say what to do.
void require_display() {
  const std::string hint = "; on a machine without one run it as xvfb-run -a -s '-screen 0 1280x800x24' synergy ...";
  const char* display = std::getenv("DISPLAY");
  if (!display || !*display) throw std::runtime_error("no X display (DISPLAY is not set)" + hint);
  Display* d = XOpenDisplay(nullptr);
  if (!d) throw std::runtime_error("cannot open the X display " + std::string(display) + hint);
  XCloseDisplay(d);
}

}  // namespace

int run_render(const std::vector<std::string>& argv) {
  Args args(argv, {"--json"},
            {"-o", "--output", "--model", "--size", "--fps", "--duration", "--codec", "--avatars", "--threads"});
  if (args.positional().size() != 1) throw UsageError("expected one scenario file");
  const std::string output = args.value("-o", args.value("--output"));
  if (output.empty()) throw UsageError("-o VIDEO is required");
  const std::string scenario_path = args.positional()[0];
  Scenario scenario = load_scenario(scenario_path);
  if (args.has("--avatars"))
    scenario = with_avatar_count(scenario, args.integer("--avatars", 0, 1, 1000000), scenario_path);
  require_display();
  VideoSettings s;
  s.path = output;
  parse_size(args.value("--size", "1280x720"), s.width, s.height);
  s.fps = args.number("--fps", 30, 1, 240);
  s.duration_s = args.number("--duration", scenario.duration_s, 0.01, 3600);
  s.codec = args.value("--codec", default_codec(output));
  s.threads = args.integer("--threads", 2, 1, 64);
  const std::string bad = check_video_settings(s);
  if (!bad.empty()) throw UsageError(bad);
  const ModelData data = load_model_data(args.value("--model", default_model_path()));
  const bool tty = !args.flag("--json");
  stop_export_on_interrupt();
  const VideoResult r = export_video(data, scenario, s, [tty](int frame, int total) {
    if (tty && (frame % 30 == 0 || frame == total)) {
      std::fprintf(stderr, "\rrendering frame %d of %d", frame, total);
      if (frame == total) std::fputc('\n', stderr);
    }
    return g_interrupted == 0;
  });
  if (r.cancelled) {
    if (tty) std::fputc('\n', stderr);
    if (r.frames > 0)
      std::fprintf(stderr, "synergy render: %s: interrupted after %d of %d frames; kept as a finalised, playable video\n",
                   output.c_str(), r.frames, r.frames_planned);
    else
      std::fprintf(stderr, "synergy render: %s: interrupted before the first frame; no file was written\n",
                   output.c_str());
  }
  if (args.flag("--json")) {
    std::cout << nlohmann::json{{"output", output},       {"frames", r.frames}, {"width", s.width},
                                {"height", s.height},     {"fps", s.fps},       {"codec", s.codec},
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

// Video export speed: N avatars of the plaza scenario at WxH for a few seconds of video.
int run_bench_video(const std::vector<std::string>& argv) {
  Args args(argv, {"--json"}, {"--avatars", "--size", "--frames", "--model", "--codec"});
  const int avatars = args.integer("--avatars", 50, 1, 10000);
  const int frames = args.integer("--frames", 150, 1, 100000);
  require_display();
  VideoSettings s;
  parse_size(args.value("--size", "1280x720"), s.width, s.height);
  s.codec = args.value("--codec", "avc1");
  s.fps = 30;
  s.duration_s = frames / s.fps;
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  s.path = (dir / ("synergy-bench-video-" + std::to_string(::getpid()) + ".mp4")).string();
  const std::string plaza = scenario_path("plaza.json");
  Scenario scenario = with_avatar_count(load_scenario(plaza), avatars, plaza);
  const ModelData data = load_model_data(args.value("--model", default_model_path()));
  const VideoResult r = export_video(data, scenario, s);
  std::error_code ignore;
  std::filesystem::remove(s.path, ignore);
  if (args.flag("--json"))
    std::cout << nlohmann::json{{"bench", "video"}, {"avatars", avatars}, {"width", s.width}, {"height", s.height},
                                {"frames", r.frames}, {"seconds", r.seconds}, {"frames_per_s", r.render_fps()}, {"codec", s.codec}}
                     .dump()
              << "\n";
  else
    std::printf("video export: %d avatars, %dx%d %s: %d frames in %.2f s = %.1f frames/s\n", avatars, s.width,
                s.height, s.codec.c_str(), r.frames, r.seconds, r.render_fps());
  return 0;
}

#elif defined(SYNERGY_RENDER_HELPER)

// `synergy` itself links neither VTK nor OpenCV (every other command starts in milliseconds
// instead of loading some 280 shared libraries); render and bench video run in the helper
// program built with them, which replaces this process (same PID, so signals reach it).
namespace {

// Runs `synergy-render COMMAND... ARGS...` in place of this process.
[[noreturn]] void run_helper(const std::vector<std::string>& command, const std::vector<std::string>& args) {
  std::vector<std::string> argv = {SYNERGY_RENDER_HELPER};
  argv.insert(argv.end(), command.begin(), command.end());
  argv.insert(argv.end(), args.begin(), args.end());
  const std::string here = executable_dir();
  // Beside this program in the build tree; where CMake installs it (relative to the bindir).
  const std::string candidates[] = {here + "/" SYNERGY_RENDER_HELPER,
                                    here + "/" SYNERGY_RENDER_HELPER_FROM_BINDIR "/" SYNERGY_RENDER_HELPER};
  const std::string* helper = nullptr;
  for (const std::string& c : candidates)
    if (::access(c.c_str(), X_OK) == 0) {
      helper = &c;
      break;
    }
  if (!helper)
    throw std::runtime_error("the renderer " SYNERGY_RENDER_HELPER " is not installed (looked in " + candidates[0] +
                             " and " + candidates[1] + ")");
  // The helper uses the resources this program found (its own place is elsewhere; a
  // SYNERGY_RESOURCES_DIR without the bundled model was already passed over here).
  ::setenv("SYNERGY_RESOURCES_DIR", resource_dir().c_str(), 1);
  std::vector<char*> c_argv;
  for (std::string& a : argv) c_argv.push_back(a.data());
  c_argv.push_back(nullptr);
  std::fflush(stdout);
  ::execv(helper->c_str(), c_argv.data());
  throw std::runtime_error("cannot run " + *helper + ": " + std::strerror(errno));
}

}  // namespace

int run_render(const std::vector<std::string>& argv) { run_helper({"render"}, argv); }
int run_bench_video(const std::vector<std::string>& argv) { run_helper({"bench", "video"}, argv); }

#else

int run_render(const std::vector<std::string>&) {
  throw std::runtime_error("this build has no renderer (configure with -DSYNERGY_BUILD_GUI=ON)");
}
int run_bench_video(const std::vector<std::string>&) {
  throw std::runtime_error("this build has no renderer (configure with -DSYNERGY_BUILD_GUI=ON)");
}

#endif

}  // namespace synergy::cli
