#include "synthesis/evaluate.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "mocap/kinematics.h"
#include "mocap/signals.h"
#include "synergy/anechoic.h"
#include "synergy/vaf.h"
#include "synthesis/propagation.h"

namespace synergy {

namespace {

// Centimetres per unit, from the hip height (0 when no common unit fits).
double cm_per_unit(double hip_height) { return 100 * guess_metres_per_unit(hip_height); }

// Mean horizontal speed of each foot over the frames it is in contact, in units/s.
double captured_skate(const LabelledClip& c) {
  const auto pos = joint_positions(c.clip);
  const int n = c.clip.joint_count(), up = c.clip.up_axis;
  double sum = 0;
  int count = 0;
  for (auto [foot, contact] : {std::pair{c.analysis.feet.left, &c.analysis.contact_left},
                               std::pair{c.analysis.feet.right, &c.analysis.contact_right}}) {
    for (int f = 1; f < c.clip.frame_count(); ++f) {
      if (!(*contact)[f] || !(*contact)[f - 1]) continue;
      const Eigen::Vector2d a = ground_of(pos[static_cast<size_t>(f - 1) * n + foot], up);
      const Eigen::Vector2d b = ground_of(pos[static_cast<size_t>(f) * n + foot], up);
      sum += (b - a).norm() / c.clip.frame_time_s;
      ++count;
    }
  }
  return count ? sum / count : 0;
}

// The model's style of the trial's name, checked against the trial's shape.
int style_of_trial(const Model& m, const Trial& trial) {
  const int s = m.find_style(trial.name);
  if (s < 0) throw std::invalid_argument("the model has no style '" + trial.name + "'");
  if (trial.cycle.rows() != m.sample_count() || trial.cycle.cols() != m.signal_count())
    throw std::invalid_argument(trial.name + ": the clips' cycles do not match the model's shape");
  return s;
}

// Eq. 1: the model's cycle of style s, m_i + sum_j w_ij s_j(t - tau_ij) (N x I).
Eigen::MatrixXd model_cycle(const Model& m, int s) {
  AnechoicFit fit;
  fit.sources = m.sources;
  fit.delays = m.delays;
  fit.weights = {m.styles[static_cast<size_t>(s)].weights};
  return reconstruct(fit)[0].rowwise() + m.styles[static_cast<size_t>(s)].means.transpose();
}

}  // namespace

StyleEvaluation evaluate_style(const Model& m, const TrialSet& set, int t,
                               const std::vector<LabelledClip>& clips, const DriveParameters& drive) {
  const Trial& trial = set.trials.at(static_cast<size_t>(t));
  const int s = style_of_trial(m, trial);
  StyleEvaluation e;
  e.name = trial.name;
  const int N = m.sample_count(), I = m.signal_count();

  e.model_vaf = vaf({trial.cycle}, {model_cycle(m, s)});

  // Synthesis: oscillators on their cycles, 2 cycles to settle, one sampled, 4 propagated.
  const StyleMix mix = style_mix(m, s, drive);
  const std::vector<PhaseMaps> maps = train_maps(m, mix, drive);
  for (const auto& p : maps) e.svr_rms_max = std::max(e.svr_rms_max, p.residual_rms().maxCoeff());
  std::vector<OscState> st;
  for (const auto& p : maps) st.push_back(p.cycle_state(0, mix.omega0));
  const double period = 1.0 / m.styles[s].frequency_hz;
  const int sub = 12;
  const double dt = period / (N * sub);
  const VdpParams osc{drive.lambda, drive.k, mix.omega0};
  Eigen::VectorXd x(I);
  Eigen::VectorXd xt(I);
  Eigen::MatrixXd scratch, scratch_t, synth(N, I), synth_t(N, I);
  Clip clip;
  clip.skeleton = m.skeleton;
  clip.up_axis = m.up_axis;
  clip.frame_time_s = dt * sub;
  clip.resize(1);
  PropagationState ps;
  Pose pose;
  const int cycles = 6, settle = 2;
  Eigen::Vector2d last_foot(0, 0), cycle_start(0, 0);
  double start_heading = 0, skate = 0, path = 0;
  int skate_n = 0, last_stance = -1;
  for (int c = 0; c < cycles; ++c)
    for (int k = 0; k < N; ++k) {
      joint_signals(maps, mix, st, x, scratch);
      if (c == settle) {
        synth.row(k) = x.transpose();
        joint_signals_table(maps, mix, st, xt, scratch_t);
        synth_t.row(k) = xt.transpose();
      }
      propagate_frame(m, x, ps, clip, 0, pose);
      if (c == settle && k == 0) start_heading = ps.heading_rad;
      // Walked distance: the sum of whole-cycle displacements (a curved path's arc, without
      // the sway within a cycle).
      if (k == 0) {
        if (c > settle) path += (ps.ground - cycle_start).norm();
        cycle_start = ps.ground;
      }
      const Eigen::Vector2d foot = ground_of(pose.positions[ps.stance], m.up_axis);
      if (c >= settle && ps.stance == last_stance) {
        skate += (foot - last_foot).norm() / (dt * sub);
        ++skate_n;
      }
      last_foot = foot;
      last_stance = ps.stance;
      for (int n = 0; n < sub; ++n)
        for (auto& o : st) o = step_vdp(o, osc, dt);
    }
  e.synthesis_vaf = vaf({trial.cycle}, {synth});
  e.synthesis_vaf_table = vaf({trial.cycle}, {synth_t});
  path += (ps.ground - cycle_start).norm();  // the last cycle (one frame short)
  const double secs = (cycles - settle) * period;
  const double speed = path / secs;
  e.speed_ratio = trial.speed > 0 ? (speed / m.hip_height) / (trial.speed / trial.hip_height) : 0;
  e.turn_deg_per_cycle = (ps.heading_rad - start_heading) * 180 / std::numbers::pi / (cycles - settle);
  e.reference_turn_deg_per_cycle = trial.turn_deg_per_cycle;
  e.foot_skate_cm_s = (skate_n ? skate / skate_n : 0) * cm_per_unit(m.hip_height);
  double ref = 0;
  int ref_n = 0;
  for (const auto& c : clips)
    if (c.label == trial.name) {
      ref += captured_skate(c) * cm_per_unit(c.analysis.hip_height);
      ++ref_n;
    }
  e.reference_foot_skate_cm_s = ref_n ? ref / ref_n : 0;
  return e;
}

CycleComparison compare_cycle(const Model& m, const std::vector<LabelledClip>& clips) {
  const TrialSet set = build_trials(clips, &m.reference_rotations);
  if (set.trials.empty()) throw std::invalid_argument("no clips to compare");
  const Trial& trial = set.trials.front();
  const int s = style_of_trial(m, trial);
  CycleComparison out;
  out.style = trial.name;
  out.captured = trial.cycle;
  out.model = model_cycle(m, s);
  out.vaf = vaf({out.captured}, {out.model});
  out.period_s = trial.frequency_hz > 0 ? 1.0 / trial.frequency_hz : 1.0;
  return out;
}

}  // namespace synergy
