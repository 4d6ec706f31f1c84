#include "mocap/rotation.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace synergy {

namespace {
const Eigen::Vector3d& unit_axis(int a) {
  static const Eigen::Vector3d axes[3] = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                          Eigen::Vector3d::UnitZ()};
  return axes[a];
}

// Nearest value to `ref` among x + 2*pi*k.
double unwrap_to(double x, double ref) {
  constexpr double two_pi = 2 * std::numbers::pi;
  return x + two_pi * std::round((ref - x) / two_pi);
}
}  // namespace

Eigen::Quaterniond euler_to_quat(const int* axes, const double* angles_rad, int count) {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (int i = 0; i < count; ++i)
    q = q * Eigen::Quaterniond(Eigen::AngleAxisd(angles_rad[i], unit_axis(axes[i])));
  return q;
}

Eigen::Vector3d quat_to_euler(const Eigen::Quaterniond& q, const int axes[3],
                              const Eigen::Vector3d* previous) {
  // For R = R_i(a) R_j(b) R_k(c) with distinct i, j, k and parity e = +1 for a cyclic (i, j, k):
  //   sin b = e R(i,k),  a = atan2(-e R(j,k), R(k,k)),  c = atan2(-e R(i,j), R(i,i)).
  const int i = axes[0], j = axes[1], k = axes[2];
  const double e = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;
  const Eigen::Matrix3d R = q.normalized().toRotationMatrix();
  const double sb = std::clamp(e * R(i, k), -1.0, 1.0);
  double a, b, c;
  if (std::abs(sb) < 1.0 - 1e-12) {
    b = std::asin(sb);
    a = std::atan2(-e * R(j, k), R(k, k));
    c = std::atan2(-e * R(i, j), R(i, i));
  } else {
    // Gimbal lock: only a +/- c is determined; keep c continuous (or zero) and solve for a.
    b = sb > 0 ? std::numbers::pi / 2 : -std::numbers::pi / 2;
    c = previous ? (*previous)(2) : 0.0;
    const Eigen::Matrix3d Rc = Eigen::AngleAxisd(c, unit_axis(k)).toRotationMatrix();
    const Eigen::Matrix3d Rb = Eigen::AngleAxisd(b, unit_axis(j)).toRotationMatrix();
    const Eigen::Matrix3d Ra = R * (Rb * Rc).transpose();
    // Ra is a rotation about axis i; read its angle from the axis-angle form.
    const Eigen::AngleAxisd aa(Ra);
    a = aa.angle() * (aa.axis().dot(unit_axis(i)) >= 0 ? 1.0 : -1.0);
  }
  Eigen::Vector3d s1(a, b, c);
  if (!previous) return s1;
  // The other Tait-Bryan solution is (a + pi, pi - b, c + pi); take the nearer one.
  Eigen::Vector3d s2(a + std::numbers::pi, std::numbers::pi - b, c + std::numbers::pi);
  for (Eigen::Vector3d* s : {&s1, &s2})
    for (int n = 0; n < 3; ++n) (*s)(n) = unwrap_to((*s)(n), (*previous)(n));
  return (s1 - *previous).squaredNorm() <= (s2 - *previous).squaredNorm() ? s1 : s2;
}

Eigen::Vector3d quat_log(const Eigen::Quaterniond& q_in) {
  Eigen::Quaterniond q = q_in.normalized();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d v = q.vec();
  const double s = v.norm();
  if (s < 1e-12) return 2.0 * v;  // first order: angle ~ 2 s
  const double angle = 2.0 * std::atan2(s, q.w());
  return v * (angle / s);
}

Eigen::Quaterniond quat_exp(const Eigen::Vector3d& v) {
  // Up to pi (quat_log's range, and every joint of a synthesized figure), cos(x) and sin(x)/x
  // for x = angle / 2 <= pi / 2 from their Taylor series (kQuatExpSeries), without the call of
  // sin/cos, the square root or the division. The crowd runtime does this for every joint of
  // every avatar each step (it took 13 % of a step through sin/cos); tests/core/mocap/
  // test_rotation.cpp compares it with Eigen's AngleAxis. synthesis/pose_batch.cpp does the same
  // operations for several avatars at once.
  const double t2 = v.squaredNorm();
  if (t2 <= std::numbers::pi * std::numbers::pi) {
    // Estrin's scheme (pairs, then pairs of pairs), not Horner's: a short chain of dependent
    // operations, so the joints of a pose overlap.
    const double x2 = 0.25 * t2, x4 = x2 * x2, x8 = x4 * x4;
    auto k = [](int n) {
      return Eigen::Map<const Eigen::Array2d>(kQuatExpSeries[static_cast<size_t>(n)].data());
    };
    const Eigen::Array2d p0 = k(0) + k(1) * x2, p1 = k(2) + k(3) * x2, p2 = k(4) + k(5) * x2;
    const Eigen::Array2d p3 = k(6) + k(7) * x2, p4 = k(8) + k(9) * x2, p5 = k(10) + k(11) * x2;
    const Eigen::Array2d series = (p0 + p1 * x4) + x8 * ((p2 + p3 * x4) + x8 * (p4 + p5 * x4));
    const double c = series[0], s = series[1];
    const double h = 0.5 * s;  // sin(angle / 2) / angle
    return Eigen::Quaterniond(c, h * v.x(), h * v.y(), h * v.z());
  }
  const double angle = std::sqrt(t2);  // beyond pi (or NaN)
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, v / angle));
}

void make_sign_continuous(std::span<Eigen::Quaterniond> track) {
  for (size_t t = 1; t < track.size(); ++t)
    if (track[t].coeffs().dot(track[t - 1].coeffs()) < 0) track[t].coeffs() = -track[t].coeffs();
}

Eigen::Quaterniond quat_mean(std::span<const Eigen::Quaterniond> qs) {
  if (qs.empty()) return Eigen::Quaterniond::Identity();
  Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
  for (const auto& q : qs) M += q.coeffs() * q.coeffs().transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(M);
  Eigen::Vector4d c = es.eigenvectors().col(3);  // largest eigenvalue
  if (c.dot(qs[0].coeffs()) < 0) c = -c;          // keep the sign of the track
  Eigen::Quaterniond out;
  out.coeffs() = c;
  return out.normalized();
}

Eigen::Quaterniond rotation_about(int up_axis, double angle_rad) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle_rad, unit_axis(up_axis)));
}

}  // namespace synergy
