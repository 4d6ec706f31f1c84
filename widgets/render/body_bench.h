// How to draw a crowd of mannequins fastest, measured: the scene's way (one vtkPolyData holding
// every body's capsules, rewritten each frame) against instanced glyphs (a vtkGlyph3DMapper
// drawing one cylinder per limb, oriented and scaled per instance, and one sphere per limb end);
// and the scene as it draws by default, with its level of detail.
// Both draw the same frames of a running scenario (simulated first, so only the drawing is
// timed) off-screen, with the scene's floor, shadows and framing camera. `synergy bench video
// --compare-bodies` prints the result.
#pragma once

#include <string>

#include "crowd/scenario.h"
#include "render/model_data.h"

namespace synergy {

struct BodyDrawingTimes {
  // Wall-clock seconds for all frames, each drawn and read back: every body as the fine mesh, as
  // glyphs, and the scene as it draws by default (its level of detail).
  double mesh_s = 0, glyphs_s = 0, scene_s = 0;
  int frames = 0;
  long long mesh_triangles = 0, scene_triangles = 0;  // the bodies' triangles in the last frame
  int scene_mannequins = 0, scene_fine = 0;           // the scene's, last frame
  double mesh_fps() const { return mesh_s > 0 ? frames / mesh_s : 0; }
  double scene_fps() const { return scene_s > 0 ? frames / scene_s : 0; }
  double glyphs_fps() const { return glyphs_s > 0 ? frames / glyphs_s : 0; }
};

// Throws std::runtime_error when the model has no maps.
BodyDrawingTimes compare_body_drawing(const ModelData& data, const Scenario& scenario, int width,
                                      int height, int frames);

}  // namespace synergy
