#include "crowd/navigation.h"

#include <algorithm>
#include <cmath>

#include "util/fast_math.h"

namespace synergy {

double wrap_angle(double a) {
  // Most angles wrapped are differences of nearby headings, already in range: those are returned
  // as they are, which is what std::remainder gives them too (bit for bit, +-pi included).
  if (a >= -std::numbers::pi && a <= std::numbers::pi) return a;
  return std::remainder(a, 2 * std::numbers::pi);
}

double h_goal(double phi, const Eigen::Vector2d& p, const Eigen::Vector2d& goal) {
  return h_goal(Eigen::Vector2d(std::cos(phi), std::sin(phi)), p, goal);
}

double h_goal(const Eigen::Vector2d& heading, const Eigen::Vector2d& p, const Eigen::Vector2d& goal) {
  const Eigen::Vector2d d = goal - p;
  if (d.squaredNorm() < 1e-18) return 0;
  // sin(phi_goal - phi) = sin(phi_goal) cos(phi) - cos(phi_goal) sin(phi), with the goal's
  // direction as a unit vector (no atan2 needed).
  const double n = d.norm();
  return (d.y() * heading.x() - d.x() * heading.y()) / n;
}

namespace {

// sin(Delta phi) exp(-Delta phi^2 / 2 sigma_phi^2) exp(-d^2 / 2 sigma_d^2) for a unit heading h
// and a direction u toward the other of length `norm` (passed in: the callers have it), zero for
// |Delta phi| >= pi/2 (u behind the heading). With clearance c > 0, |sin(Delta phi)| is raised to
// at least min(1, c / norm), the sine of the angle at which a body c off the other's centre is
// seen: the repeller treats the other as wide as the room needed to pass it, so it still pushes
// when the other is dead ahead (eq. 12's sin(Delta phi) vanishes there). That raised push goes to
// the pair's side if the other's offset and relative velocity are given (passing_side), else
// away from the other's side, and exactly ahead to the right: two avatars head-on keep right.
double repulsion(const Eigen::Vector2d& h, const Eigen::Vector2d& u, double norm, double d, double clearance,
                 const NavigationParams& n, const Eigen::Vector2d* pair_offset = nullptr,
                 const Eigen::Vector2d* pair_vrel = nullptr) {
  const double hu = h.dot(u);
  if (!(hu > 0)) return 0;  // |Delta phi| >= pi/2 (tested before the square root: same result)
  if (norm < 1e-12) return 0;
  const double inv = 1 / norm;
  const double cross = h.y() * u.x() - h.x() * u.y();
  const double s = cross * inv;                      // sin(phi_i - phi_ij); cos is hu / norm > 0
  const double dphi = atan2_right_half(cross, hu);   // needs only their ratio (util/fast_math.h)
  const double sp = n.sigma_phi_rad, sd = n.sigma_d_m;
  double side = s;
  if (clearance > 0) {
    const double floor = std::min(1.0, clearance * inv);
    if (std::abs(s) < floor) {
      // Only here (the other nearly dead ahead) is the pair's side needed: computed on demand.
      const int pair_side = pair_vrel ? passing_side(h, *pair_offset, *pair_vrel, n) : 0;
      side = pair_side != 0 ? pair_side * floor : (s > 0 ? floor : -floor);
    }
  }
  return side * std::exp(-dphi * dphi / (2 * sp * sp) - d * d / (2 * sd * sd));
}

}  // namespace

double h_avoid(double phi, const Eigen::Vector2d& direction, double d_m, const NavigationParams& n, double clearance_m) {
  if (d_m > n.avoid_range_m) return 0;
  return repulsion({std::cos(phi), std::sin(phi)}, direction, direction.norm(), d_m, clearance_m, n);
}

double h_avoid(const Eigen::Vector2d& heading, const Eigen::Vector2d& direction, double d_m, const NavigationParams& n,
               double clearance_m) {
  if (d_m > n.avoid_range_m) return 0;
  return repulsion(heading, direction, direction.norm(), d_m, clearance_m, n);
}

double h_avoid(const Eigen::Vector2d& heading, const Eigen::Vector2d& direction, double direction_norm, double d_m,
               const NavigationParams& n, double clearance_m, const Eigen::Vector2d* vrel) {
  if (d_m > n.avoid_range_m) return 0;
  return repulsion(heading, direction, direction_norm, d_m, clearance_m, n, vrel ? &direction : nullptr, vrel);
}

double h_pcoll(double phi, const Eigen::Vector2d& pi, const Eigen::Vector2d& vi, const Eigen::Vector2d& pj,
               const Eigen::Vector2d& vj, const NavigationParams& n, double clearance_m) {
  return h_pcoll(Eigen::Vector2d(std::cos(phi), std::sin(phi)), pi, vi, pj, vj, n, clearance_m);
}

double h_pcoll(const Eigen::Vector2d& heading, const Eigen::Vector2d& pi, const Eigen::Vector2d& vi,
               const Eigen::Vector2d& pj, const Eigen::Vector2d& vj, const NavigationParams& n, double clearance_m,
               bool reciprocal) {
  const Eigen::Vector2d vij = vj - vi, dij = pj - pi;
  const double approach = vij.dot(dij);
  const double vv = vij.squaredNorm();
  if (approach >= 0 || vv < 1e-12) return 0;  // not approaching each other
  const double tau = -approach / vv;
  const Eigen::Vector2d u = pj + tau * vj - pi;
  if (!(heading.dot(u) > 0)) return 0;  // behind: repulsion would give 0 (skip the square root)
  const double d = u.norm();
  if (d > n.pcoll_range_m) return 0;
  return repulsion(heading, u, d, d, clearance_m, n, reciprocal ? &dij : nullptr, reciprocal ? &vij : nullptr);
}

int passing_side(const Eigen::Vector2d& h, const Eigen::Vector2d& offset, const Eigen::Vector2d& vrel,
                 const NavigationParams& n) {
  const double vv = vrel.squaredNorm();
  if (vv < 1e-12) return 0;
  // The pair's sense of rotation: L > 0 when the other will pass on the left (counter-clockwise
  // about i), the same for both of the pair (offset and vrel both change sign). L / |vrel| is
  // the signed miss distance; a miss up to `tie` on the right still counts as passing left
  // (compared squared, without a square root).
  const double L = offset.x() * vrel.y() - offset.y() * vrel.x();
  double sense = 1;
  if (L < 0) {
    const double tau = std::max(0.0, -offset.dot(vrel) / vv);
    const double tie = n.pass_tie_m * std::min(1.0, tau / n.horizon_s);
    if (L * L >= tie * tie * vv) sense = -1;
  }
  // The other's offset at the closest approach points along sense * (vrel.y, -vrel.x); swerve
  // away from it: right if it lies to the left of the heading.
  const double mx = sense * vrel.y(), my = -sense * vrel.x();
  return h.x() * my - h.y() * mx > 0 ? -1 : 1;
}

double speed_for_obstacle_ahead(const Eigen::Vector2d& h, const Eigen::Vector2d& offset, const Eigen::Vector2d& vrel,
                                const NavigationParams& n, bool other_first_on_tie) {
  const double along = h.dot(offset);
  if (!(along > 0)) return 1;  // beside or behind: not in the way
  auto ramp = [&](double x, double at_min, double at_one) {
    return std::clamp(n.min_speed + (1 - n.min_speed) * (x - at_min) / (at_one - at_min), n.min_speed, 1.0);
  };
  double s = 1;
  const double across = h.x() * offset.y() - h.y() * offset.x();
  if (std::abs(across) < n.corridor_m) s = ramp(along, n.stop_gap_m, n.free_gap_m);
  const double approach = vrel.dot(offset), vv = vrel.squaredNorm();
  if (approach < 0 && vv > 1e-12) {
    const double tau = -approach / vv;
    const Eigen::Vector2d closest = offset + tau * vrel;
    if (tau < n.horizon_s && closest.squaredNorm() < n.clearance_m * n.clearance_m) {
      bool yield = true;
      if (n.give_way) {
        const double ahead = h.dot(closest);
        yield = ahead > n.give_way_tie_m || (ahead > -n.give_way_tie_m && other_first_on_tie);
      }
      if (yield) s = std::min(s, ramp(tau, n.stop_time_s, n.horizon_s));
    }
  }
  return s;
}

HeadingStep heading_control(const HeadingState& s, double rate, double actual, double cycle_s, double dt,
                            const NavigationParams& n) {
  HeadingStep out;
  out.state.desired_rad = s.desired_rad + rate * dt;
  const double tc = std::max(cycle_s, dt);
  const double filtered_rate = (out.state.desired_rad - s.filtered_rad) / tc;
  out.state.filtered_rad = s.filtered_rad + filtered_rate * dt;
  const double error = wrap_angle(out.state.filtered_rad - actual);
  out.state.integral = std::clamp(s.integral + n.heading_integral * error * dt, -1.0, 1.0);
  const double command = filtered_rate + n.heading_gain * error;
  out.turn = std::clamp(command / n.max_turn_rate_rad_s + out.state.integral, -1.0, 1.0);
  return out;
}

double emotion_of_distance(double d, double threshold, double ramp) {
  if (d <= threshold) return 1;
  if (ramp <= 0 || d >= threshold + ramp) return 0;
  const double u = 1 - (d - threshold) / ramp;  // 1 at the threshold, 0 at threshold + ramp
  return u * u * (3 - 2 * u);
}

FollowerStep follower_control(double integral, double d, double rate, double set, double feedforward, double dt,
                              const FollowerParams& p) {
  const double e = (d - set) / std::max(set, 1e-9);
  const double de = rate / std::max(set, 1e-9);
  const double u = feedforward + p.kp * e + p.kd * de + integral;
  FollowerStep out;
  out.integral = integral;
  if (u > p.lo && u < p.hi) out.integral = std::clamp(integral + p.ki * e * dt, -0.5, 0.5);
  out.omega_scale = std::clamp(u, p.lo, p.hi);
  return out;
}

double follower_feedforward(double scale_now, double leader_speed, double follower_speed, double fallback,
                            const FollowerParams& p) {
  if (!(follower_speed >= 0.05)) return std::clamp(fallback, p.lo, p.hi);
  return std::clamp(scale_now * leader_speed / follower_speed, p.lo, p.hi);
}

}  // namespace synergy
