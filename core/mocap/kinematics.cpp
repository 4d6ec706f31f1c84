#include "mocap/kinematics.h"

#include "mocap/rotation.h"

namespace synergy {

void forward_kinematics(const Clip& clip, int frame, Pose& out) {
  const int n = clip.joint_count();
  out.positions.resize(static_cast<size_t>(n));
  out.orientations.resize(static_cast<size_t>(n));
  if (n == 0) return;
  const Joint* joints = clip.skeleton.joints.data();
  const Eigen::Vector3d* t = &clip.translation(frame, 0);
  const Eigen::Quaterniond* r = &clip.rotation(frame, 0);
  Eigen::Vector3d* P = out.positions.data();
  Eigen::Quaterniond* Q = out.orientations.data();
  for (int j = 0; j < n; ++j) {
    const int p = joints[j].parent;
    if (p < 0) {
      P[j] = t[j];
      Q[j] = r[j];
    } else {
      P[j] = P[p] + rotate(Q[p], t[j]);
      Q[j] = Q[p] * r[j];
    }
  }
}

std::vector<Eigen::Vector3d> joint_positions(const Clip& clip) {
  std::vector<Eigen::Vector3d> all(static_cast<size_t>(clip.frame_count()) * clip.joint_count());
  Pose pose;
  for (int f = 0; f < clip.frame_count(); ++f) {
    forward_kinematics(clip, f, pose);
    std::copy(pose.positions.begin(), pose.positions.end(),
              all.begin() + static_cast<std::ptrdiff_t>(f) * clip.joint_count());
  }
  return all;
}

Eigen::Vector3d end_site_position(const Clip& clip, const Pose& pose, int joint) {
  const auto& site = clip.skeleton.joints[static_cast<size_t>(joint)].end_site;
  if (!site) return pose.positions[joint];
  return pose.positions[joint] + pose.orientations[joint] * (*site);
}

}  // namespace synergy
