#include "render/comparison.h"

#include <algorithm>
#include <cmath>

#include "mocap/analysis.h"
#include "mocap/kinematics.h"
#include "mocap/signals.h"
#include "synthesis/synthesis.h"

namespace synergy {

namespace {
// Seen from the side, three-quarters: the gait's swing and the arms' phase show best.
constexpr double kHeading = -M_PI / 4;
constexpr double kApartM = 1.2;  // between the two figures' roots
}  // namespace

ComparisonFigures::ComparisonFigures(const Model& model, const ClipComparison& comparison)
    : model_(model), comparison_(comparison), skeleton_(display_skeleton(model)) {
  units_per_m_ = 1.0 / guess_metres_per_unit(model.hip_height);
  frames_.skeleton = model.skeleton;
  frames_.up_axis = model.up_axis;
  frames_.frame_time_s = 1.0 / 30;
  frames_.resize(2);
}

void ComparisonFigures::setup(CrowdScene& scene) {
  scene.setSkeleton(skeleton_.parents, 2);
  Pose pose;
  pose_one(1, 0, pose);
  const MannequinBody body = mannequin_body(model_, skeleton_, units_per_m_, pose);
  scene.setBody(body.limbs, body.height_m);
  scene.setFloor({0, 0}, 2.5, 0.5);
  scene.setHomeView({1.6, 1.5, 4.2}, {0, 0.85, 0});
  scene.resetCamera();
}

void ComparisonFigures::pose_one(int which, double phase, Pose& pose) {
  const Eigen::MatrixXd& cycle = which == 0 ? comparison_.cycle.captured : comparison_.fit.cycle;
  const int n = static_cast<int>(cycle.rows());
  // Linear interpolation between the cycle's samples.
  const double at = phase * n;
  const int k0 = static_cast<int>(at) % n, k1 = (k0 + 1) % n;
  const double f = at - std::floor(at);
  const Eigen::VectorXd x = (1 - f) * cycle.row(k0).transpose() + f * cycle.row(k1).transpose();
  // Side by side along the scene's x axis: captured left, model right; back from the display
  // frame to the model's axes.
  const Eigen::Vector3d side = (which == 0 ? -0.5 : 0.5) * kApartM * units_per_m_ * Eigen::Vector3d::UnitX();
  Eigen::Vector3d model_side = side;
  if (model_.up_axis == 2) model_side = Eigen::Vector3d(side.x(), -side.z(), side.y());
  if (model_.up_axis == 0) model_side = Eigen::Vector3d(side.y(), side.x(), -side.z());
  pose_frame(model_, x, ground_of(model_side, model_.up_axis), kHeading, frames_, which);
  forward_kinematics(frames_, which, pose);
}

void ComparisonFigures::pose(double time_s, std::vector<Eigen::Vector3f>& positions, std::vector<Rgb>& colours) {
  const double period = comparison_.cycle.period_s > 0 ? comparison_.cycle.period_s : 1.0;
  const double phase = std::fmod(std::max(0.0, time_s) / period, 1.0);
  positions.clear();
  Pose pose;
  const size_t per = skeleton_.joints.size();
  for (int which = 0; which < 2; ++which) {
    pose_one(which, phase, pose);
    for (int j : skeleton_.joints)
      positions.push_back((to_display(pose.positions[static_cast<size_t>(j)], model_.up_axis) / units_per_m_).cast<float>());
    // The feet may float: the figure's lowest joint on the floor.
    float low = 1e9f;
    for (size_t j = 0; j < per; ++j) low = std::min(low, positions[static_cast<size_t>(which) * per + j].y());
    for (size_t j = 0; j < per; ++j) positions[static_cast<size_t>(which) * per + j].y() -= low;
  }
  colours = {Rgb{90, 90, 90}, style_colour(comparison_.cycle.style)};
}

}  // namespace synergy
