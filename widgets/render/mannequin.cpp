#include "render/mannequin.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace synergy {

bool limb_axis(const Limb& limb, const Eigen::Vector3f* joints, Eigen::Vector3f& from,
               Eigen::Vector3f& to) {
  const Eigen::Vector3f& pa = joints[limb.a];
  const Eigen::Vector3f& pb = joints[limb.b];
  if (!limb.beyond()) {
    from = pa;
    to = pb;
    return (pb - pa).squaredNorm() > 0;
  }
  const Eigen::Vector3f bone = pb - pa;
  const float length = bone.norm();
  if (!(length > 0)) {
    from = to = pb;
    return false;
  }
  const Eigen::Vector3f d = bone / length;
  from = pb + d * limb.beyond_from_m;
  to = pb + d * limb.beyond_to_m;
  return true;
}

CapsuleMesh::CapsuleMesh(int sides, int cap_rings)
    : sides_(std::max(3, sides)), cap_rings_(std::max(0, cap_rings)) {
  for (int s = 0; s < sides_; ++s) {
    const double t = 2 * M_PI * s / sides_;
    cos_.push_back(static_cast<float>(std::cos(t)));
    sin_.push_back(static_cast<float>(std::sin(t)));
  }
  // Rings from the first pole to the second: the first hemisphere, both equators, the second.
  auto ring = [this](double deg, int end) {
    ring_cos_.push_back(static_cast<float>(std::cos(deg * M_PI / 180)));
    ring_sin_.push_back(static_cast<float>(std::sin(deg * M_PI / 180)));
    ring_end_.push_back(end);
  };
  for (int k = 1; k <= cap_rings_; ++k) ring(-90.0 + 90.0 * k / (cap_rings_ + 1), 0);
  ring(0, 0);
  ring(0, 1);
  for (int k = 1; k <= cap_rings_; ++k) ring(90.0 * k / (cap_rings_ + 1), 1);

  // Wound counter-clockwise seen from outside (the frame e1, e2, axis is right-handed).
  const int last = vertices() - 1;
  auto v = [this](int r, int s) { return 1 + r * sides_ + (s % sides_); };
  for (int s = 0; s < sides_; ++s) triangles_.insert(triangles_.end(), {0, v(0, s + 1), v(0, s)});
  for (int r = 0; r + 1 < rings(); ++r)
    for (int s = 0; s < sides_; ++s) {
      triangles_.insert(triangles_.end(), {v(r, s), v(r, s + 1), v(r + 1, s + 1)});
      triangles_.insert(triangles_.end(), {v(r, s), v(r + 1, s + 1), v(r + 1, s)});
    }
  for (int s = 0; s < sides_; ++s)
    triangles_.insert(triangles_.end(), {last, v(rings() - 1, s), v(rings() - 1, s + 1)});
}

void CapsuleMesh::write(const Limb& limb, const Eigen::Vector3f* joints, float scale, float* xyz,
                        float* normals) const {
  Eigen::Vector3f ends[2];
  Eigen::Vector3f d(0, 1, 0);
  if (limb_axis(limb, joints, ends[0], ends[1])) d = (ends[1] - ends[0]).normalized();
  const float radius[2] = {limb.radius_a * scale, limb.radius_b * scale};
  const Eigen::Vector3f ref =
      std::abs(d.y()) < 0.9f ? Eigen::Vector3f(0, 1, 0) : Eigen::Vector3f(1, 0, 0);
  const Eigen::Vector3f e1 = ref.cross(d).normalized();
  const Eigen::Vector3f e2 = d.cross(e1);
  auto put = [&](int index, const Eigen::Vector3f& centre, float r, const Eigen::Vector3f& n) {
    const Eigen::Vector3f p = centre + r * n;
    xyz[3 * index + 0] = p.x();
    xyz[3 * index + 1] = p.y();
    xyz[3 * index + 2] = p.z();
    normals[3 * index + 0] = n.x();
    normals[3 * index + 1] = n.y();
    normals[3 * index + 2] = n.z();
  };
  put(0, ends[0], radius[0], -d);
  for (int r = 0; r < rings(); ++r) {
    const int end = ring_end_[static_cast<size_t>(r)];
    const float c = ring_cos_[static_cast<size_t>(r)], s = ring_sin_[static_cast<size_t>(r)];
    for (int k = 0; k < sides_; ++k) {
      const Eigen::Vector3f n =
          c * (cos_[static_cast<size_t>(k)] * e1 + sin_[static_cast<size_t>(k)] * e2) + s * d;
      put(1 + r * sides_ + k, ends[end], radius[end], n);
    }
  }
  put(vertices() - 1, ends[1], radius[1], d);
}

}  // namespace synergy
