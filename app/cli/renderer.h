// What `synergy render` and `synergy bench video` share. Built into each program on its own
// (app/CMakeLists.txt): synergy-render has the renderer (SYNERGY_WITH_RENDER); `synergy` runs
// that helper in its own place for these two commands (SYNERGY_RENDER_HELPER); a build without
// the GUI has neither.
#pragma once

#include <string>
#include <vector>

#include "args.h"

#ifdef SYNERGY_WITH_RENDER
#include "render/crowd_scene.h"
#include "render/model_data.h"
#endif

namespace synergy::cli {

// The codecs offered for --codec (FourCC).
inline constexpr const char* kCodecs = "avc1 mp4v MJPG VP80 FFV1";

// --figure mannequin|skeleton, default mannequin.
inline Option figure_option() {
  return text("--figure", "MODE", "mannequin", "Figures: mannequin (shaded bodies) or skeleton (lines and dots)")
      .completes(Complete::words, "mannequin skeleton");
}

// --size WxH, default 1280x720.
inline Option size_option() { return text("--size", "WxH", "1280x720", "Frame size, even numbers"); }

#ifdef SYNERGY_WITH_RENDER

// "1280x720" -> 1280, 720; UsageError naming --size otherwise.
void parse_size(const std::string& text, int& w, int& h);

// --figure's value; UsageError naming the choices otherwise.
FigureMode parse_figure(const std::string& text);

// The crowd model at `path` with the phase maps of its neutral style trained.
ModelData load_model_data(const std::string& path);

// Throws std::runtime_error saying what to do when there is no X display to render on (VTK would
// abort the process).
void require_display();

#else

// Runs `synergy-render COMMAND... ARGS...` in place of this process (same PID, so signals reach
// it), or throws saying why it cannot (no helper installed, or a build without the renderer).
[[noreturn]] void run_in_renderer(const std::vector<std::string>& command, const std::vector<std::string>& args);

#endif

}  // namespace synergy::cli
