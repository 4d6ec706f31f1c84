// glTF 2.0 export (docs/export.md): walks as skinned mannequins in one file, binary (.glb) or
// JSON with the buffer embedded (.gltf), written with Debian's TinyGLTF.
//
// Each figure is its own node tree under a node named after it (NAME): the skeleton's joints
// (and a node per End Site, so every bone has a tail) as a glTF skin whose bind pose is the
// T-pose rest pose of the standard BVH (standard_bvh_clip: metres, Y up, facing +Z with its left
// along +X, as glTF's own convention), standing on the floor where the walk starts. Its mannequin (core/body), a mesh of tapered capsules each
// skinned rigidly to the joint whose bone it covers, in its own colour, is the node "NAME body"
// at the scene's root (where the specification wants a skinned mesh). One animation, "walk",
// holds a rotation channel per joint and the root's translation, a key per frame.
#pragma once

#include <string>
#include <vector>

#include "body/mannequin.h"
#include "mocap/clip.h"

namespace synergy {

struct GltfFigure {
  std::string name;          // the figure's node ("avatar_0", or the style)
  Clip clip;                 // standard form (standard_bvh_clip) in metres
  std::vector<Limb> limbs;   // its mannequin, over the clip's joints
  Rgb colour{128, 128, 128}; // sRGB
};

// The mannequin of a standard-form clip (metres, Y up) from its T-pose: mannequin_limbs with
// the joints named `left_foot`, `right_foot` (absent: none) and hip height `hip_m`.
std::vector<Limb> gltf_limbs(const Clip& clip, const std::string& left_foot, const std::string& right_foot,
                             double hip_m);

// The figures as glTF 2.0: `binary` GLB, else JSON text with the buffer as a data URI. All
// figures must share the frame time and frame count (one animation). Throws
// std::invalid_argument if they do not, if there are none, or a clip has no frames or is not in
// the standard form (a non-root joint with position channels).
// `copyright`: the asset's copyright line (the model's data_attribution; empty: none).
std::string format_gltf(const std::vector<GltfFigure>& figures, bool binary, const std::string& copyright = {});

// format_gltf + atomic write: GLB when `path` ends in .glb, else JSON. Throws
// std::runtime_error naming the file on I/O failure (an old file is kept).
void write_gltf(const std::vector<GltfFigure>& figures, const std::string& path, const std::string& copyright = {});

// True for a path ending in .glb or .gltf (any case).
bool is_gltf_path(const std::string& path);

}  // namespace synergy
