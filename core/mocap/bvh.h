// Biovision Hierarchy (BVH) reading and writing.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mocap/clip.h"

namespace synergy {

// Limits that keep a hostile file from exhausting memory or the stack.
struct BvhLimits {
  int max_joints = 4096;
  int max_depth = 256;
  long long max_frames = 10'000'000;
};

// Parses BVH text. `file` names the source in error messages.
// Accepts any rotation-channel order per joint, position channels on any joint (they replace
// that joint's OFFSET for the frame), End Sites, tabs/spaces/CRLF. Checks that `Frames:` matches
// the data rows and that every row holds one value per channel.
// Throws MocapError("file:line: reason") on any malformed input.
Clip parse_bvh(std::string_view text, const std::string& file, const BvhLimits& limits = {});

// Reads a BVH file from disk (see parse_bvh). Messages name the file as given.
Clip read_bvh(const std::string& path, const BvhLimits& limits = {});

// The standard form of BVH that every reader reads the same (docs/export.md): position
// channels on the root only (its OFFSET 0 0 0, so readers that add the OFFSET to the position
// channels and readers that replace it agree), three rotation channels (Zrotation Xrotation
// Yrotation) on every other joint, OFFSETs that are the bones, End Sites with real offsets, and
// a T-pose rest pose: the figure upright, facing +Z with its left along +X, legs straight down,
// arms straight out sideways, the spine straight up; feet, toes, the bones from the root to
// the hips (CMU's "_dum" joints) and from the chest as in the standing pose. Every frame's world joint positions are those of the clip
// (times `scale`, turned by `world`): only the rest pose and the rotations' expression change.
struct StandardBvhOptions {
  double scale = 1;  // output length units per clip unit (0.01: centimetres to metres)
  // Rotation from the clip's axes to the file's, which must take the clip's up axis to Y;
  // default: the shortest rotation that does.
  std::optional<Eigen::Quaterniond> world;
  // Local rotation of every joint in a standing pose the T-pose is straightened from (a model's
  // reference rotations); empty: the clip's first frame.
  std::vector<Eigen::Quaterniond> standing;
  std::string units;  // for Clip::units ("m", "cm")
};

// A first joint with one child and no End Site (Bandai's static joint_Root) is left out: its
// child, the pelvis, becomes the root with the world motion of both. The End Site of a leaf
// joint without one (or with a zero one) continues its bone with a length from the figure's
// height (H = hip height / 0.53; hand 0.108 H, toe 0.04 H, head to the crown; Winter,
// Biomechanics and Motor Control of Human Movement, fig. 4.1), other leaves half their bone.
// Throws std::invalid_argument when `standing` has the wrong size, the clip has no joints or no
// frames, or a kept joint other than the root moves away from its OFFSET (by more than 1e-4 of
// it: its bone would change length).
Clip standard_bvh_clip(const Clip& clip, const StandardBvhOptions& options = {});

// Serialises a clip as BVH with each joint's channels. Rotations are decomposed into the
// joint's rotation-channel order, continuous from frame to frame.
std::string format_bvh(const Clip& clip);

// format_bvh + atomic write. Throws std::runtime_error on I/O failure (old file kept).
void write_bvh(const Clip& clip, const std::string& path);

}  // namespace synergy
