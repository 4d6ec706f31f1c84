// The joint-angle signals the method learns from (paper section 2.1).
//
// For every rotating joint the signal is the rotation vector (axis x angle, radians) of its
// deviation from its mean rotation, v(t) = log(q_mean^-1 q(t)): small and continuous where Euler
// angles jump by 360 degrees. The rotation is reconstructed as q(t) = q_mean exp(v(t)).
//
// The pelvis (the root of the moving body) is special: its horizontal path and its heading
// (the slowly varying walking direction, the pelvis yaw averaged over one gait cycle) are kept
// apart, because propagation re-creates them (section 4.1). Its signal is its world orientation
// relative to the heading, so pitch, roll and the yaw swing within a cycle stay in the signals,
// and one more signal holds the pelvis height.
//
// The heading is the direction of travel, turned half a turn where the figure walks backwards
// (travels away from where it faces: the hips' left-to-right line says which way it faces).
// So the pelvis's orientation relative to the heading stays within a quarter turn of straight
// ahead for every gait, and the rotation vectors of all styles stay continuous and comparable;
// `travel_rad` (0 or pi) records the direction of travel relative to the heading.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

#include "mocap/clip.h"
#include "mocap/feet.h"

namespace synergy {

struct Signals {
  int pelvis = -1;                  // joint index of the pelvis
  std::vector<int> joints;          // rotating joints; signals 3k..3k+2 belong to joints[k]
  std::vector<Eigen::Quaterniond> mean_rotations;  // per rotating joint (pelvis: vs heading)
  std::vector<std::string> names;   // "Hips.rx", "Hips.ry", "Hips.rz", ..., "Hips.height"
  Eigen::MatrixXd values;           // frames x signals (3 per rotating joint + pelvis height)
  std::vector<double> heading_rad;  // per frame: smoothed walking direction about the up axis
  std::vector<Eigen::Vector2d> ground;  // per frame: pelvis position on the floor plane
  double travel_rad = 0;            // direction of travel relative to the heading: 0, or pi backwards
  std::array<int, 2> hips{-1, -1};  // hip_joints: where the legs leave the pelvis

  int signal_count() const { return static_cast<int>(values.cols()); }
  int height_signal() const { return signal_count() - 1; }
};

// The pelvis: the first joint (in hierarchy order) whose translation varies over the clip;
// joint 0 when none moves. A static joint above the hips (Bandai's joint_Root) is skipped.
int find_pelvis(const Clip& clip);

// Heading angle of a world direction about the up axis: 0 along the axis after `up`
// (Z for Y-up), increasing toward the next one (X for Y-up), i.e. the angle of a rotation
// about +up that maps the zero direction onto `direction`.
double heading_of(const Eigen::Vector3d& direction, int up_axis);

// Floor-plane coordinates (the two non-up axes, in heading order) of a world point.
Eigen::Vector2d ground_of(const Eigen::Vector3d& p, int up_axis);

// The joints where the legs leave the pelvis, left and right: per foot the first joint on the
// way down from the pelvis that lies away from it in `pose` (CMU's hip joints sit on the root,
// so their children are taken). -1 for a foot that is not below the pelvis.
std::array<int, 2> hip_joints(const Skeleton& skeleton, int pelvis, const Feet& feet,
                              const std::vector<Eigen::Vector3d>& pose_positions);

// Heading (heading_of) of the way a figure faces: the floor direction of (left hip - right
// hip) x up, i.e. a quarter turn right of the line from the right hip to the left.
double facing_heading(const Eigen::Vector3d& left_hip, const Eigen::Vector3d& right_hip, int up_axis);

// Builds the signals. `orientations` and `positions` are the world joint frames of every frame
// (frame * joints + joint), `heading_window` the smoothing window in frames (about one gait
// cycle), `feet` the clip's feet (their hips tell which way the figure faces), and
// `mean_frames` the frames the means are taken over (all frames when empty).
Signals extract_signals(const Clip& clip, const std::vector<Eigen::Vector3d>& positions,
                        const std::vector<Eigen::Quaterniond>& orientations, double heading_window,
                        const Feet& feet, const std::vector<int>& mean_frames = {});

}  // namespace synergy
