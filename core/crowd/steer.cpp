#include "crowd/steer.h"

#include <cmath>
#include <numbers>

#include "util/fast_math.h"
#include "util/filters.h"

namespace synergy {

namespace {

constexpr double kSteerMinPlanned_m_s = 0.05;  // planned speeds below this keep the heading

// The goal part of eq. 11's rate for avatar i (0 without a goal), advancing its goals and the
// orbit breaking on the way.
double goal_rate(CrowdState& s, const NavigationParams& nav, size_t i, const Eigen::Vector2d& p,
                 const Eigen::Vector2d& hv, const Eigen::Vector2d& vi, double vn) {
  Goals& g = s.goals;
  double rate = 0;
  const int leader = s.social.leader[i];
  if (leader >= 0) {
    rate += nav.goal_gain * h_goal(hv, p, s.position_m[static_cast<size_t>(leader)]);
  } else if (g.index[i] < g.count[i]) {
    const Eigen::Vector2d goal = g.current_m[i];
    if ((goal - p).norm() <= nav.goal_radius_m) {
      if (++g.index[i] == g.count[i] && g.loop[i]) g.index[i] = 0;  // the lap again
      if (g.index[i] == g.count[i]) {
        g.reached[i] = 1;
      } else {
        g.current_m[i] = g.points_m[i][static_cast<size_t>(g.index[i])];
      }
    } else if (s.time_s < g.straight_until_s[i]) {
      // Breaking an orbit: the desired heading goes back to the direction of travel.
      if (vn > 0.3) rate += nav.goal_gain * (hv.x() * vi.y() - hv.y() * vi.x()) / vn;  // sin(travel - desired)
    } else {
      rate += nav.goal_gain * h_goal(hv, p, goal);
      // Signed: the heading's swing within each step cancels out.
      if ((goal - p).norm() < nav.orbit_m && std::abs(s.turn[i]) > 0.99) {
        g.orbit_rad[i] += s.propagation[i].heading_rad - g.last_heading_rad[i];
        if (std::abs(g.orbit_rad[i]) > 2 * std::numbers::pi) {
          g.straight_until_s[i] = s.time_s + nav.orbit_straight_cycles * s.cycle_s[i];
          g.orbit_rad[i] = 0;
        }
      } else {
        g.orbit_rad[i] = 0;
      }
    }
  }
  g.last_heading_rad[i] = s.propagation[i].heading_rad;
  return rate;
}

}  // namespace

void steer(CrowdState& s, const NavigationParams& nav, const std::vector<Obstacle>& obstacles,
           const std::vector<Wall>& walls, int begin, int end) {
  for (int a = begin; a < end; ++a) {
    const size_t i = static_cast<size_t>(a);
    const Eigen::Vector2d p = s.position_m[i];
    const double phi = s.heading[i].desired_rad;
    const Eigen::Vector2d hv(std::cos(phi), std::sin(phi));
    // The avatar's actual motion (low-passed velocity): orbit breaking, speed modulation and the
    // heading the legs produce look along it.
    const Eigen::Vector2d vi = s.velocity_m_s[i];
    const double vn = vi.norm();
    double rate = goal_rate(s, nav, i, p, hv, vi, vn);
    double filter_s = s.cycle_s[i];
    if (nav.mode == Navigation::planner) {
      // The desired heading goes to the planned velocity's direction (plan.h; it has the goal,
      // the others and the obstacles in it), through a shorter low-pass than eq. 11's.
      const Eigen::Vector2d v = s.planned_velocity_m_s[i];
      // An avatar that stands or nearly so (plan.h PlannerParams::stand) keeps its heading: the
      // direction of a very short velocity says little.
      rate = v.squaredNorm() > kSteerMinPlanned_m_s * kSteerMinPlanned_m_s
                 ? wrap_angle(std::atan2(v.y(), v.x()) - phi) / s.dt_s
                 : 0;
      filter_s = nav.planner.heading_cycles * s.cycle_s[i];
    } else {
      rate += s.sensed.rate_rad_s[i];
      for (const Obstacle& o : obstacles) {
        const Eigen::Vector2d d = o.center_m - p;
        const double surface = std::max(0.0, d.norm() - o.radius_m);
        rate += nav.avoid_gain * h_avoid(hv, d, surface, nav, o.radius_m + nav.avoid_clearance_m);
      }
      // A wall: eq. 12 on its nearest point, as for a circle of radius 0.
      for (const Wall& w : walls) {
        const Eigen::Vector2d d = nearest_point(w, p) - p;
        rate += nav.avoid_gain * h_avoid(hv, d, d.norm(), nav, nav.avoid_clearance_m);
      }
    }
    // Slow down at once, speed up over about a cycle.
    const double speed = s.sensed.speed[i];
    const double tau = (speed < s.speed_scale[i] ? nav.slow_down_cycles : nav.speed_up_cycles) * s.cycle_s[i];
    s.speed_scale[i] = low_pass(s.speed_scale[i], speed, tau, s.dt_s);
    // The heading the legs produce: the direction the avatar actually moves in (its velocity over
    // about half a cycle), the pelvis's yaw while it hardly moves. The yaw swings with every step
    // and differs from the direction of travel by a degree or so; fed back, that offset walks a
    // "straight" avatar sideways.
    double actual = s.propagation[i].heading_rad;
    if (nav.heading_from_velocity && vn > 0.3) actual += wrap_angle(fast_atan2(vi.y(), vi.x()) - actual);
    const HeadingStep h = heading_control(s.heading[i], rate, actual, filter_s, s.dt_s, nav);
    s.heading[i] = h.state;
    s.turn[i] = h.turn;
  }
}

}  // namespace synergy
