#include "mocap/foot_contact.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "mocap/analysis.h"
#include "mocap/signals.h"

namespace synergy {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// True when `frames` frames last less than `seconds` (a hair of slack for 0.15 s at 120 Hz).
bool shorter(size_t frames, double dt, double seconds) {
  return static_cast<double>(frames) * dt < seconds - 1e-9;
}

// Fills the gaps in `c` that lie between stance runs and last less than `gap_s`, then clears
// the stance runs that last less than `run_s`.
void clean_runs(std::vector<char>& c, double dt, double gap_s, double run_s) {
  const size_t n = c.size();
  for (size_t i = 0; i < n;) {
    size_t j = i;
    while (j < n && c[j] == c[i]) ++j;
    if (!c[i] && i > 0 && j < n && shorter(j - i, dt, gap_s))
      std::fill(c.begin() + i, c.begin() + j, 1);
    i = j;
  }
  for (size_t i = 0; i < n;) {
    size_t j = i;
    while (j < n && c[j] == c[i]) ++j;
    if (c[i] && shorter(j - i, dt, run_s)) std::fill(c.begin() + i, c.begin() + j, 0);
    i = j;
  }
}

// What one foot's track gives before the floors are capped: per frame the lowest point, its
// height, whether it rests (vertical speed under the bound), whether it swings (forward relative
// to the pelvis), and the raw local floor.
struct FootState {
  std::vector<int> low;
  std::vector<double> height, floor;
  std::vector<char> resting, swinging;
};

// Per frame, the pelvis's velocity on the floor and its direction of travel (zero where it does
// not travel): what "swinging forward" is measured against. Empty without a pelvis track.
struct Travel {
  std::vector<Eigen::Vector2d> velocity, direction;
};

Travel travel_of(const std::vector<Eigen::Vector3d>& pelvis, int up, double dt, double min_speed,
                 const StanceOptions& o) {
  Travel t;
  const int n = static_cast<int>(pelvis.size());
  const int w = std::max(1, static_cast<int>(std::lround(o.travel_window_s / dt)));
  for (int f = 0; f < n; ++f) {
    auto displacement = [&](int a, int b) {
      return Eigen::Vector2d(ground_of(pelvis[static_cast<size_t>(b)], up) -
                             ground_of(pelvis[static_cast<size_t>(a)], up));
    };
    const int a = std::max(f - 1, 0), b = std::min(f + 1, n - 1), wa = std::max(f - w, 0),
              wb = std::min(f + w, n - 1);
    t.velocity.push_back(b > a ? Eigen::Vector2d(displacement(a, b) / ((b - a) * dt))
                               : Eigen::Vector2d::Zero());
    const Eigen::Vector2d d = wb > wa ? displacement(wa, wb) : Eigen::Vector2d::Zero();
    const bool travels = wb > wa && d.norm() / ((wb - wa) * dt) > min_speed;
    t.direction.push_back(travels ? Eigen::Vector2d(d.normalized()) : Eigen::Vector2d::Zero());
  }
  return t;
}

FootState foot_state(const FootTrack& t, const Travel& travel, int up, double dt, double max_vz,
                     double max_forward, const StanceOptions& o) {
  const int n = t.frames();
  FootState s;
  s.low.resize(static_cast<size_t>(n));
  s.height.resize(static_cast<size_t>(n));
  s.resting.resize(static_cast<size_t>(n));
  s.swinging.assign(static_cast<size_t>(n), 0);
  s.floor.assign(static_cast<size_t>(n), kNaN);
  for (int f = 0; f < n; ++f) {
    int low = 0;
    for (int k = 1; k < t.points; ++k)
      if (t.at(f, k)(up) < t.at(f, low)(up)) low = k;
    s.low[static_cast<size_t>(f)] = low;
    s.height[static_cast<size_t>(f)] = t.at(f, low)(up);
  }
  for (int f = 0; f < n; ++f) {
    const int a = std::max(f - 1, 0), b = std::min(f + 1, n - 1), k = s.low[static_cast<size_t>(f)];
    const double vz = b > a ? (t.at(b, k)(up) - t.at(a, k)(up)) / ((b - a) * dt) : 0;
    s.resting[static_cast<size_t>(f)] = std::abs(vz) < max_vz;
    if (!travel.direction.empty() && b > a) {
      const Eigen::Vector2d v =
          (ground_of(t.at(b, k), up) - ground_of(t.at(a, k), up)) / ((b - a) * dt);
      s.swinging[static_cast<size_t>(f)] =
          (v - travel.velocity[static_cast<size_t>(f)])
              .dot(travel.direction[static_cast<size_t>(f)]) > max_forward;
    }
  }
  const int half = static_cast<int>(std::floor(o.floor_window_s / dt + 1e-9));
  std::vector<double> window;
  for (int f = 0; f < n; ++f) {
    window.clear();
    for (int g = std::max(f - half, 0); g <= std::min(f + half, n - 1); ++g)
      if (s.resting[static_cast<size_t>(g)]) window.push_back(s.height[static_cast<size_t>(g)]);
    if (window.empty()) continue;
    const auto q = window.begin() + static_cast<std::ptrdiff_t>(
                                        o.floor_quantile * static_cast<double>(window.size() - 1));
    std::nth_element(window.begin(), q, window.end());
    s.floor[static_cast<size_t>(f)] = *q;
  }
  return s;
}

std::string number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

}  // namespace

FootSkate measure_foot_skate(const FootTrack& left, const FootTrack& right,
                             const std::vector<Eigen::Vector3d>& pelvis, double hip_height, int up,
                             double dt, const StanceOptions& o) {
  if (left.points <= 0 || right.points <= 0)
    throw std::invalid_argument("measure_foot_skate: expected at least one point per foot, found " +
                                std::to_string(left.points) + " and " +
                                std::to_string(right.points));
  if (left.frames() != right.frames())
    throw std::invalid_argument("measure_foot_skate: expected tracks of the same length, found " +
                                std::to_string(left.frames()) + " and " +
                                std::to_string(right.frames()) + " frames");
  const int n = left.frames();
  if (!pelvis.empty() && static_cast<int>(pelvis.size()) != n)
    throw std::invalid_argument("measure_foot_skate: expected a pelvis track of " +
                                std::to_string(n) + " frames, found " +
                                std::to_string(pelvis.size()));
  FootSkate out;
  for (int side = 0; side < 2; ++side) {
    out.stance[side].assign(static_cast<size_t>(n), 0);
    out.clearance[side].assign(static_cast<size_t>(n), kNaN);
  }
  if (!(hip_height > 0) || !std::isfinite(hip_height)) {
    out.reason =
        "no hip height to scale the contact thresholds by (found " + number(hip_height) + ")";
    return out;
  }
  if (!(dt > 0)) {
    out.reason = "no frame time (found " + number(dt) + " s)";
    return out;
  }
  const double band = o.floor_band * hip_height;
  const Travel travel = travel_of(pelvis, up, dt, o.min_travel_speed * hip_height, o);
  const double max_vz = o.max_vertical_speed * hip_height,
               max_forward = o.max_forward_speed * hip_height;
  const std::array<FootState, 2> s{foot_state(left, travel, up, dt, max_vz, max_forward, o),
                                   foot_state(right, travel, up, dt, max_vz, max_forward, o)};
  const std::array<const FootTrack*, 2> track{&left, &right};
  double sum = 0;
  for (int side = 0; side < 2; ++side) {
    const FootState& me = s[side];
    const FootState& other = s[1 - side];
    std::vector<char>& c = out.stance[side];
    for (size_t f = 0; f < static_cast<size_t>(n); ++f) {
      double floor = me.floor[f];
      if (std::isfinite(other.floor[f])) floor = std::min(floor, other.floor[f] + band);
      if (!std::isfinite(floor)) continue;
      out.clearance[side][f] = me.height[f] - floor;
      c[f] = me.resting[f] && !me.swinging[f] && out.clearance[side][f] <= band;
    }
    clean_runs(c, dt, o.fill_gap_s, o.min_run_s);
    out.stance_fraction[side] =
        n > 0 ? static_cast<double>(std::count(c.begin(), c.end(), 1)) / n : 0;
    for (int f = 1; f < n; ++f) {
      if (!c[static_cast<size_t>(f)] || !c[static_cast<size_t>(f - 1)]) continue;
      const int k = me.low[static_cast<size_t>(f - 1)];
      sum +=
          (ground_of(track[side]->at(f, k), up) - ground_of(track[side]->at(f - 1, k), up)).norm() /
          dt;
      ++out.stance_steps;
    }
  }
  if (out.stance_steps == 0) {
    out.reason = "no stance: neither foot's lowest point rests within " + number(o.floor_band) +
                 " hip heights (" + number(band) + " units) of its floor for " +
                 number(o.min_run_s) + " s";
    return out;
  }
  out.skate_units_s = sum / out.stance_steps;
  const double m = guess_metres_per_unit(hip_height);
  if (m > 0)
    out.skate_cm_s = *out.skate_units_s * 100 * m;
  else
    out.reason = "no unit scale: a hip height of " + number(hip_height) +
                 " units is 0.6-1.3 m in none of m, dm, cm, mm, inches, 0.45 inches";
  return out;
}

std::vector<double> stance_touchdowns(const FootSkate& skate, int side, double hip_height,
                                      const StanceOptions& o) {
  const std::vector<char>& c = skate.stance.at(static_cast<size_t>(side));
  const std::vector<double>& h = skate.clearance.at(static_cast<size_t>(side));
  const double band = o.floor_band * hip_height;
  std::vector<double> out;
  for (size_t f = 1; f < c.size(); ++f) {
    if (!c[f] || c[f - 1]) continue;
    double t = static_cast<double>(f);
    const double h0 = h[f - 1], h1 = h[f];
    if (std::isfinite(h0) && std::isfinite(h1) && h0 > band && h1 <= band)
      t = static_cast<double>(f - 1) + (h0 - band) / (h0 - h1);
    out.push_back(t);
  }
  return out;
}

std::array<FootTrack, 2> clip_foot_tracks(const Clip& clip, const Feet& feet,
                                          const std::vector<Eigen::Vector3d>& positions,
                                          const std::vector<Eigen::Quaterniond>& orientations) {
  const int nj = clip.joint_count(), nf = clip.frame_count();
  std::array<FootTrack, 2> out;
  for (int side = 0; side < 2; ++side) {
    const int foot = side == 0 ? feet.left : feet.right;
    // The foot joint and the joints below it (parents precede children), each with its End Site.
    std::vector<char> below(static_cast<size_t>(nj), 0);
    std::vector<std::pair<int, const Eigen::Vector3d*>> points;  // joint, End Site or null
    for (int j = 0; j < nj; ++j) {
      const Joint& joint = clip.skeleton.joints[static_cast<size_t>(j)];
      below[static_cast<size_t>(j)] =
          j == foot || (joint.parent >= 0 && below[static_cast<size_t>(joint.parent)]);
      if (!below[static_cast<size_t>(j)]) continue;
      points.emplace_back(j, nullptr);
      if (joint.end_site && joint.end_site->squaredNorm() > 1e-12)
        points.emplace_back(j, &*joint.end_site);
    }
    FootTrack& t = out[side];
    t.points = static_cast<int>(points.size());
    t.positions.reserve(static_cast<size_t>(nf) * points.size());
    for (int f = 0; f < nf; ++f)
      for (const auto& [j, site] : points) {
        const size_t i = static_cast<size_t>(f) * static_cast<size_t>(nj) + static_cast<size_t>(j);
        t.positions.push_back(site ? Eigen::Vector3d(positions[i] + orientations[i] * *site)
                                   : positions[i]);
      }
  }
  return out;
}

}  // namespace synergy
