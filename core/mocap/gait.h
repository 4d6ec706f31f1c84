// Ground contacts and gait cycles.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "mocap/clip.h"

namespace synergy {

struct ContactOptions {
  // A foot is in contact when its height is within this fraction of its height range
  // (5th..95th percentile) above its floor level (5th percentile) ...
  double height_fraction = 0.25;
  // ... and its horizontal speed is below this fraction of the median walking speed.
  double speed_fraction = 0.5;
  // Contact runs and gaps shorter than this are removed (seconds).
  double min_run_s = 0.06;
};

// Contact flags of one foot per frame, from its world positions (one per frame): low, and
// slower than half the walking speed. This times the touch-downs the gait cycles are cut
// between (analyse_clip). A foot that slides in stance is never that slow, so contact and foot
// skate are measured from the foot's own state instead (measure_foot_skate, foot_contact.h).
// `walk_speed` is the median horizontal pelvis speed (units/s); at walk_speed ~ 0 (walking in
// place) only the height criterion is used.
std::vector<char> detect_contacts(const std::vector<Eigen::Vector3d>& foot, int up_axis,
                                  double frame_time_s, double walk_speed,
                                  const ContactOptions& options = {});

// Touch-down times (fractional frames) of a contact track: the first frame of each contact
// run, moved back to where the foot height crossed the contact threshold.
std::vector<double> touchdowns(const std::vector<char>& contact,
                               const std::vector<Eigen::Vector3d>& foot, int up_axis,
                               const ContactOptions& options = {});

struct CycleOptions {
  double min_period_s = 0.4, max_period_s = 3.0;
  double max_period_deviation = 0.25;  // relative to the median period
  double min_speed_fraction = 0.6;     // of the median cycle speed (rejects starts/stops)
};

struct GaitCycle {
  double start = 0, end = 0;  // fractional frames: successive touch-downs of one foot
  double speed = 0;           // mean horizontal pelvis speed over the cycle, units/s
  bool accepted = false;
  std::string rejected_because;  // empty when accepted
  double period_s(double frame_time_s) const { return (end - start) * frame_time_s; }
};

// Cycles between successive touch-downs of `reference`; a cycle is rejected when the other
// foot does not touch down exactly once inside it, when its period is out of range or far from
// the median, or when it is much slower than the others (a start or a stop).
std::vector<GaitCycle> cut_cycles(const std::vector<double>& reference_touchdowns,
                                  const std::vector<double>& other_touchdowns,
                                  const std::vector<Eigen::Vector2d>& pelvis_ground,
                                  double frame_time_s, const CycleOptions& options = {});

// Resamples frames [start, end) of `signals` (frames x signals) to `samples` points at
// start + k (end - start) / samples, linear in time. With `close_loop`, the difference between
// the values at end and at start is removed linearly, so that the cycle is exactly periodic.
Eigen::MatrixXd resample_cycle(const Eigen::MatrixXd& signals, double start, double end,
                               int samples, bool close_loop = true);

}  // namespace synergy
