#include "crowd/plan.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace synergy {

namespace {

constexpr double kEps = 1e-9;
// Half-planes per avatar: the legs' three, the nearest static obstacles and walls, the nearest
// neighbours.
constexpr int kLegLines = 3;
constexpr int kMaxObstacles = 16;
constexpr int kMaxWalls = 16;
constexpr int kMaxNeighbours = 32;
constexpr int kMaxLines = kLegLines + kMaxObstacles + 2 * kMaxWalls + kMaxNeighbours;

double det(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

Eigen::Vector2d planned_or_actual(const Eigen::Vector2d& planned, const Eigen::Vector2d& actual) {
  return planned.squaredNorm() > 0 ? planned : actual;
}

// On line k of `lines`, the point within |v| <= r and lines[0 .. k) nearest `target` (or, with
// `along`, furthest in the direction `target`); false if that part of the line is empty.
bool solve_on_line(std::span<const HalfPlane> lines, int k, double r, const Eigen::Vector2d& target, bool along,
                   Eigen::Vector2d& out) {
  const HalfPlane& l = lines[static_cast<size_t>(k)];
  // |point + t direction| <= r: t within -b -+ sqrt(b^2 - |point|^2 + r^2), b = point . direction.
  const double b = l.point.dot(l.direction);
  const double disc = b * b + r * r - l.point.squaredNorm();
  if (disc < 0) return false;
  const double root = std::sqrt(disc);
  double lo = -b - root, hi = -b + root;
  for (int j = 0; j < k; ++j) {
    const HalfPlane& m = lines[static_cast<size_t>(j)];
    // det(m.direction, point + t direction - m.point) >= 0  <=>  numer - t denom >= 0.
    const double denom = det(l.direction, m.direction);
    const double numer = det(m.direction, l.point - m.point);
    if (std::abs(denom) <= kEps) {
      if (numer < 0) return false;  // parallel, and line k lies outside m
      continue;
    }
    const double t = numer / denom;
    if (denom > 0)
      hi = std::min(hi, t);
    else
      lo = std::max(lo, t);
    if (lo > hi) return false;
  }
  double t;
  if (along)
    t = target.dot(l.direction) > 0 ? hi : lo;
  else
    t = std::clamp(l.direction.dot(target - l.point), lo, hi);
  out = l.point + t * l.direction;
  return true;
}

// The incremental program: the velocity within |v| <= r and every line, nearest `target` (or
// furthest along the unit `target`, `along`). Returns how many lines, in order, it satisfied
// (lines.size() if all); `v` is then the solution for that many.
int solve(std::span<const HalfPlane> lines, double r, const Eigen::Vector2d& target, bool along, Eigen::Vector2d& v) {
  if (along)
    v = target * r;
  else
    v = target.squaredNorm() > r * r ? Eigen::Vector2d(target.normalized() * r) : target;
  for (int k = 0; k < static_cast<int>(lines.size()); ++k) {
    const HalfPlane& l = lines[static_cast<size_t>(k)];
    if (det(l.direction, v - l.point) >= 0) continue;  // already satisfied
    const Eigen::Vector2d before = v;
    if (!solve_on_line(lines, k, r, target, along, v)) {
      v = before;
      return k;
    }
  }
  return static_cast<int>(lines.size());
}

// No velocity satisfies every line from `first` on: the one that minimises the largest
// violation of lines[fixed ..] (the distance by which it lies outside), lines[0 .. fixed) kept.
// For each line k that v violates by more than the worst so far, the violation of k and of
// every earlier soft line j are equal on the bisector of the two; the velocity furthest into
// line k among those bisectors (and the fixed lines) is the least worst so far.
void solve_relaxed(std::span<const HalfPlane> lines, int fixed, int first, double r, Eigen::Vector2d& v,
                   std::span<HalfPlane> scratch) {
  double worst = 0;
  for (int k = first; k < static_cast<int>(lines.size()); ++k) {
    const HalfPlane& l = lines[static_cast<size_t>(k)];
    if (det(l.direction, l.point - v) <= worst) continue;
    size_t m = 0;
    for (int j = 0; j < fixed; ++j) scratch[m++] = lines[static_cast<size_t>(j)];
    for (int j = fixed; j < k; ++j) {
      const HalfPlane& o = lines[static_cast<size_t>(j)];
      HalfPlane b;
      const double d = det(l.direction, o.direction);
      if (std::abs(d) <= kEps) {
        if (l.direction.dot(o.direction) > 0) continue;  // parallel, same side: one of them holds the other
        b.point = 0.5 * (l.point + o.point);
      } else {
        b.point = l.point + (det(o.direction, l.point - o.point) / d) * l.direction;
      }
      b.direction = (o.direction - l.direction).normalized();
      scratch[m++] = b;
    }
    const Eigen::Vector2d before = v;
    const Eigen::Vector2d into(-l.direction.y(), l.direction.x());
    if (solve(scratch.first(m), r, into, true, v) < static_cast<int>(m)) v = before;  // rounding only
    worst = det(l.direction, l.point - v);
  }
}

}  // namespace

HalfPlane orca_half_plane(const Eigen::Vector2d& p, const Eigen::Vector2d& own_v, const Eigen::Vector2d& other_v,
                          double R, double tau, double dt, double share) {
  const Eigen::Vector2d v = own_v - other_v;
  const double dist2 = p.squaredNorm(), R2 = R * R;
  HalfPlane h;
  Eigen::Vector2d u;
  if (dist2 > R2) {
    const Eigen::Vector2d w = v - p / tau;  // from the cut-off disc's centre to v
    const double w2 = w.squaredNorm(), wp = w.dot(p);
    if (wp < 0 && wp * wp > R2 * w2) {
      // Nearest boundary point on the cut-off disc (radius R / tau about p / tau).
      const double wl = std::sqrt(w2);
      const Eigen::Vector2d n = wl > kEps ? Eigen::Vector2d(w / wl) : Eigen::Vector2d(-p.normalized());
      h.direction = {n.y(), -n.x()};
      u = (R / tau - wl) * n;
    } else {
      // Nearest boundary point on a leg of the cone: the tangents from the origin to the disc
      // of radius R about p, at the angle asin(R / |p|) either side of p.
      const double leg = std::sqrt(dist2 - R2);
      if (det(p, w) > 0)  // v is nearer the left leg
        h.direction = Eigen::Vector2d(p.x() * leg - p.y() * R, p.x() * R + p.y() * leg) / dist2;
      else  // the right leg, pointing back toward the origin so that outside is on its left
        h.direction = -Eigen::Vector2d(p.x() * leg + p.y() * R, -p.x() * R + p.y() * leg) / dist2;
      u = v.dot(h.direction) * h.direction - v;
    }
  } else {
    // Overlapping: the relative velocity that separates the discs within one step.
    const Eigen::Vector2d w = v - p / dt;
    const double wl = w.norm();
    const Eigen::Vector2d n = wl > kEps ? Eigen::Vector2d(w / wl) : Eigen::Vector2d(-p.normalized());
    h.direction = {n.y(), -n.x()};
    u = (R / dt - wl) * n;
  }
  h.point = own_v + share * u;
  return h;
}

HalfPlane wall_half_plane(const Eigen::Vector2d& p, double R, double tau) {
  const double d = p.norm();
  const Eigen::Vector2d n = d > kEps ? Eigen::Vector2d(p / d) : Eigen::Vector2d::UnitX();
  // v . n <= (d - R) / tau: the line through n (d - R) / tau along n turned by +90 degrees,
  // whose left is -n (toward the avatar).
  return {n * ((d - R) / tau), Eigen::Vector2d(-n.y(), n.x())};
}

Eigen::Vector2d best_velocity(std::span<const HalfPlane> lines, int fixed, double max_speed,
                              const Eigen::Vector2d& preferred, std::span<HalfPlane> scratch) {
  Eigen::Vector2d v;
  const int satisfied = solve(lines, max_speed, preferred, false, v);
  if (satisfied < static_cast<int>(lines.size()) && satisfied >= fixed)
    solve_relaxed(lines, fixed, satisfied, max_speed, v, scratch);
  return v;
}

double natural_pace_m_s(const CrowdState& s, int a, double units_per_m) {
  const size_t i = static_cast<size_t>(a);
  const double mu = s.mu[i];
  const double speed = (1 - mu) * s.styles.speed_units_s[static_cast<size_t>(s.style_a[i])] +
                       mu * s.styles.speed_units_s[static_cast<size_t>(s.style_b[i])];
  return speed / units_per_m * s.scale[i] * s.speed[i] * s.social.follow_scale[i] * s.social.phase_scale[i];
}

Eigen::Vector2d motion_direction(const CrowdState& s, int a) {
  const Eigen::Vector2d v = s.velocity_m_s[static_cast<size_t>(a)];
  const double vn = v.norm();
  if (vn > 0.3) return v / vn;
  const double yaw = s.propagation[static_cast<size_t>(a)].heading_rad;
  return {std::cos(yaw), std::sin(yaw)};
}

void plan(CrowdState& s, const NeighbourGrid& g, const NavigationParams& nav, const std::vector<Obstacle>& obstacles,
          const std::vector<Wall>& walls, double units_per_m, int begin, int end) {
  const PlannerParams& pp = nav.planner;
  const int max_neighbours = std::clamp(pp.max_neighbours, 0, kMaxNeighbours);
  const double theta = std::min(nav.max_turn_rate_rad_s * pp.turn_horizon_s, 80.0 * std::numbers::pi / 180);
  const double range2 = pp.range_m * pp.range_m;
  std::array<HalfPlane, kMaxLines> lines, scratch;
  std::array<double, kMaxNeighbours> near_d2;
  std::array<int, kMaxNeighbours> near_k;
  const Goals& goals = s.goals;
  for (int a = begin; a < end; ++a) {
    if (!senses_now(s, a)) continue;
    const size_t i = static_cast<size_t>(a);
    const Eigen::Vector2d p = s.position_m[i];
    // The velocities in the velocity obstacles are the plans (ORCA's "current velocity" is the
    // one last chosen; the legs realise it only over about a cycle, and planning against the
    // lagging actual motion would ask for the same small change again and again), the actual
    // motion before the first plan.
    const Eigen::Vector2d vi = planned_or_actual(s.planned_velocity_m_s[i], s.velocity_m_s[i]);
    const Eigen::Vector2d h = motion_direction(s, a);
    const double v_max = std::max(natural_pace_m_s(s, a, units_per_m), 1e-3);
    const double v_min = pp.stand ? 0.0 : nav.min_speed * v_max;

    // Preferred: toward the goal (a follower's: its leader) at the natural pace; straight on
    // without one, or while breaking an orbit (steer.h).
    Eigen::Vector2d to = h;
    const int leader = s.social.leader[i];
    Eigen::Vector2d target = p;
    if (leader >= 0)
      target = s.position_m[static_cast<size_t>(leader)];
    else if (goals.index[i] < goals.count[i] && !(s.time_s < goals.straight_until_s[i]))
      target = goals.current_m[i];
    if ((target - p).squaredNorm() > 1e-12) to = (target - p).normalized();
    // A goal inside the circle the legs walk at the full turn, more than the goal radius in,
    // cannot be reached by turning toward it (the avatar would circle it): walk straight on
    // until it can. The circle's radius is v_nat over the full turn's rate, with a quarter more
    // for the heading controller's lag (a goal just reachable in theory is circled in practice).
    if (leader < 0) {
      const double r_turn = 1.25 * v_max / nav.max_turn_rate_rad_s;
      const Eigen::Vector2d side = det(h, target - p) >= 0 ? Eigen::Vector2d(-h.y(), h.x()) : Eigen::Vector2d(h.y(), -h.x());
      if ((target - (p + r_turn * side)).norm() < r_turn - nav.goal_radius_m) to = h;
    }
    // The legs: the cone of directions within theta of h, and the slowest forward speed.
    const double c = std::cos(theta), sn = std::sin(theta);
    const Eigen::Vector2d left(c * h.x() - sn * h.y(), sn * h.x() + c * h.y());    // h turned by +theta
    const Eigen::Vector2d right(c * h.x() + sn * h.y(), -sn * h.x() + c * h.y());  // and by -theta
    // A goal outside the cone is preferred at its edge, at full pace: the legs turn toward it
    // (the velocity nearest the goal's own would be the slowest one straight ahead).
    if (to.dot(h) < c) to = det(h, to) >= 0 ? left : right;
    const Eigen::Vector2d preferred = v_max * to;

    size_t n = 0;
    lines[n++] = {Eigen::Vector2d::Zero(), -left};
    lines[n++] = {Eigen::Vector2d::Zero(), right};
    lines[n++] = {v_min * h, Eigen::Vector2d(h.y(), -h.x())};

    // Static obstacles within range (the first kMaxObstacles of the scenario's order).
    int obstacles_used = 0;
    for (const Obstacle& o : obstacles) {
      if (obstacles_used == kMaxObstacles) break;
      const Eigen::Vector2d d = o.center_m - p;
      const double reach = pp.range_m + o.radius_m;
      if (d.squaredNorm() > reach * reach) continue;
      lines[n++] = orca_half_plane(d, vi, Eigen::Vector2d::Zero(), o.radius_m + pp.radius_m, pp.obstacle_horizon_s,
                                   s.dt_s, 1.0);
      ++obstacles_used;
    }
    // Walls within range (the first kMaxWalls of the scenario's order), from their nearest points.
    int walls_used = 0;
    for (const Wall& w : walls) {
      if (walls_used == kMaxWalls) break;
      const Eigen::Vector2d d = nearest_point(w, p) - p;
      if (d.squaredNorm() > range2) continue;
      lines[n++] = wall_half_plane(d, pp.radius_m, pp.obstacle_horizon_s);
      // The legs walk along h for about a cycle before they follow a new direction: facing the
      // wall (h . n > 0), the speed along h is held to what closes in no faster,
      // v . h <= (|p| - R) / (tau h . n).
      const double dn = d.norm(), hn = dn > 1e-9 ? h.dot(d) / dn : 0.0;
      if (hn > kEps) {
        const double cap = (dn - pp.radius_m) / (pp.obstacle_horizon_s * hn);
        lines[n++] = {cap * h, Eigen::Vector2d(-h.y(), h.x())};
      }
      ++walls_used;
    }

    // The nearest neighbours within range, nearest first (ties in the grid's order).
    int count = 0;
    if (max_neighbours > 0)
      g.grid.for_each_neighbour_sorted(a, pp.range_m, [&](int, int k) {
        const double d2 = (g.grid.sorted_position(k) - p).squaredNorm();
        if (d2 > range2 || (count == max_neighbours && d2 >= near_d2[static_cast<size_t>(count - 1)])) return;
        int at = count < max_neighbours ? count++ : count - 1;
        while (at > 0 && near_d2[static_cast<size_t>(at - 1)] > d2) {
          near_d2[static_cast<size_t>(at)] = near_d2[static_cast<size_t>(at - 1)];
          near_k[static_cast<size_t>(at)] = near_k[static_cast<size_t>(at - 1)];
          --at;
        }
        near_d2[static_cast<size_t>(at)] = d2;
        near_k[static_cast<size_t>(at)] = k;
      });
    for (int q = 0; q < count; ++q) {
      const int k = near_k[static_cast<size_t>(q)];
      const size_t ks = static_cast<size_t>(k);
      const Eigen::Vector2d vj = g.sorted_planned_m_s.empty()
                                     ? g.sorted_velocity_m_s[ks]
                                     : planned_or_actual(g.sorted_planned_m_s[ks], g.sorted_velocity_m_s[ks]);
      lines[n++] = orca_half_plane(g.grid.sorted_position(k) - p, vi, vj, 2 * pp.radius_m, pp.horizon_s, s.dt_s,
                                   pp.responsibility);
    }

    // Keeping right: the preferred velocity turns right by keep_right_rad times the share of
    // the soft half-planes (up to three) it lies outside, less within two turning circles of
    // the goal (none at the goal radius: the avatar aims at its goal, not past it).
    Eigen::Vector2d want = preferred;
    if (pp.keep_right_rad > 0) {
      int blocked = 0;
      for (size_t q = kLegLines; q < n; ++q) blocked += det(lines[q].direction, preferred - lines[q].point) < 0;
      const double fade = std::clamp(((target - p).norm() - nav.goal_radius_m) / (2 * v_max / nav.max_turn_rate_rad_s),
                                     0.0, 1.0);
      const double r = pp.keep_right_rad * fade * std::min(1.0, blocked / 3.0), cr = std::cos(r), sr = std::sin(r);
      want = Eigen::Vector2d(cr * preferred.x() + sr * preferred.y(), -sr * preferred.x() + cr * preferred.y());
    }
    const Eigen::Vector2d v = best_velocity(std::span<const HalfPlane>(lines.data(), n), kLegLines, v_max, want,
                                            std::span<HalfPlane>(scratch.data(), scratch.size()));
    // Standing: a speed too short for a clean stride stands instead (PlannerParams::stand_below).
    const bool stands = pp.stand && v.norm() < pp.stand_below * v_max;
    s.planned_velocity_m_s[i] = stands ? Eigen::Vector2d::Zero() : v;
    s.sensed.speed[i] = stands ? 0.0 : std::clamp(v.norm() / v_max, pp.stand ? 0.0 : nav.min_speed, 1.0);
  }
}

}  // namespace synergy
