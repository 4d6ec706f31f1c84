// synergy bench video: the speed of the offline video export. Built into both programs
// (renderer.h): synergy-render measures, `synergy` runs synergy-render for it.
#include <cstdio>

#include "../common_options.h"
#include "../renderer.h"
#include "bench.h"

#ifdef SYNERGY_WITH_RENDER
#include <unistd.h>

#include <filesystem>

#include "../resources.h"
#include "crowd/scenario.h"
#include "render/body_bench.h"
#include "render/video_export.h"
#endif

namespace synergy::cli {

namespace {

#ifdef SYNERGY_WITH_RENDER

// Video export speed: N avatars of the plaza scenario at WxH for a few seconds of video.
int bench_video(const Args& args) {
  const int avatars = args.integer("--avatars");
  const int frames = args.integer("--frames");
  VideoSettings s;
  s.figure = parse_figure(args.value("--figure"));
  require_display();
  parse_size(args.value("--size"), s.width, s.height);
  s.codec = args.value("--codec");
  s.fps = 30;
  s.duration_s = frames / s.fps;
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  s.path = (dir / ("synergy-bench-video-" + std::to_string(::getpid()) + ".mp4")).string();
  const std::string plaza = scenario_path("plaza.json");
  Scenario scenario = with_avatar_count(load_scenario(plaza), avatars, plaza);
  const ModelData data = load_model_data(args.value("--model", default_model_path()));
  if (!args.flag("--json")) print_machine();
  if (args.flag("--compare-bodies")) {
    const BodyDrawingTimes t = compare_body_drawing(data, scenario, s.width, s.height, frames);
    if (args.flag("--json"))
      print_json({{"bench", "video bodies"}, {"avatars", avatars}, {"width", s.width}, {"height", s.height},
                  {"frames", t.frames}, {"mesh_fps", t.mesh_fps()}, {"glyphs_fps", t.glyphs_fps()},
                  {"mesh_triangles", t.mesh_triangles}, {"scene_fps", t.scene_fps()},
                  {"scene_triangles", t.scene_triangles}, {"scene_mannequins", t.scene_mannequins},
                  {"scene_fine_mannequins", t.scene_fine}});
    else
      std::printf("mannequins drawn, %d avatars, %dx%d, %d frames: one mesh %.1f frames/s (%lld triangles), "
                  "instanced glyphs %.1f frames/s; the scene's level of detail %.1f frames/s (%d mannequins, %d "
                  "fine, %lld triangles)\n",
                  avatars, s.width, s.height, t.frames, t.mesh_fps(), t.mesh_triangles, t.glyphs_fps(), t.scene_fps(),
                  t.scene_mannequins, t.scene_fine, t.scene_triangles);
    return 0;
  }
  const VideoResult r = export_video(data, scenario, s);
  std::error_code ignore;
  std::filesystem::remove(s.path, ignore);
  if (args.flag("--json"))
    print_json({{"bench", "video"}, {"avatars", avatars}, {"width", s.width}, {"height", s.height},
                {"frames", r.frames}, {"seconds", r.seconds}, {"frames_per_s", r.render_fps()}, {"codec", s.codec},
                {"figure", figure_mode_name(s.figure)}});
  else
    std::printf("video export: %d avatars as %ss, %dx%d %s: %d frames in %.2f s = %.1f frames/s\n", avatars,
                figure_mode_name(s.figure), s.width, s.height, s.codec.c_str(), r.frames, r.seconds, r.render_fps());
  return 0;
}

#else

int bench_video(const Args& args) { run_in_renderer({"bench", "video"}, args.argv()); }

#endif

}  // namespace

const Command& video_benchmark() {
  static const Command c{
      .name = "video",
      .summary = "Frames per second of the video export",
      .about = "Frames per second of the offline video export (simulation, VTK off-screen render, read-back, "
               "encoding) for the plaza scenario with N avatars; needs an X display (xvfb-run on a headless "
               "machine).",
      .options = {integer("--avatars", "N", 1, 10000, 50, "Avatars of the plaza"), size_option(),
                  integer("--frames", "N", 1, 100000, 150, "Frames rendered"), figure_option(),
                  text("--codec", "FOURCC", "avc1", std::string("Video codec: ") + kCodecs)
                      .completes(Complete::words, kCodecs),
                  flag("--compare-bodies",
                       "Instead: draw the mannequins (no encoding) as one mesh and as instanced glyphs, and "
                       "print both frame rates"),
                  model_option(), json_option()},
      .run = bench_video};
  return c;
}

}  // namespace synergy::cli
