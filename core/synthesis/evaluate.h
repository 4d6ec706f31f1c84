// How faithful the synthesized walk is to the capture, per style (the synthesis issue's metrics).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "model/model.h"
#include "synergy/trials.h"
#include "synthesis/synthesis.h"

namespace synergy {

struct StyleEvaluation {
  std::string name;
  double model_vaf = 0;        // eq. 1 model (the model's weights and means) vs the averaged cycle
  double synthesis_vaf = 0;    // one cycle from oscillators + SVR maps vs the same
  double synthesis_vaf_table = 0;  // the same with the tabulated maps (the crowd runtime's)
  double svr_rms_max = 0;      // worst map residual, relative to the source SD
  double speed_ratio = 0;      // synthesized / captured walking speed, both per hip height
  double turn_deg_per_cycle = 0;           // of the synthesized walk (positive: left)
  double reference_turn_deg_per_cycle = 0; // of the capture
  // Direction of travel relative to the way the figure faces (facing_heading, mocap/signals.h:
  // from the hips), degrees, positive to the left, 180 backwards: the pelvis's displacement over
  // each gait cycle against the mean facing over the cycle, averaged weighted by the
  // displacement. Of the synthesized walk and of the clips (over their accepted cycles); empty
  // where it cannot be measured (no hips: hip_joints; no displacement).
  std::optional<double> direction_deg, reference_direction_deg;
  // Foot skate (measure_foot_skate, mocap/foot_contact.h): the mean horizontal speed of a
  // foot's held point in stance, of the synthesized walk over the model's contact points
  // (FootContacts) and of the clips (their mean, each over its feet's joints and End Sites).
  // Empty when it cannot be measured (no stance, no unit scale), with the reason.
  std::optional<double> foot_skate_cm_s, reference_foot_skate_cm_s;
  std::string foot_skate_reason, reference_foot_skate_reason;
  // The captured averaged cycle propagated as the synthesis is: what the propagation rule makes
  // of the capture itself (speed per captured speed, and turn).
  double captured_cycle_speed_ratio = 0;
  double captured_cycle_turn_deg_per_cycle = 0;
  // The two cycles synthesis_vaf compares (N x I, with means): for a VAF pooled over styles.
  Eigen::MatrixXd captured_cycle, synthesized_cycle;
};

// Evaluates the trial `trial` of `set` (built against the model's reference rotations) with the
// model's style of the same name. `clips` are the clips the set was built from (for the
// captured foot skate). Throws std::invalid_argument when the model has no such style.
StyleEvaluation evaluate_style(const Model& model, const TrialSet& set, int trial,
                               const std::vector<LabelledClip>& clips,
                               const DriveParameters& drive = {});

// A captured style next to its model (paper eq. 1): the averaged cycle of the clips, expressed
// against the model's reference rotations, and the model's reconstruction of the same style.
struct CycleComparison {
  std::string style;
  Eigen::MatrixXd captured;  // N x I, with means
  Eigen::MatrixXd model;     // N x I, m_i + sum_j w_ij s_j(t - tau_ij)
  double vaf = 0;            // model vs captured
  double period_s = 0;       // of the capture
};

// Throws std::invalid_argument when the model has no style of the clips' label or its shape does
// not match, AnalysisError as build_trials does.
CycleComparison compare_cycle(const Model& model, const std::vector<LabelledClip>& clips);

// One capture file beside a model, whether or not the model learned it (the studio's Data tab
// and synergy render --compare): `cycle` its averaged gait cycle against the model's reference
// rotations, with the model's style of the clip's label as `cycle.model` and its VAF (NaN and an
// empty `model` when the model has no such style); `fit` the model's sources and delays fitted
// to the cycle (fit_style_onto). `label`: the style label (empty: from the file name). Throws
// FileError/AnalysisError naming the file (unreadable, no gait cycle) and std::invalid_argument
// when the clip's skeleton does not give the model's signals.
struct ClipComparison {
  CycleComparison cycle;
  StyleFit fit;
};
ClipComparison compare_clip(const Model& model, const std::string& path, const std::string& label = {});

}  // namespace synergy
