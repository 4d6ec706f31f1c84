// Rotation helpers: Euler angles in any axis order, quaternion log/exp, sign continuity, means.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <span>
#include <vector>

namespace synergy {

// R = R_axes[0](angles[0]) * R_axes[1](angles[1]) * ... (the first axis is outermost, as in BVH).
// axes hold 0 (X), 1 (Y) or 2 (Z); `count` may be 0..3. Angles in radians.
Eigen::Quaterniond euler_to_quat(const int* axes, const double* angles_rad, int count);

// Inverse of euler_to_quat for three distinct axes (Tait-Bryan). Of the equivalent angle
// triples, returns the one closest to `previous` (when given), so that angle tracks written
// frame by frame stay continuous instead of jumping by 2*pi.
Eigen::Vector3d quat_to_euler(const Eigen::Quaterniond& q, const int axes[3],
                              const Eigen::Vector3d* previous = nullptr);

// Rotation vector (axis * angle, |angle| <= pi) of a unit quaternion, and its inverse.
Eigen::Vector3d quat_log(const Eigen::Quaterniond& q);
Eigen::Quaterniond quat_exp(const Eigen::Vector3d& v);

// The Taylor series quat_exp sums up to angle pi: kQuatExpSeries[n] = {(-1)^n / (2n)!,
// (-1)^n / (2n+1)!}, the terms of cos(x) and sin(x) / x in x^2n for x = angle / 2 <= pi / 2,
// side by side so that one two-lane operation advances both. To x^22: the first omitted terms
// are below 2e-17, within rounding of sin and cos.
inline constexpr std::array<std::array<double, 2>, 12> kQuatExpSeries = [] {
  std::array<std::array<double, 2>, 12> k{};
  double f = 1;
  for (int n = 0; n < 12; ++n) {
    if (n > 0) f *= -static_cast<double>(2 * n - 1) * static_cast<double>(2 * n);
    k[static_cast<size_t>(n)] = {1 / f, 1 / (f * static_cast<double>(2 * n + 1))};
  }
  return k;
}();

// Flips signs so that consecutive quaternions lie in the same hemisphere (q and -q are the
// same rotation; a sign-continuous track interpolates and averages correctly).
void make_sign_continuous(std::span<Eigen::Quaterniond> track);

// The rotation closest to all of `qs` in the chordal sense (Markley's eigenvector method):
// sign-independent, exact for a constant track.
Eigen::Quaterniond quat_mean(std::span<const Eigen::Quaterniond> qs);

// Rotation by `angle_rad` about the world axis `up_axis` (0, 1, 2).
Eigen::Quaterniond rotation_about(int up_axis, double angle_rad);

// q * v for a unit quaternion: Eigen's own formula (the same operations in the same order, so
// the same result to the bit), always inlined. Eigen's q * v is a call at -O2, and posing a
// crowd does this dozens of times per avatar and step.
[[gnu::always_inline]] inline Eigen::Vector3d rotate(const Eigen::Quaterniond& q,
                                                     const Eigen::Vector3d& v) {
  const double x = q.x(), y = q.y(), z = q.z(), w = q.w();
  double u0 = y * v.z() - z * v.y(), u1 = z * v.x() - x * v.z(), u2 = x * v.y() - y * v.x();
  u0 += u0;
  u1 += u1;
  u2 += u2;
  return {v.x() + w * u0 + (y * u2 - z * u1), v.y() + w * u1 + (z * u0 - x * u2),
          v.z() + w * u2 + (x * u1 - y * u0)};
}

}  // namespace synergy
