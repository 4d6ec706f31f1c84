// One call from a clip to what the learner needs: feet, contacts, gait cycles, signals, and
// each cycle resampled to N samples (paper section 2.1).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "mocap/clip.h"
#include "mocap/feet.h"
#include "mocap/foot_contact.h"
#include "mocap/gait.h"
#include "mocap/signals.h"
#include "mocap/style_label.h"

namespace synergy {

struct AnalysisOptions {
  std::string left_foot, right_foot;  // joint names; found by name when empty
  int samples = 100;                  // samples per resampled cycle
  bool close_loop = true;             // remove each cycle's end-start drift linearly
  ContactOptions contacts;
  StanceOptions stance;
  CycleOptions cycles;
};

struct ClipAnalysis {
  StyleLabel label;
  Feet feet;
  double hip_height = 0;  // median pelvis height above the lowest point of the figure (units)
  double walk_speed = 0;  // median horizontal pelvis speed, units/s
  // Stance and foot skate from the feet's own state (foot_contact.h), over the feet's joints
  // and End Sites; contact_fraction_* are its stance fractions.
  FootSkate foot_skate;
  double contact_fraction_left = 0, contact_fraction_right = 0;
  // The contacts and touch-downs the gait cycles were cut from: detect_contacts' (ankle low and
  // slow), or the stance above where that rule yields no accepted cycle (cycles_from_stance).
  std::vector<char> contact_left, contact_right;  // per frame
  std::vector<double> touchdowns_left, touchdowns_right;  // fractional frames
  bool cycles_from_stance = false;
  std::vector<GaitCycle> cycles;  // all candidates (left foot), accepted or not
  Signals signals;
  std::vector<Eigen::MatrixXd> cycle_samples;  // accepted cycles: samples x signals each
  Eigen::MatrixXd average_cycle;               // samples x signals (empty with no cycle)
  double period_mean_s = 0, period_sd_s = 0;   // over accepted cycles
  double frequency_hz = 0;                     // 1 / mean period
  double turn_deg_per_cycle = 0;               // mean heading change per accepted cycle

  int accepted_cycles() const { return static_cast<int>(cycle_samples.size()); }
};

// Analyses a clip. Gait cycles are cut between the touch-downs of detect_contacts (the ankle
// low and slower than half the walking speed), which times a touch-down where the ankle lands
// and is what every bundled style was learnt with. A foot that slides in stance never gets
// that slow, so where that rule yields no accepted cycle the cycles are cut between the
// touch-downs of the stance from the feet's own state (stance_touchdowns) instead. Throws AnalysisError when the feet cannot be found or the clip has fewer
// than 3 frames; a clip without a usable cycle is analysed (no cycle_samples) so callers can
// report why.
ClipAnalysis analyse_clip(const Clip& clip, const AnalysisOptions& options = {});

// A rough metres-per-unit factor from the hip height: the common unit (m, dm, cm, mm, inch,
// CMU's 0.45 inch) that makes a hip height between 0.6 and 1.3 m; 0 when none does.
double guess_metres_per_unit(double hip_height);

}  // namespace synergy
