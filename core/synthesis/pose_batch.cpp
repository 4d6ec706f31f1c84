#include "synthesis/pose_batch.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <numbers>
#include <stdexcept>

#include "mocap/rotation.h"
#include "synthesis/synthesis.h"

namespace synergy {

namespace {

// One double per avatar of the group (GCC's vector extension: a ymm register in the AVX2 build,
// two xmm halves in the baseline one). Lanes beyond the group's size repeat its last avatar and
// are not stored.
typedef double Lanes __attribute__((vector_size(sizeof(double) * kPoseLanes)));

struct Quat4 {
  Lanes x, y, z, w;
};
struct Vec4 {
  Lanes x, y, z;
};

// Skeletons with more joints are posed one avatar at a time (the scratch lives on the stack).
constexpr int kMaxJoints = 64;

[[gnu::always_inline]] inline Lanes broadcast(double v) {
  return Lanes{} + v;
}

[[gnu::always_inline]] inline Quat4 broadcast(const Eigen::Quaterniond& q) {
  return {broadcast(q.x()), broadcast(q.y()), broadcast(q.z()), broadcast(q.w())};
}

// a * b grouped as Eigen's SSE2 quaternion product groups it (Eigen/src/Geometry/arch/
// Geometry_SIMD.h, what Eigen::Quaterniond's operator* runs on x86-64).
[[gnu::always_inline]] inline Quat4 multiply(const Quat4& a, const Quat4& b) {
  return {(a.w * b.x + a.y * b.z) - (a.z * b.y - a.x * b.w),
          (a.w * b.y + a.y * b.w) + (a.z * b.x - a.x * b.z),
          (a.w * b.z - a.y * b.x) + (a.z * b.w + a.x * b.y),
          (a.w * b.w - a.y * b.y) - (a.z * b.z + a.x * b.x)};
}

// q * v as synergy::rotate (mocap/rotation.h) computes it.
[[gnu::always_inline]] inline Vec4 rotate(const Quat4& q, const Vec4& v) {
  Lanes u0 = q.y * v.z - q.z * v.y, u1 = q.z * v.x - q.x * v.z, u2 = q.x * v.y - q.y * v.x;
  u0 += u0;
  u1 += u1;
  u2 += u2;
  return {v.x + q.w * u0 + (q.y * u2 - q.z * u1), v.y + q.w * u1 + (q.z * u0 - q.x * u2),
          v.z + q.w * u2 + (q.x * u1 - q.y * u0)};
}

// quat_exp (mocap/rotation.cpp) lane by lane: its series where the angle is at most pi, and
// quat_exp itself for a lane beyond (or NaN).
[[gnu::always_inline]] inline Quat4 quat_exp_lanes(const Vec4& v) {
  const Lanes t2 = (v.x * v.x + v.y * v.y) + v.z * v.z;  // Eigen's squaredNorm
  const Lanes x2 = 0.25 * t2, x4 = x2 * x2, x8 = x4 * x4;
  auto series = [&](int s) {
    auto k = [s](int n) { return kQuatExpSeries[static_cast<size_t>(n)][static_cast<size_t>(s)]; };
    const Lanes p0 = k(0) + k(1) * x2, p1 = k(2) + k(3) * x2, p2 = k(4) + k(5) * x2;
    const Lanes p3 = k(6) + k(7) * x2, p4 = k(8) + k(9) * x2, p5 = k(10) + k(11) * x2;
    return (p0 + p1 * x4) + x8 * ((p2 + p3 * x4) + x8 * (p4 + p5 * x4));
  };
  const Lanes c = series(0), h = 0.5 * series(1);
  Quat4 q{h * v.x, h * v.y, h * v.z, c};
  for (int l = 0; l < kPoseLanes; ++l)
    if (!(t2[l] <= std::numbers::pi * std::numbers::pi)) {
      const Eigen::Quaterniond e = quat_exp(Eigen::Vector3d(v.x[l], v.y[l], v.z[l]));
      q.x[l] = e.x();
      q.y[l] = e.y();
      q.z[l] = e.z();
      q.w[l] = e.w();
    }
  return q;
}

// One group of at most kPoseLanes requests. `local` (the joints' rotations relative to their
// parents), `world` and `at` are scratch of the skeleton's joint count.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && \
    !defined(__SANITIZE_ADDRESS__)
__attribute__((target_clones("arch=x86-64-v3", "default")))
#endif
void pose_group(const Model& m, const PoseRequest* req, int count, Clip& clip, Quat4* local, Quat4* world,
                Vec4* at) {
  const int n = clip.joint_count(), up = m.up_axis, a0 = (up + 1) % 3, a1 = (up + 2) % 3;
  const Joint* joints = m.skeleton.joints.data();
  auto lane = [&](int l) -> const PoseRequest& { return req[std::min(l, count - 1)]; };
  // The pelvis: its turn to the heading and its translation (pose_frame's).
  Quat4 turn;
  Vec4 root;
  for (int l = 0; l < kPoseLanes; ++l) {
    const PoseRequest& r = lane(l);
    const Eigen::Quaterniond t = rotation_about(up, r.heading_rad);
    turn.x[l] = t.x();
    turn.y[l] = t.y();
    turn.z[l] = t.z();
    turn.w[l] = t.w();
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    p(a0) = r.ground.x();
    p(a1) = r.ground.y();
    p(up) = (*r.signals)(r.signals->size() - 1) * m.hip_height;
    root.x[l] = p.x();
    root.y[l] = p.y();
    root.z[l] = p.z();
  }
  // The joints' rotations: the model's joints q_ref exp(v), the others at rest.
  const Quat4 identity = broadcast(Eigen::Quaterniond::Identity());
  for (int j = 0; j < n; ++j) local[j] = identity;
  for (size_t k = 0; k < m.joints.size(); ++k) {
    // Gathered into arrays, then copied into the lanes whole (GCC 12 at -O3 takes lane-by-lane
    // writes into a fresh vector for reads of an uninitialised one).
    double vx[kPoseLanes], vy[kPoseLanes], vz[kPoseLanes];
    for (int l = 0; l < kPoseLanes; ++l) {
      const double* x = lane(l).signals->data() + 3 * k;
      vx[l] = x[0];
      vy[l] = x[1];
      vz[l] = x[2];
    }
    Vec4 v;
    std::memcpy(&v.x, vx, sizeof v.x);
    std::memcpy(&v.y, vy, sizeof v.y);
    std::memcpy(&v.z, vz, sizeof v.z);
    const int j = m.joints[k];
    Quat4 q = multiply(broadcast(m.reference_rotations[k]), quat_exp_lanes(v));
    if (j == m.pelvis) q = multiply(turn, q);
    local[j] = q;
  }
  // Forward kinematics: every translation is the joint's offset but the pelvis's.
  for (int j = 0; j < n; ++j) {
    const int p = joints[j].parent;
    const Eigen::Vector3d& o = joints[j].offset;
    const Vec4 t =
        j == m.pelvis ? root : Vec4{broadcast(o.x()), broadcast(o.y()), broadcast(o.z())};
    if (p < 0) {
      at[j] = t;
      world[j] = local[j];
    } else {
      const Vec4 r = rotate(world[p], t);
      at[j] = {at[p].x + r.x, at[p].y + r.y, at[p].z + r.z};
      world[j] = multiply(world[p], local[j]);
    }
  }
  for (int l = 0; l < count; ++l) {
    const PoseRequest& r = req[l];
    Eigen::Quaterniond* R = &clip.rotation(r.frame, 0);
    Eigen::Vector3d* T = &clip.translation(r.frame, 0);
    Pose& pose = *r.pose;
    pose.positions.resize(static_cast<size_t>(n));
    pose.orientations.resize(static_cast<size_t>(n));
    for (int j = 0; j < n; ++j) {
      R[j] = Eigen::Quaterniond(local[j].w[l], local[j].x[l], local[j].y[l], local[j].z[l]);
      // A crowd's frames keep their offsets from step to step: not rewriting them leaves their
      // memory clean (nothing to write back).
      if (j == m.pelvis)
        T[j] = Eigen::Vector3d(root.x[l], root.y[l], root.z[l]);
      else if (T[j] != joints[j].offset)
        T[j] = joints[j].offset;
      pose.positions[static_cast<size_t>(j)] = Eigen::Vector3d(at[j].x[l], at[j].y[l], at[j].z[l]);
      pose.orientations[static_cast<size_t>(j)] =
          Eigen::Quaterniond(world[j].w[l], world[j].x[l], world[j].y[l], world[j].z[l]);
    }
  }
}

}  // namespace

void pose_frames(const Model& model, std::span<const PoseRequest> requests, Clip& clip) {
  const Eigen::Index needed = static_cast<Eigen::Index>(3 * model.joints.size() + 1);
  for (const PoseRequest& r : requests)
    if (!r.signals || r.signals->size() < needed)
      throw std::invalid_argument("pose_frames: expected " + std::to_string(needed) +
                                  " signals or more (3 per rotating joint and the pelvis height), found " +
                                  (r.signals ? std::to_string(r.signals->size()) : std::string("none")));
  const int n = clip.joint_count();
  if (n == 0 || n > kMaxJoints || model.pelvis < 0) {
    for (const PoseRequest& r : requests) {
      pose_frame(model, *r.signals, r.ground, r.heading_rad, clip, r.frame);
      forward_kinematics(clip, r.frame, *r.pose);
    }
    return;
  }
  std::array<Quat4, kMaxJoints> local, world;
  std::array<Vec4, kMaxJoints> at;
  for (size_t g = 0; g < requests.size(); g += kPoseLanes) {
    const int count = static_cast<int>(std::min<size_t>(kPoseLanes, requests.size() - g));
    pose_group(model, requests.data() + g, count, clip, local.data(), world.data(), at.data());
  }
}

}  // namespace synergy
