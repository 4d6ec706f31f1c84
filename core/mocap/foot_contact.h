// Foot contact from the foot's own state, and foot skate: one rule for captures (analyse_clip,
// synergy info) and synthesized walks (synergy evaluate), fed per-frame point positions only.
//
// A foot is in stance when its lowest point is on the floor, not moving up or down, and not
// swinging: within `floor_band` hip heights of its local floor, its vertical speed below
// `max_vertical_speed` hip heights per second, and not moving forward relative to the pelvis
// (along the pelvis's direction of travel). How fast it moves over the floor does not enter,
// so a foot that slides with the body, at any speed and in any direction, is still in contact
// and its slide is measured; a swinging foot that skims the floor (a shuffle, a synthesized
// leg that barely lifts) moves forward relative to the pelvis and is not. The local floor of a
// foot at a frame is the lower quartile of the heights of its lowest point over the frames
// within +-`floor_window_s` where it rests (vertical speed below the same bound), and never
// more than the other foot's local floor + `floor_band` (a foot that never comes down does not
// lift its floor). Gaps in stance shorter than `fill_gap_s` are filled, then runs shorter than
// `min_run_s` dropped. Every threshold is in hip heights: the rule is the same in any unit and
// for any figure size.
//
// Foot skate is the mean horizontal speed of the held point over the stance frames of both
// feet: per pair of successive stance frames, the point that was lowest in the first, followed
// to the second (a foot rolling from heel to toe changes the held point, it does not slide).
// It is reported in cm/s through the hip height's unit guess (guess_metres_per_unit); without
// stance, or without a unit that makes the hip height human, there is no figure and a reason
// says why — never 0.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "mocap/clip.h"
#include "mocap/feet.h"

namespace synergy {

// The world positions of the points of one foot that can touch the floor, the same points in
// every frame: positions[frame * points + k].
struct FootTrack {
  int points = 0;
  std::vector<Eigen::Vector3d> positions;

  int frames() const { return points > 0 ? static_cast<int>(positions.size()) / points : 0; }
  const Eigen::Vector3d& at(int frame, int k) const {
    return positions[static_cast<size_t>(frame) * static_cast<size_t>(points) +
                     static_cast<size_t>(k)];
  }
};

struct StanceOptions {
  double floor_band = 0.02;         // hip heights above the local floor
  double max_vertical_speed = 0.3;  // hip heights per second
  // Swinging: moving forward relative to the pelvis faster than this (hip heights per second),
  // "forward" being the pelvis's direction of travel over +-`travel_window_s` where it travels
  // faster than `min_travel_speed` (hip heights per second); nowhere else.
  double max_forward_speed = 0;
  double travel_window_s = 0.5;
  double min_travel_speed = 0.1;
  double floor_window_s = 1.0;   // the local floor is taken over +- this
  double floor_quantile = 0.25;  // of the resting heights in the window
  double fill_gap_s = 0.06;      // shorter gaps in stance are filled
  double min_run_s = 0.15;       // shorter stance runs are dropped
};

struct FootSkate {
  // Per foot (0 left, 1 right), per frame: in stance, and the height of the foot's lowest point
  // above its local floor (units; NaN where the window holds no resting frame).
  std::array<std::vector<char>, 2> stance;
  std::array<std::vector<double>, 2> clearance;
  std::array<double, 2> stance_fraction{0, 0};
  int stance_steps = 0;  // pairs of successive stance frames measured, both feet
  // Mean horizontal speed of the held point over them: units/s (empty without stance) and cm/s
  // (empty also without a unit scale); `reason` says why one is empty.
  std::optional<double> skate_units_s, skate_cm_s;
  std::string reason;
};

// Stance and skate of two feet (tracks of the same frame count), with the pelvis's world
// position per frame (empty: no swing test, for a figure without one). `hip_height` (units)
// sets the thresholds and the unit guess; `up_axis` is the vertical axis (0, 1, 2). Throws
// std::invalid_argument when the tracks have different frame counts or a track has no point.
FootSkate measure_foot_skate(const FootTrack& left, const FootTrack& right,
                             const std::vector<Eigen::Vector3d>& pelvis, double hip_height,
                             int up_axis, double frame_time_s, const StanceOptions& options = {});

// Touch-down times (fractional frames) of one foot's stance: the first frame of each stance
// run, moved back to where the foot's lowest point came down through the top of the floor band.
std::vector<double> stance_touchdowns(const FootSkate& skate, int side, double hip_height,
                                      const StanceOptions& options = {});

// The tracks of a clip's feet: per foot the foot joint, the joints below it and their End Sites
// (non-zero ones), from the clip's world joint positions and orientations (frame * joints +
// joint, as analyse_clip computes them).
std::array<FootTrack, 2> clip_foot_tracks(const Clip& clip, const Feet& feet,
                                          const std::vector<Eigen::Vector3d>& positions,
                                          const std::vector<Eigen::Quaterniond>& orientations);

}  // namespace synergy
