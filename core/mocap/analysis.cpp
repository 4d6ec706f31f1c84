#include "mocap/analysis.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "mocap/error.h"
#include "mocap/kinematics.h"

namespace synergy {

namespace {

double median_of(std::vector<double> v) {
  if (v.empty()) return 0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

double guess_metres_per_unit(double hip_height) {
  for (double m : {1.0, 0.1, 0.01, 0.001, 0.0254, 0.0254 / 0.45}) {
    const double h = hip_height * m;
    if (h >= 0.6 && h <= 1.3) return m;
  }
  return 0;
}

ClipAnalysis analyse_clip(const Clip& clip, const AnalysisOptions& o) {
  if (clip.frame_count() < 3)
    throw AnalysisError(clip.source + ": " + std::to_string(clip.frame_count()) +
                        " frames; at least 3 are needed to find gait cycles");
  ClipAnalysis a;
  a.label = style_label_from_path(clip.source);
  a.feet = find_feet(clip.skeleton, o.left_foot, o.right_foot);

  const int nf = clip.frame_count(), nj = clip.joint_count(), up = clip.up_axis;
  const double dt = clip.frame_time_s;
  std::vector<Eigen::Vector3d> positions(static_cast<size_t>(nf) * nj);
  std::vector<Eigen::Quaterniond> orientations(positions.size());
  std::vector<double> lowest(static_cast<size_t>(nf));
  Pose pose;
  for (int f = 0; f < nf; ++f) {
    forward_kinematics(clip, f, pose);
    double low = pose.positions[0](up);
    for (int j = 0; j < nj; ++j) {
      positions[static_cast<size_t>(f) * nj + j] = pose.positions[j];
      orientations[static_cast<size_t>(f) * nj + j] = pose.orientations[j];
      low = std::min({low, pose.positions[j](up), end_site_position(clip, pose, j)(up)});
    }
    lowest[f] = low;
  }
  auto track = [&](int j) {
    std::vector<Eigen::Vector3d> t(static_cast<size_t>(nf));
    for (int f = 0; f < nf; ++f) t[f] = positions[static_cast<size_t>(f) * nj + j];
    return t;
  };

  const int pelvis = find_pelvis(clip);
  const std::vector<Eigen::Vector3d> pelvis_track = track(pelvis);
  std::vector<double> heights, speeds;
  std::vector<Eigen::Vector2d> ground(static_cast<size_t>(nf));
  for (int f = 0; f < nf; ++f) {
    heights.push_back(pelvis_track[f](up) - lowest[f]);
    ground[f] = ground_of(pelvis_track[f], up);
    if (f > 0) speeds.push_back((ground[f] - ground[f - 1]).norm() / dt);
  }
  a.hip_height = median_of(heights);
  a.walk_speed = median_of(speeds);

  const auto left = track(a.feet.left), right = track(a.feet.right);
  a.contact_left = detect_contacts(left, up, dt, a.walk_speed, o.contacts);
  a.contact_right = detect_contacts(right, up, dt, a.walk_speed, o.contacts);
  a.touchdowns_left = touchdowns(a.contact_left, left, up, o.contacts);
  a.touchdowns_right = touchdowns(a.contact_right, right, up, o.contacts);
  a.cycles = cut_cycles(a.touchdowns_left, a.touchdowns_right, ground, dt, o.cycles);

  const auto feet = clip_foot_tracks(clip, a.feet, positions, orientations);
  a.foot_skate = measure_foot_skate(feet[0], feet[1], pelvis_track, a.hip_height, up, dt, o.stance);
  a.contact_fraction_left = a.foot_skate.stance_fraction[0];
  a.contact_fraction_right = a.foot_skate.stance_fraction[1];
  auto accepted = [](const std::vector<GaitCycle>& cs) {
    return std::count_if(cs.begin(), cs.end(), [](const GaitCycle& c) { return c.accepted; });
  };
  if (accepted(a.cycles) == 0) {
    // A sliding foot: cut the cycles from the stance instead (see analysis.h).
    std::vector<double> l = stance_touchdowns(a.foot_skate, 0, a.hip_height, o.stance);
    std::vector<double> r = stance_touchdowns(a.foot_skate, 1, a.hip_height, o.stance);
    std::vector<GaitCycle> cycles = cut_cycles(l, r, ground, dt, o.cycles);
    if (accepted(cycles) > 0) {
      a.contact_left = a.foot_skate.stance[0];
      a.contact_right = a.foot_skate.stance[1];
      a.touchdowns_left = std::move(l);
      a.touchdowns_right = std::move(r);
      a.cycles = std::move(cycles);
      a.cycles_from_stance = true;
    }
  }

  // Means over the frames of accepted cycles (starts and stops would bias them).
  std::vector<int> mean_frames;
  std::vector<double> periods;
  for (const auto& c : a.cycles) {
    if (!c.accepted) continue;
    periods.push_back(c.period_s(dt));
    for (int f = static_cast<int>(std::ceil(c.start)); f < c.end && f < nf; ++f) {
      if (mean_frames.empty() || mean_frames.back() < f) mean_frames.push_back(f);
    }
  }
  const double window = periods.empty() ? 1.0 / dt : median_of(periods) / dt;
  a.signals = extract_signals(clip, positions, orientations, window, a.feet, mean_frames);

  for (const auto& c : a.cycles)
    if (c.accepted)
      a.cycle_samples.push_back(
          resample_cycle(a.signals.values, c.start, c.end, o.samples, o.close_loop));
  if (!periods.empty()) {
    double sum = 0, sq = 0, turn_sum = 0;
    for (double p : periods) sum += p;
    a.period_mean_s = sum / static_cast<double>(periods.size());
    for (double p : periods) sq += (p - a.period_mean_s) * (p - a.period_mean_s);
    a.period_sd_s = periods.size() > 1 ? std::sqrt(sq / static_cast<double>(periods.size() - 1)) : 0;
    a.frequency_hz = 1.0 / a.period_mean_s;
    auto heading_at = [&](double t) {
      const int f = std::clamp(static_cast<int>(std::floor(t)), 0, nf - 2);
      const double u = t - f;
      return (1 - u) * a.signals.heading_rad[f] + u * a.signals.heading_rad[f + 1];
    };
    for (const auto& c : a.cycles)
      if (c.accepted) turn_sum += heading_at(c.end) - heading_at(c.start);
    a.turn_deg_per_cycle = turn_sum / static_cast<double>(periods.size()) * 180.0 / std::numbers::pi;
  }
  if (!a.cycle_samples.empty()) {
    a.average_cycle = Eigen::MatrixXd::Zero(o.samples, a.signals.signal_count());
    for (const auto& c : a.cycle_samples) a.average_cycle += c;
    a.average_cycle /= static_cast<double>(a.cycle_samples.size());
  }
  return a;
}

}  // namespace synergy
