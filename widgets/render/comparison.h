// A capture beside the model's synergies (the studio's Data tab preview and synergy render
// --compare): the clip's averaged gait cycle on the left in grey, the model's sources and delays
// fitted to it on the right in the style's colour, the same mannequin body, 1.2 m apart along the
// scene's x, walking in place, looping at the captured period, seen three-quarters from the side.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "mocap/clip.h"
#include "model/model.h"
#include "render/crowd_scene.h"
#include "render/figures.h"
#include "synthesis/evaluate.h"

namespace synergy {

class ComparisonFigures {
 public:
  ComparisonFigures(const Model& model, const ClipComparison& comparison);

  // Sets `scene` up for the two figures: skeleton, the body (the fit's figure standing at the
  // cycle's start), a floor under them and the camera's home view (reset to it).
  void setup(CrowdScene& scene);
  // Both figures `time_s` into the loop: positions (2 x displayed joints, metres, Y up, each
  // figure's lowest joint on the floor) and their colours, for CrowdScene::setFigures.
  void pose(double time_s, std::vector<Eigen::Vector3f>& positions, std::vector<Rgb>& colours);

  const ClipComparison& comparison() const { return comparison_; }

 private:
  // Joint positions (model units) of figure `which` (0 the capture, 1 the fit) at `phase` of its
  // cycle, on its side of the scene.
  void pose_one(int which, double phase, Pose& pose);

  const Model& model_;
  ClipComparison comparison_;
  DisplaySkeleton skeleton_;
  double units_per_m_ = 100;
  Clip frames_;  // workspace: one frame per figure
};

}  // namespace synergy
