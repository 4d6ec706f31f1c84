#include "synthesis/propagation.h"

#include <cmath>
#include <numbers>
#include <vector>

#include "mocap/rotation.h"
#include "mocap/signals.h"
#include "synthesis/synthesis.h"

namespace synergy {

namespace {

// The local direction whose heading is a foot's yaw: to its first child (or its End Site).
Eigen::Vector3d foot_direction(const Model& m, int foot) {
  Eigen::Vector3d local = Eigen::Vector3d::UnitZ();
  for (size_t j = 0; j < m.skeleton.joints.size(); ++j)
    if (m.skeleton.joints[j].parent == foot) {
      local = m.skeleton.joints[j].offset;
      break;
    }
  if (local.squaredNorm() < 1e-18 && m.skeleton.joints[static_cast<size_t>(foot)].end_site)
    local = *m.skeleton.joints[static_cast<size_t>(foot)].end_site;
  return local;
}

double foot_yaw(const Model& m, const Pose& pose, int foot) {
  return heading_of(pose.orientations[foot] * foot_direction(m, foot), m.up_axis);
}

double wrap(double a) { return std::remainder(a, 2 * std::numbers::pi); }

// Marks the pelvis and the joints below it (parents precede children: one pass).
void mark_below(const Skeleton& s, int pelvis, char* below) {
  for (size_t j = 0; j < s.joints.size(); ++j) {
    const int p = s.joints[j].parent;
    below[j] = static_cast<int>(j) == pelvis || (p >= 0 && below[static_cast<size_t>(p)]);
  }
}

}  // namespace

void propagate_frame(const Model& m, const Eigen::VectorXd& x, PropagationState& s, Clip& clip,
                     int frame, Pose& pose) {
  const int up = m.up_axis, a0 = (up + 1) % 3, a1 = (up + 2) % 3;
  const int n = clip.joint_count();
  // Pose once at the current floor position and heading. The corrections below move only the
  // pelvis (its floor position, heading and height); they are applied to the pose as the rigid
  // motion they are, instead of posing and running the kinematics again (same result to
  // rounding). The joints above the pelvis are at rest (pose_frame), so its parent's frame has
  // no rotation.
  pose_frame(m, x, s.ground, s.heading_rad, clip, frame);
  forward_kinematics(clip, frame, pose);
  const int stance = pose.positions[m.feet.left](up) <= pose.positions[m.feet.right](up) ? m.feet.left
                                                                                      : m.feet.right;
  const Skeleton& sk = m.skeleton;
  constexpr int kStack = 256;
  char stack_mask[kStack];
  std::vector<char> heap_mask;
  char* below = stack_mask;
  if (n > kStack) {
    heap_mask.resize(static_cast<size_t>(n));
    below = heap_mask.data();
  }
  mark_below(sk, m.pelvis, below);
  if (stance == s.stance) {
    // Undo the stance foot's slide and turn: rotate about the vertical through the foot's
    // anchor and translate, applied to the pelvis's floor position and heading.
    const double dyaw = wrap(s.anchor_yaw - foot_yaw(m, pose, stance));
    const Eigen::Vector2d foot = ground_of(pose.positions[stance], up);
    const Eigen::Vector2d pelvis = s.ground;
    // Rotation by dyaw in floor coordinates (heading order: first axis toward the second).
    const double c = std::cos(dyaw), sn = std::sin(dyaw);
    auto rot = [&](const Eigen::Vector2d& v) { return Eigen::Vector2d(c * v.x() - sn * v.y(), sn * v.x() + c * v.y()); };
    s.ground = s.anchor + rot(pelvis - foot);
    s.heading_rad += dyaw;
    // The pelvis's local transform as pose_frame writes it for the new ground and heading...
    Eigen::Quaterniond& qp = clip.rotation(frame, m.pelvis);
    Eigen::Vector3d& tp = clip.translation(frame, m.pelvis);
    const Eigen::Quaterniond turn = rotation_about(up, dyaw);
    const Eigen::Vector3d pelvis_world = pose.positions[m.pelvis];
    Eigen::Vector3d moved = pelvis_world;
    moved(a0) += s.ground.x() - tp(a0);
    moved(a1) += s.ground.y() - tp(a1);
    qp = turn * qp;
    tp(a0) = s.ground.x();
    tp(a1) = s.ground.y();
    // ...and the same motion of the world pose: about the vertical through the pelvis, then
    // to its new floor position.
    for (int j = 0; j < n; ++j) {
      if (!below[j]) continue;
      Eigen::Vector3d& p = pose.positions[j];
      const double d0 = p(a0) - pelvis_world(a0), d1 = p(a1) - pelvis_world(a1);
      p(a0) = moved(a0) + c * d0 - sn * d1;
      p(a1) = moved(a1) + sn * d0 + c * d1;
      pose.orientations[j] = turn * pose.orientations[j];
    }
  } else {
    s.stance = stance;
    s.anchor = ground_of(pose.positions[stance], up);
    s.anchor_yaw = foot_yaw(m, pose, stance);
  }
  // Lowest point (joints and End Sites) on the floor (height 0).
  double low = 1e300;
  for (int j = 0; j < n; ++j) {
    low = std::min(low, pose.positions[j](up));
    if (const auto& site = sk.joints[static_cast<size_t>(j)].end_site)
      low = std::min(low, (pose.positions[j] + pose.orientations[j] * (*site))(up));
  }
  clip.translation(frame, m.pelvis)(up) -= low;
  for (int j = 0; j < n; ++j)
    if (below[j]) pose.positions[j](up) -= low;
}

}  // namespace synergy
