#include "body/mannequin.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>

namespace synergy {

Rgb style_colour(const std::string& name) {
  struct Entry { const char* name; Rgb rgb; };
  static const Entry kTable[] = {
      {"happy", {250, 170, 20}},  {"sad", {40, 90, 200}},      {"angry", {210, 30, 30}},
      {"neutral", {40, 150, 150}}, {"normal", {40, 150, 150}}, {"proud", {150, 60, 170}},
      {"tired", {90, 130, 110}},  {"old", {140, 110, 80}},      {"not-confident", {80, 160, 200}},
      {"active", {230, 100, 30}}, {"childish", {240, 120, 170}}, {"feminine", {220, 80, 140}},
      {"masculinity", {60, 60, 140}}, {"musical", {40, 170, 120}}, {"giant", {110, 80, 40}},
      {"chimpira", {170, 40, 80}}, {"turn-left", {100, 100, 100}}, {"turn-right", {100, 100, 100}}};
  for (const Entry& e : kTable)
    if (name == e.name) return e.rgb;
  const std::size_t h = std::hash<std::string>{}(name);
  return {static_cast<std::uint8_t>(60 + h % 160), static_cast<std::uint8_t>(60 + (h / 160) % 160),
          static_cast<std::uint8_t>(60 + (h / 25600) % 160)};
}

Rgb mix_colour(const Rgb& a, const Rgb& b, double mu) {
  mu = std::isfinite(mu) ? std::clamp(mu, 0.0, 1.0) : 0.0;
  Rgb out;
  for (size_t k = 0; k < 3; ++k) out[k] = static_cast<std::uint8_t>(std::lround((1 - mu) * a[k] + mu * b[k]));
  return out;
}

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

namespace {

// The mannequin's proportions are those of a 0.9 m hip height; `k` scales them to the model's.
constexpr double kMannequinHipM = 0.9;

struct BodyBuilder {
  const std::vector<Eigen::Vector3f>& rest;  // displayed joints in a standing pose, metres, Y up
  std::vector<std::vector<int>> children;
  float k;
  MannequinBody body;

  float length(int a, int b) const { return (rest[static_cast<size_t>(b)] - rest[static_cast<size_t>(a)]).norm(); }
  void add(int a, int b, float ra, float rb) { body.limbs.push_back({a, b, ra, rb, 0, 0}); }
  // Highest point of the subtree at j.
  float top(int j) const {
    float y = rest[static_cast<size_t>(j)].y();
    for (int c : children[static_cast<size_t>(j)]) y = std::max(y, top(c));
    return y;
  }
  bool holds(int j, int joint) const {
    if (j == joint) return true;
    for (int c : children[static_cast<size_t>(j)])
      if (holds(c, joint)) return true;
    return false;
  }
  // Every bone below parent->j, each sized by `size(parent, j, depth)` (depth 0 for the bone into j).
  template <class Size>
  void chain(int parent, int j, int depth, const Size& size) {
    size(parent, j, depth);
    for (int c : children[static_cast<size_t>(j)]) chain(j, c, depth + 1, size);
  }
  // `pelvis_limb`: a limb across the hips will hold the hip joints' offsets.
  void leg(int pelvis, int hip, bool pelvis_limb) {
    int long_bones = 0;
    chain(pelvis, hip, 0, [&](int a, int b, int) {
      const float l = length(a, b);
      if (l < 0.15f * k) {  // the hip joint's offset (inside the pelvis's limb), the foot and toes
        if (long_bones > 0) add(a, b, 0.042f * k, 0.018f * k);
        else if (!pelvis_limb) add(a, b, 0.09f * k, 0.09f * k);
        return;
      }
      const float ratio = long_bones++ == 0 ? 0.19f : 0.13f;  // thigh, then shin
      const float ra = ratio * l;
      add(a, b, ra, (long_bones == 1 ? 0.72f : 0.75f) * ra);
    });
  }
  void arm(int chest, int shoulder) {
    int long_bones = 0;
    chain(chest, shoulder, 0, [&](int a, int b, int depth) {
      const float l = length(a, b);
      if (depth == 0) add(a, b, 0.06f * k, 0.05f * k);  // across the shoulder
      else if (l < 0.12f * k) add(a, b, 0.05f * k, 0.05f * k);
      else {
        const float ra = std::clamp((long_bones++ == 0 ? 0.2f : 0.16f) * l, 0.025f * k, 0.06f * k);
        add(a, b, ra, 0.78f * ra);
      }
      // A hand past a long bone's leaf (the wrist); short leaf bones (fingers) are their own.
      if (children[static_cast<size_t>(b)].empty() && l >= 0.12f * k) body.limbs.push_back({a, b, 0.04f * k, 0.033f * k, 0.025f * k, 0.085f * k});
    });
  }
  void neck(int chest, int first) {
    chain(chest, first, 0, [&](int a, int b, int depth) {
      if (depth == 0) add(a, b, 0.125f * k, 0.06f * k);  // the upper chest narrowing to the neck
      else add(a, b, 0.05f * k, 0.05f * k);
      if (children[static_cast<size_t>(b)].empty())  // the head, above the neck's last joint
        body.limbs.push_back({a, b, 0.095f * k, 0.095f * k, 0.05f * k, 0.1f * k});
    });
  }
};

}  // namespace

MannequinBody mannequin_limbs(const std::vector<Eigen::Vector3f>& rest, const std::vector<int>& parents,
                              int left_foot, int right_foot, double hip_m) {
  const size_t n = std::min(rest.size(), parents.size());
  BodyBuilder b{rest, std::vector<std::vector<int>>(n), static_cast<float>(hip_m > 0 ? hip_m / kMannequinHipM : 1), {}};
  b.body.height_m = hip_m > 0 ? 1.9 * hip_m : 1.7;
  for (size_t j = 1; j < n; ++j) b.children[static_cast<size_t>(parents[j])].push_back(static_cast<int>(j));
  if (n == 0) return b.body;

  const int feet[2] = {left_foot, right_foot};
  std::vector<int> legs;
  int spine = -1;
  for (int c : b.children[0]) {
    if ((feet[0] >= 0 && b.holds(c, feet[0])) || (feet[1] >= 0 && b.holds(c, feet[1]))) legs.push_back(c);
    else if (spine < 0 || b.top(c) > b.top(spine)) spine = c;
  }
  // The trunk: from the pelvis up its single-child chain to the joint the arms and neck leave.
  int chest = -1;
  if (spine >= 0 && b.top(spine) > rest[0].y() + 0.15f * b.k) {
    int a = 0, j = spine;
    while (true) {
      b.add(a, j, 0.115f * b.k, 0.125f * b.k);
      if (b.children[static_cast<size_t>(j)].size() != 1) break;
      a = j;
      j = b.children[static_cast<size_t>(j)][0];
    }
    if (b.children[static_cast<size_t>(j)].size() >= 2) chest = j;
  }
  if (chest < 0 || legs.empty()) {  // not a humanoid this can read: a capsule per bone
    b.body.limbs.clear();
    for (size_t j = 1; j < n; ++j) {
      const float r = std::clamp(0.15f * b.length(parents[j], static_cast<int>(j)), 0.02f * b.k, 0.1f * b.k);
      b.add(parents[j], static_cast<int>(j), r, r);
    }
    return b.body;
  }
  int head = -1;  // the branch reaching highest: the neck and head
  for (int c : b.children[static_cast<size_t>(chest)])
    if (head < 0 || b.top(c) > b.top(head)) head = c;
  b.neck(chest, head);
  for (int c : b.children[static_cast<size_t>(chest)])
    if (c != head) b.arm(chest, c);
  for (int hip : legs) b.leg(0, hip, legs.size() >= 2);
  if (legs.size() >= 2) b.add(legs[0], legs[1], 0.1f * b.k, 0.1f * b.k);  // the pelvis across the hips
  return b.body;
}


}  // namespace synergy
