// A mannequin's body as geometry: its limbs proportioned from a skeleton's rest pose, and one
// tapered capsule per limb (a cylinder whose radius runs from radius_a at one end to radius_b at
// the other, closed by a hemisphere of each end's radius), written as vertices and normals into
// caller-owned arrays. Pure geometry: CrowdScene puts the vertices of all figures into one
// vtkPolyData, the glTF export skins them to the joints; tests check the shapes directly.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace synergy {

using Rgb = std::array<std::uint8_t, 3>;  // sRGB

// The colour of a style by its name (happy warm, sad blue, angry red, ...; others from a hash).
Rgb style_colour(const std::string& name);
// Two styles' colours mixed by the emotion mu (0: a, 1: b; clamped).
Rgb mix_colour(const Rgb& a, const Rgb& b, double mu);

// One limb of a figure, between two of its displayed joints `a` and `b` (metres; the radii are
// scaled by the avatar's body scale). A bone's limb runs from joint a to joint b. A limb beyond
// a leaf (the head above the neck, a hand past the wrist) runs along the bone a->b past b, from
// beyond_from_m to beyond_to_m (used when beyond_to_m > beyond_from_m).
struct Limb {
  int a = 0, b = 0;
  float radius_a = 0.05f, radius_b = 0.05f;
  float beyond_from_m = 0, beyond_to_m = 0;
  bool beyond() const { return beyond_to_m > beyond_from_m; }
};

// The capsule's axis ends for `limb` of a figure whose joints are `joints`; false when they
// coincide (a zero-length bone: the capsule is a sphere of radius_a at the first end).
bool limb_axis(const Limb& limb, const Eigen::Vector3f* joints, Eigen::Vector3f& from,
               Eigen::Vector3f& to);

// The mannequin of a skeleton (limbs over its joint indices, metres at body scale 1),
// proportioned from a rest pose: the trunk from the pelvis up to the joint where the arms and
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
// `rest`: the joints in a standing (or T-) pose, metres, Y up, the pelvis first; `parents`:
// each joint's parent (-1 for the pelvis, parents before children); the feet: joint indices
// (-1: none); `hip_m`: the hip height (0: unknown, the mannequin's own).
MannequinBody mannequin_limbs(const std::vector<Eigen::Vector3f>& rest, const std::vector<int>& parents,
                              int left_foot, int right_foot, double hip_m);

class CapsuleMesh {
 public:
  // `sides` around the axis, `cap_rings` rings in each hemisphere between equator and pole.
  explicit CapsuleMesh(int sides = 8, int cap_rings = 2);

  int vertices() const { return 2 + sides_ * rings(); }
  // Triangles of one capsule: vertex indices within it, three per triangle, wound outward.
  const std::vector<int>& triangles() const { return triangles_; }

  // Writes the vertices() positions and outward unit normals (3 floats each) of the capsule of
  // `limb`, radii times `scale`.
  void write(const Limb& limb, const Eigen::Vector3f* joints, float scale, float* xyz,
             float* normals) const;

 private:
  int rings() const { return 2 * cap_rings_ + 2; }
  int sides_, cap_rings_;
  std::vector<float> cos_, sin_;            // around the axis
  std::vector<float> ring_cos_, ring_sin_;  // profile angle of each ring (-90 .. 90 degrees)
  std::vector<int> ring_end_;               // 0: centred on the first end, 1: on the second
  std::vector<int> triangles_;
};

}  // namespace synergy
