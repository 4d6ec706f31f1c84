// Posing several avatars at once: pose_frame and forward_kinematics for a group of avatars,
// one vector instruction doing the same operation for up to kPoseLanes of them.
//
// The results are those of the two functions called avatar by avatar, to the bit: each lane
// does the same operations in the same order (Eigen's quaternion product, quat_exp's series,
// rotate), and none is fused into a multiply-add (the file is built with -ffp-contract=off).
// So a crowd posed in groups walks exactly as a figure posed alone (tests/core/synthesis/
// test_pose_batch.cpp compares them).
#pragma once

#include <Eigen/Core>
#include <span>

#include "mocap/clip.h"
#include "mocap/kinematics.h"
#include "model/model.h"

namespace synergy {

// Avatars per vector instruction (four doubles: AVX2 where the processor has it, two SSE2
// halves where not).
inline constexpr int kPoseLanes = 4;

// One avatar's frame: its joint signals (eq. 7, at least 3 per model joint + the height), where
// it stands, the clip frame to write and the pose that receives its world pose.
struct PoseRequest {
  const Eigen::VectorXd* signals = nullptr;
  Eigen::Vector2d ground{0, 0};
  double heading_rad = 0;
  int frame = 0;
  Pose* pose = nullptr;
};

// For every request r: pose_frame(model, *r.signals, r.ground, r.heading_rad, clip, r.frame)
// and then forward_kinematics(clip, r.frame, *r.pose). The requests' frames must differ. Throws
// std::invalid_argument as pose_frame does (before writing anything).
void pose_frames(const Model& model, std::span<const PoseRequest> requests, Clip& clip);

}  // namespace synergy
