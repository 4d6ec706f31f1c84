// Renders a scenario to a video file offline: the simulation advances by a fixed number of
// steps per video frame (not wall-clock), each frame is drawn by VTK into an off-screen window
// of the requested size and written with OpenCV's VideoWriter (H.264 "avc1" in .mp4 by default).
//
// The file is written under a temporary name and renamed when done, so a failed export never
// leaves a broken file under the requested name. A cancelled export is finalised and kept
// (playable, with the frames written so far) and says so. Needs an X display (Debian's VTK has no
// EGL/OSMesa): headless machines run it under xvfb-run.
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "crowd/scenario.h"
#include "crowd/simulation.h"
#include "render/crowd_scene.h"
#include "render/model_data.h"
#include "synthesis/evaluate.h"

namespace synergy {

struct VideoSettings {
  std::string path;           // output file (.mp4, .avi, .mkv, .webm)
  int width = 1280, height = 720;
  double fps = 30;
  double duration_s = 10;     // simulated seconds
  std::string codec = "avc1"; // FourCC: avc1 (H.264), mp4v, MJPG, VP80, FFV1
  int threads = 2;            // crowd step threads
  int multi_samples = 0;      // anti-aliasing
  std::optional<double> alpha;  // intra-avatar coupling; default: the scenario's
  FigureMode figure = FigureMode::mannequin;
  // The camera (CrowdScene's framing): the whole crowd (-1) or one avatar close up, and the
  // framing camera's orbit (degrees per simulated second, 0: none).
  int framed_avatar = -1;
  double orbit_deg_s = 0;
  // A line of text in the top left corner of every frame (video_caption): the scenario's name,
  // the simulated time and, with a framed avatar, its styles and mu.
  bool overlay = false;
};

struct VideoResult {
  int frames = 0;         // written
  int frames_planned = 0;
  bool cancelled = false;
  double seconds = 0;     // wall-clock time of the export
  double render_fps() const { return seconds > 0 ? frames / seconds : 0; }
};

// Writes the video. `progress(frame, total)` is called after every frame; returning false
// cancels: the frames written so far are finalised and kept (VideoResult::cancelled), none written
// leaves no file. Throws std::runtime_error naming the file on a bad setting, a codec that cannot
// be opened or a write failure, including a finished file that does not read back
// (check_video_file): no new file is left under settings.path then, and an older file there is
// left as it was.
VideoResult export_video(const ModelData& data, const Scenario& scenario, const VideoSettings& settings,
                         const std::function<bool(int, int)>& progress = {});

// Writes a video of a capture beside the model's synergies fitted to it (ComparisonFigures:
// walking in place, side by side, looping at the captured period) for settings.duration_s, as
// export_video writes (the same file handling, errors and cancelling; settings.figure draws them,
// the scenario's camera and alpha settings do not apply). `model` must be the one `comparison`
// was made with.
VideoResult export_comparison_video(const Model& model, const ClipComparison& comparison, const VideoSettings& settings,
                                    const std::function<bool(int, int)>& progress = {});

// Checks that a finished video file opens, holds `frames` frames (within one: WebM and Matroska
// estimate the count from the duration) and that its last frame decodes. Returns an empty string
// when it does, else what is wrong.
std::string check_video_file(const std::string& path, int frames);

// Checks the settings (size 16..7680 x 16..4320 and even, fps 1..240, duration > 0 and at most
// an hour, FourCC of 4 characters). Returns an empty string when valid, else the reason.
std::string check_video_settings(const VideoSettings& settings);

}  // namespace synergy
