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
#include "body/mannequin.h"

namespace synergy {

struct DisplaySkeleton {
  std::vector<int> joints;   // model joint index of each displayed joint (pelvis first)
  std::vector<int> parents;  // parent within `joints`, -1 for the pelvis
};

DisplaySkeleton display_skeleton(const Model& model);

// The avatar's colour: its two styles' colours mixed by its emotion mu.
Rgb avatar_colour(const Simulation& sim, int avatar);

// A video's overlay line: the scenario's name and the simulated time, and for `avatar` >= 0
// (the followed one) its two styles and mu, e.g.
// "meeting-emotions   t = 6.0 s   avatar 0: sad to happy, mu 0.42" (ASCII: any font has it).
std::string video_caption(const Simulation& sim, int avatar);

// A model-space point (units as given) in the scene's frame: Y up, the same handedness.
Eigen::Vector3d to_display(const Eigen::Vector3d& p, int up_axis);
// A floor point (the model's two non-up axes in heading order, as in scenarios) on the scene's
// floor plane: (scene x, scene z).
Eigen::Vector2d floor_to_scene(const Eigen::Vector2d& floor, int up_axis);

// The mannequin of a skeleton (mannequin_limbs, body/mannequin.h) over its displayed joints,
// from a standing pose of the model (world joints, model units), e.g. an avatar's first.
MannequinBody mannequin_body(const Model& model, const DisplaySkeleton& skeleton, double units_per_m,
                             const Pose& standing);

// Fills positions (avatars x displayed joints, metres, Y up) and colours for CrowdScene.
void fill_figures(const Simulation& sim, const Model& model, const DisplaySkeleton& skeleton,
                  double units_per_m, std::vector<Eigen::Vector3f>& positions, std::vector<Rgb>& colours);
// The ground contact of every avatar: the displayed joint of its stance foot (the propagation's,
// CrowdState::propagation[a].stance; -1 before the first frame or if the foot is not displayed)
// and its body scale.
void fill_contacts(const Simulation& sim, const DisplaySkeleton& skeleton, std::vector<int>& stance,
                   std::vector<float>& scales);

// Sets the scene up for a simulation: skeleton and its mannequin, goals, obstacles, a floor
// covering the start positions and goals.
void setup_scene(CrowdScene& scene, const Simulation& sim, const DisplaySkeleton& skeleton, double units_per_m);

}  // namespace synergy
