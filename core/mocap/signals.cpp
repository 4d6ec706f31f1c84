#include "mocap/signals.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "mocap/rotation.h"

namespace synergy {

namespace {

// Centered moving average over `window` frames, shrinking symmetrically at the ends so that
// a linear trend (a steady turn) is reproduced without lag.
std::vector<double> centered_average(const std::vector<double>& x, double window) {
  const int n = static_cast<int>(x.size());
  const int half = std::max(0, static_cast<int>(std::lround(window / 2)));
  std::vector<double> prefix(static_cast<size_t>(n) + 1, 0.0);
  for (int i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + x[i];
  std::vector<double> out(x.size());
  for (int i = 0; i < n; ++i) {
    const int h = std::min({half, i, n - 1 - i});
    out[i] = (prefix[i + h + 1] - prefix[i - h]) / (2 * h + 1);
  }
  return out;
}

bool is_ancestor(const Skeleton& sk, int a, int j) {
  for (int p = sk.joints[static_cast<size_t>(j)].parent; p >= 0;
       p = sk.joints[static_cast<size_t>(p)].parent)
    if (p == a) return true;
  return false;
}

const char* kAxisNames[3] = {"rx", "ry", "rz"};

}  // namespace

int find_pelvis(const Clip& clip) {
  for (int j = 0; j < clip.joint_count(); ++j) {
    double range = 0;
    for (int f = 1; f < clip.frame_count(); ++f)
      range = std::max(range, (clip.translation(f, j) - clip.translation(0, j)).norm());
    if (range > 1e-6) return j;
  }
  return 0;
}

double heading_of(const Eigen::Vector3d& d, int up) {
  return std::atan2(d((up + 2) % 3), d((up + 1) % 3));
}

Eigen::Vector2d ground_of(const Eigen::Vector3d& p, int up) {
  return {p((up + 1) % 3), p((up + 2) % 3)};
}

std::array<int, 2> hip_joints(const Skeleton& sk, int pelvis, const Feet& feet,
                              const std::vector<Eigen::Vector3d>& pose) {
  std::array<int, 2> hips{-1, -1};
  const std::array<int, 2> foot{feet.left, feet.right};
  for (size_t side = 0; side < 2; ++side) {
    if (foot[side] < 0 || pelvis < 0 || !is_ancestor(sk, pelvis, foot[side])) continue;
    std::vector<int> path;  // foot up to the pelvis's child
    for (int j = foot[side]; j != pelvis; j = sk.joints[static_cast<size_t>(j)].parent) path.push_back(j);
    const Eigen::Vector3d& p = pose[static_cast<size_t>(pelvis)];
    const double leg = (pose[static_cast<size_t>(foot[side])] - p).norm();
    hips[side] = foot[side];
    for (auto it = path.rbegin(); it != path.rend(); ++it)
      if ((pose[static_cast<size_t>(*it)] - p).norm() > 0.01 * leg) {
        hips[side] = *it;
        break;
      }
  }
  return hips;
}

double facing_heading(const Eigen::Vector3d& left_hip, const Eigen::Vector3d& right_hip, int up) {
  return heading_of((left_hip - right_hip).cross(Eigen::Vector3d::Unit(up)), up);
}

Signals extract_signals(const Clip& clip, const std::vector<Eigen::Vector3d>& positions,
                        const std::vector<Eigen::Quaterniond>& orientations, double heading_window,
                        const Feet& feet,
                        const std::vector<int>& mean_frames_in) {
  const Skeleton& sk = clip.skeleton;
  const int nf = clip.frame_count(), nj = clip.joint_count(), up = clip.up_axis;
  Signals s;
  s.pelvis = find_pelvis(clip);
  auto at = [nj](int f, int j) { return static_cast<size_t>(f) * nj + j; };
  if (nf > 0)
    s.hips = hip_joints(sk, s.pelvis, feet, std::vector<Eigen::Vector3d>(positions.begin(), positions.begin() + nj));

  std::vector<int> mean_frames = mean_frames_in;
  if (mean_frames.empty())
    for (int f = 0; f < nf; ++f) mean_frames.push_back(f);

  // Pelvis path on the floor, and the forward axis in the pelvis frame: the direction of travel
  // seen from the pelvis, averaged (constant for straight and for curved walks alike).
  s.ground.resize(static_cast<size_t>(nf));
  for (int f = 0; f < nf; ++f) s.ground[f] = ground_of(positions[at(f, s.pelvis)], up);
  Eigen::Vector3d forward_local = Eigen::Vector3d::Zero();
  for (int f = 1; f < nf; ++f) {
    Eigen::Vector3d v = positions[at(f, s.pelvis)] - positions[at(f - 1, s.pelvis)];
    v(up) = 0;
    forward_local += orientations[at(f, s.pelvis)].conjugate() * v;
  }
  if (forward_local.norm() < 1e-9) {
    // Not travelling: take the pelvis axis that lies most nearly in the floor plane.
    const Eigen::Quaterniond q = nf > 0 ? orientations[at(0, s.pelvis)] : Eigen::Quaterniond::Identity();
    const Eigen::Vector3d up_local = q.conjugate() * Eigen::Vector3d::Unit(up);
    int axis = 0;
    for (int a = 1; a < 3; ++a)
      if (std::abs(up_local(a)) < std::abs(up_local(axis))) axis = a;
    forward_local = Eigen::Vector3d::Unit(axis);
  } else if (nf > 0) {
    // Backwards: the direction of travel points away from where the hips face on most frames.
    if (s.hips[0] >= 0 && s.hips[1] >= 0 && s.hips[0] != s.hips[1]) {
      double along = 0;
      for (int f = 0; f < nf; ++f) {
        const double travel = heading_of(orientations[at(f, s.pelvis)] * forward_local, up);
        along += std::cos(travel - facing_heading(positions[at(f, s.hips[0])], positions[at(f, s.hips[1])], up));
      }
      if (along < 0) {
        forward_local = -forward_local;
        s.travel_rad = std::numbers::pi;
      }
    }
  }

  // Raw heading per frame, unwrapped, then averaged over about one gait cycle.
  std::vector<double> raw(static_cast<size_t>(nf));
  for (int f = 0; f < nf; ++f) {
    raw[f] = heading_of(orientations[at(f, s.pelvis)] * forward_local, up);
    if (f > 0) {
      const double two_pi = 2 * std::numbers::pi;
      raw[f] += two_pi * std::round((raw[f - 1] - raw[f]) / two_pi);
    }
  }
  s.heading_rad = centered_average(raw, heading_window);

  // Rotating joints: the pelvis, and every joint with rotation channels that is not above it.
  for (int j = 0; j < nj; ++j) {
    const bool below = j != s.pelvis && !is_ancestor(sk, j, s.pelvis);
    if (j == s.pelvis || (below && sk.joints[static_cast<size_t>(j)].has_rotation()))
      s.joints.push_back(j);
  }
  const int nr = static_cast<int>(s.joints.size());
  s.values.resize(nf, 3 * nr + 1);
  std::vector<Eigen::Quaterniond> track(static_cast<size_t>(nf)), sample;
  for (int k = 0; k < nr; ++k) {
    const int j = s.joints[k];
    for (int f = 0; f < nf; ++f)
      track[f] = j == s.pelvis
                     ? rotation_about(up, s.heading_rad[f]).conjugate() * orientations[at(f, j)]
                     : clip.rotation(f, j);
    make_sign_continuous(track);
    sample.clear();
    for (int f : mean_frames) sample.push_back(track[f]);
    const Eigen::Quaterniond mean = quat_mean(sample);
    s.mean_rotations.push_back(mean);
    for (int f = 0; f < nf; ++f) s.values.block<1, 3>(f, 3 * k) = quat_log(mean.conjugate() * track[f]).transpose();
    for (int a = 0; a < 3; ++a)
      s.names.push_back(sk.joints[static_cast<size_t>(j)].name + "." + kAxisNames[a]);
  }
  for (int f = 0; f < nf; ++f) s.values(f, 3 * nr) = positions[at(f, s.pelvis)](up);
  s.names.push_back(sk.joints[static_cast<size_t>(s.pelvis)].name + ".height");
  return s;
}

}  // namespace synergy
