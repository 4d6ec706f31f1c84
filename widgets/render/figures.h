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
#include "render/mannequin.h"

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

// The mannequin of a skeleton (limbs over displayed joint indices, metres at body scale 1),
// proportioned from the rest pose: the trunk from the pelvis up to the joint where the arms and
// the neck branch off, the neck chain (the branch that stays nearest the spine's vertical) ending
// in the head, the arms ending in hands, the legs (the pelvis's branches that stay below it). A
// limb's radius follows its bone's length (thigh 0.19, shin 0.13, upper arm and forearm 0.2 of
// it, tapering to 0.72-0.8 at the far end); the trunk, neck, head, hands, feet and the pelvis
// (a limb across the hip joints) are sized by the hip height (the mannequin's 0.9 m scales them).
// A skeleton of another shape (no branching above the pelvis) gets every bone at 0.15 of its
// length.
struct MannequinBody {
  std::vector<Limb> limbs;
  double height_m = 1.7;  // standing height at body scale 1 (for the level of detail)
};
// `standing`: a pose of the model (world joints, model units), e.g. an avatar's first.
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
