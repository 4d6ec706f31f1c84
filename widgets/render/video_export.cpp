#include "render/video_export.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <stdexcept>
#include <vtkNew.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>

#include "render/comparison.h"
#include "render/crowd_scene.h"
#include "render/figures.h"

namespace synergy {

std::string check_video_settings(const VideoSettings& s) {
  if (s.path.empty()) return "no output file";
  if (s.width < 16 || s.width > 7680 || s.height < 16 || s.height > 4320)
    return "size " + std::to_string(s.width) + "x" + std::to_string(s.height) + " is outside 16x16..7680x4320";
  if (s.width % 2 != 0 || s.height % 2 != 0) return "width and height must be even (H.264)";
  if (!(s.fps >= 1 && s.fps <= 240)) return "frame rate must be within 1..240";
  if (!(s.duration_s > 0 && s.duration_s <= 3600)) return "duration must be within 0..3600 s";
  if (s.codec.size() != 4) return "codec must be a FourCC of 4 characters (avc1, mp4v, MJPG, VP80, FFV1)";
  if (s.threads < 1 || s.threads > 64) return "threads must be within 1..64";
  return {};
}

std::string check_video_file(const std::string& path, int frames) {
  cv::VideoCapture video(path, cv::CAP_FFMPEG);
  if (!video.isOpened()) return "the written file does not open as a video";
  const double count = video.get(cv::CAP_PROP_FRAME_COUNT);
  if (!(count >= 1)) return "its frame count cannot be read: the container was not finalised";
  // WebM and Matroska give the count as duration x fps, which may round one frame off on a long
  // video: a false alarm here would delete a good render, so one frame of slack.
  const long long counted = std::llround(count);
  if (counted < frames - 1 || counted > frames + 1)
    return "it holds " + std::to_string(counted) + " of the " + std::to_string(frames) + " frames written";
  cv::Mat last;  // the container's index can be right while the data is cut short
  video.set(cv::CAP_PROP_POS_FRAMES, static_cast<double>(std::min<long long>(counted, frames) - 1));
  if (!video.read(last) || last.empty()) return "its last frame cannot be read back";
  return {};
}

namespace {

// Renders `window` once per frame after `draw(frame)` has posed its scene (frame 0: the start)
// and writes the frames to settings.path as export_video documents: under a temporary name,
// checked and renamed when complete, removed on an error, finalised when `progress` cancels.
VideoResult write_video(const VideoSettings& settings, vtkRenderWindow* window, const std::function<void(int)>& draw,
                        const std::function<bool(int, int)>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  // Same directory (so the rename is atomic), same extension (OpenCV picks the container by it).
  const std::filesystem::path target(settings.path);
  std::filesystem::path temp = target;
  temp.replace_filename("." + target.stem().string() + ".partial" + target.extension().string());
  const int fourcc = cv::VideoWriter::fourcc(settings.codec[0], settings.codec[1], settings.codec[2], settings.codec[3]);
  cv::VideoWriter writer;
  if (!writer.open(temp.string(), cv::CAP_FFMPEG, fourcc, settings.fps, cv::Size(settings.width, settings.height))) {
    std::error_code ignore;
    std::filesystem::remove(temp, ignore);
    throw std::runtime_error(settings.path + ": cannot open a video writer for codec \"" + settings.codec +
                             "\" (try avc1 with .mp4, mp4v, MJPG with .avi, VP80 with .webm, FFV1 with .mkv)");
  }

  VideoResult result;
  result.frames_planned = static_cast<int>(std::lround(settings.duration_s * settings.fps));
  vtkNew<vtkUnsignedCharArray> pixels;
  cv::Mat rgb(settings.height, settings.width, CV_8UC3), bgr;
  try {
    for (int f = 0; f < result.frames_planned; ++f) {
      draw(f);
      window->Render();
      if (!window->GetPixelData(0, 0, settings.width - 1, settings.height - 1, 0, pixels))
        throw std::runtime_error(settings.path + ": cannot read the rendered frame back");
      // VTK's rows run bottom-up.
      const unsigned char* src = pixels->GetPointer(0);
      for (int y = 0; y < settings.height; ++y)
        std::memcpy(rgb.ptr(settings.height - 1 - y), src + static_cast<size_t>(y) * settings.width * 3,
                    static_cast<size_t>(settings.width) * 3);
      cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
      writer.write(bgr);
      ++result.frames;
      if (progress && !progress(result.frames, result.frames_planned)) {
        result.cancelled = true;
        break;
      }
    }
  } catch (...) {
    writer.release();
    std::error_code ignore;
    std::filesystem::remove(temp, ignore);
    throw;
  }
  writer.release();  // finalises the container (moov atom): the file plays
  std::error_code ec;
  if (result.frames == 0) {
    std::filesystem::remove(temp, ec);
  } else {
    // OpenCV's write() reports nothing: a full disk or a size limit shows only as a file that does
    // not play back. Such a file is removed, never moved into place.
    const std::string broken = check_video_file(temp.string(), result.frames);
    if (!broken.empty()) {
      std::filesystem::remove(temp, ec);
      throw std::runtime_error(settings.path + ": the video could not be written (" + broken +
                               "; disk full?); no file was kept");
    }
    std::filesystem::rename(temp, target, ec);
    if (ec) {
      std::filesystem::remove(temp, ec);
      throw std::runtime_error(settings.path + ": cannot move the finished video into place: " + ec.message());
    }
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

// An off-screen window of the settings' size with `renderer` in it.
void open_window(vtkRenderWindow* window, vtkRenderer* renderer, const VideoSettings& settings) {
  window->SetOffScreenRendering(true);
  window->SetSize(settings.width, settings.height);
  window->SetMultiSamples(settings.multi_samples);
  window->AddRenderer(renderer);
}

}  // namespace

VideoResult export_video(const ModelData& data, const Scenario& scenario, const VideoSettings& settings,
                         const std::function<bool(int, int)>& progress) {
  const std::string bad = check_video_settings(settings);
  if (!bad.empty()) throw std::runtime_error(settings.path + ": " + bad);
  if (!data.model || !data.maps) throw std::runtime_error(settings.path + ": no model to render");
  const auto t0 = std::chrono::steady_clock::now();

  SimulationOptions options;
  const double units_per_m = units_per_metre(*data.model);
  options.units_per_m = units_per_m;
  Simulation sim(*data.model, scenario, *data.maps, options);
  if (settings.alpha) sim.set_alpha(*settings.alpha);
  const DisplaySkeleton skeleton = display_skeleton(*data.model);

  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkRenderWindow> window;
  open_window(window, renderer, settings);
  CrowdScene scene(renderer);
  setup_scene(scene, sim, skeleton, units_per_m);
  scene.setFigureMode(settings.figure);
  if (settings.framed_avatar >= sim.size())
    throw std::invalid_argument(settings.path + ": no avatar " + std::to_string(settings.framed_avatar) +
                                " to follow: the scenario has " + std::to_string(sim.size()) + " (0 .. " +
                                std::to_string(sim.size() - 1) + ")");
  scene.setFramedAvatar(settings.framed_avatar);
  scene.setOrbit(settings.orbit_deg_s);

  const double frame_s = 1.0 / settings.fps;
  double backlog = 0;
  std::vector<Eigen::Vector3f> positions;
  std::vector<Rgb> colours;
  std::vector<int> stance;
  std::vector<float> scales;
  VideoResult result = write_video(settings, window, [&](int f) {
    if (f > 0) {  // frame 0 shows the start
      backlog += frame_s;
      while (backlog >= sim.dt_s() * 0.999) {
        sim.step(settings.threads);
        backlog -= sim.dt_s();
      }
    }
    fill_figures(sim, *data.model, skeleton, units_per_m, positions, colours);
    fill_contacts(sim, skeleton, stance, scales);
    scene.setFigures(positions, colours, stance, scales);
    scene.updateView(f > 0 ? frame_s : 0);  // the crowd stays in frame
    if (settings.overlay) scene.setCaption(video_caption(sim, settings.framed_avatar));
  }, progress);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

VideoResult export_comparison_video(const Model& model, const ClipComparison& comparison, const VideoSettings& settings,
                                    const std::function<bool(int, int)>& progress) {
  const std::string bad = check_video_settings(settings);
  if (!bad.empty()) throw std::runtime_error(settings.path + ": " + bad);
  const auto t0 = std::chrono::steady_clock::now();
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkRenderWindow> window;
  open_window(window, renderer, settings);
  CrowdScene scene(renderer);
  ComparisonFigures figures(model, comparison);
  figures.setup(scene);
  scene.setFigureMode(settings.figure);
  std::vector<Eigen::Vector3f> positions;
  std::vector<Rgb> colours;
  VideoResult result = write_video(settings, window, [&](int f) {
    figures.pose(f / settings.fps, positions, colours);
    scene.setFigures(positions, colours);
  }, progress);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace synergy
