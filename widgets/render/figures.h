// From a running Simulation to what the scene draws: the display skeleton (the joints from the
// pelvis down; capture roots above the pelvis, like Bandai's joint_Root at the floor, are left
// out), joint positions in metres with Y up, and one colour per avatar from its emotion.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "crowd/simulation.h"
#include "model/model.h"
#include "render/crowd_scene.h"

namespace synergy {

struct DisplaySkeleton {
  std::vector<int> joints;   // model joint index of each displayed joint (pelvis first)
  std::vector<int> parents;  // parent within `joints`, -1 for the pelvis
};

DisplaySkeleton display_skeleton(const Model& model);

// The colour of a style by its name (happy warm, sad blue, angry red, ...; others from a hash).
Rgb style_colour(const std::string& name);
// The avatar's colour: its two styles' colours mixed by its emotion mu.
Rgb avatar_colour(const Simulation& sim, int avatar);

// A model-space point (units as given) in the scene's frame: Y up, the same handedness.
Eigen::Vector3d to_display(const Eigen::Vector3d& p, int up_axis);
// A floor point (the model's two non-up axes in heading order, as in scenarios) on the scene's
// floor plane: (scene x, scene z).
Eigen::Vector2d floor_to_scene(const Eigen::Vector2d& floor, int up_axis);

// Fills positions (avatars x displayed joints, metres, Y up) and colours for CrowdScene.
void fill_figures(const Simulation& sim, const Model& model, const DisplaySkeleton& skeleton,
                  double units_per_m, std::vector<Eigen::Vector3f>& positions, std::vector<Rgb>& colours);

// Sets the scene up for a simulation: skeleton, goals, obstacles, a floor covering the start
// positions and goals.
void setup_scene(CrowdScene& scene, const Simulation& sim, const DisplaySkeleton& skeleton);

}  // namespace synergy
