// Trials for learning: one averaged gait cycle per style, on a common joint-angle reference.
//
// The foundation's signals are deviations from each clip's own mean rotation. For a data set,
// every joint gets one reference rotation (the mean of the styles' mean rotations), and every
// style's cycles are re-expressed against it: v_ref(t) = log(q_ref^-1 q(t)). The mean of v_ref
// over a style's cycle is that style's mean joint angle m_i^s (its posture); the mean-free part
// is what the sources explain (paper eq. 1 and 7). The pelvis height signal is divided by the
// trial's hip height, so it is dimensionless (about 1) and comparable across actors.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "mocap/analysis.h"
#include "mocap/clip.h"

namespace synergy {

struct Trial {
  std::string name;                  // style label
  std::vector<std::string> files;    // the clips averaged into it
  Eigen::MatrixXd cycle;             // N x I: averaged cycle against the reference (with means)
  std::vector<Eigen::MatrixXd> cycles;  // every accepted cycle, N x I each
  double frequency_hz = 0;           // 1 / mean period over all its cycles
  double speed = 0;                  // mean walking speed, units/s
  double turn_deg_per_cycle = 0;     // mean heading change per cycle (positive: left, Y up)
  double hip_height = 0;             // units
  double travel_deg = 0;             // direction of travel relative to the heading: 0, or 180 backwards
};

struct TrialSet {
  Skeleton skeleton;                 // of the first clip (all clips share its joint names)
  std::string units;
  int up_axis = 1;
  double frame_time_s = 0;
  int pelvis = -1;                   // joint index
  Feet feet;
  std::vector<int> joints;           // rotating joints (signals 3k..3k+2 belong to joints[k])
  std::vector<std::string> signal_names;
  std::vector<Eigen::Quaterniond> reference_rotations;  // per rotating joint
  std::vector<Trial> trials;

  int signal_count() const { return static_cast<int>(signal_names.size()); }
  int sample_count() const { return trials.empty() ? 0 : static_cast<int>(trials[0].cycle.rows()); }
};

struct LabelledClip {
  Clip clip;
  ClipAnalysis analysis;
  std::string label;  // style label (analysis.label.label unless the user renamed it)
};

// Groups clips by label (clips with the same label are averaged into one trial, in order of
// first appearance) and expresses their cycles against common reference rotations.
// Throws AnalysisError naming the file when a clip has no accepted cycle, when skeletons differ
// in joint names or hierarchy, or when clips were analysed with different sample counts.
// With `reference`, the signals are expressed against those rotations (e.g. a model's) instead of
// the clips' own mean.
TrialSet build_trials(const std::vector<LabelledClip>& clips,
                      const std::vector<Eigen::Quaterniond>* reference = nullptr);

// The mean-free averaged cycles of all trials (for demixing), and the per-style means.
std::vector<Eigen::MatrixXd> trial_cycles(const TrialSet& set);
std::vector<Eigen::MatrixXd> all_cycles(const TrialSet& set);  // every cycle of every trial
Eigen::VectorXd trial_mean(const Trial& trial);                 // I

}  // namespace synergy
