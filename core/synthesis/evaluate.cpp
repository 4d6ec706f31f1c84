#include "synthesis/evaluate.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "mocap/foot_contact.h"
#include "mocap/kinematics.h"
#include "mocap/signals.h"
#include "synergy/learn.h"
#include "synergy/vaf.h"
#include "synthesis/propagation.h"

namespace synergy {

namespace {

// The tracks of a figure's feet over `poses`: each foot's contact points (FootContacts), the
// heel below the ankle among them.
std::array<FootTrack, 2> foot_tracks(const FootContacts& fc, const std::vector<Pose>& poses) {
  std::array<FootTrack, 2> out;
  for (int side = 0; side < 2; ++side) {
    FootTrack& t = out[static_cast<size_t>(side)];
    t.points = static_cast<int>(fc.points[static_cast<size_t>(side)].size());
    t.positions.reserve(poses.size() * static_cast<size_t>(t.points));
    for (const Pose& p : poses)
      for (int k = 0; k < t.points; ++k) t.positions.push_back(contact_position(fc, p, side, k));
  }
  return out;
}

// Accumulates the direction of travel relative to the facing over gait cycles: each cycle's
// displacement turned into the frame of its mean facing, summed (so longer cycles weigh more).
struct DirectionSum {
  Eigen::Vector2d sum{0, 0};
  void add(const Eigen::Vector2d& displacement, double facing_rad) {
    const double c = std::cos(facing_rad), s = std::sin(facing_rad);
    sum += Eigen::Vector2d(c * displacement.x() + s * displacement.y(), -s * displacement.x() + c * displacement.y());
  }
  std::optional<double> degrees() const {
    if (!(sum.squaredNorm() > 0)) return std::nullopt;
    return std::atan2(sum.y(), sum.x()) * 180 / std::numbers::pi;
  }
};

// Circular mean of headings (radians).
double mean_heading(const std::vector<double>& h) {
  double c = 0, s = 0;
  for (double x : h) c += std::cos(x), s += std::sin(x);
  return std::atan2(s, c);
}

// Walking speed of a clip as the synthesis's is measured: the pelvis's floor displacement over
// each accepted gait cycle divided by its period, averaged (units/s); and the direction of
// travel relative to the facing over the same cycles (DirectionSum).
struct CapturedMotion {
  double speed = 0;
  DirectionSum direction;
};
CapturedMotion captured_cycle_motion(const LabelledClip& c) {
  const auto& a = c.analysis;
  const int last = c.clip.frame_count() - 1;
  const int pelvis = find_pelvis(c.clip);
  const int up = c.clip.up_axis;
  const std::array<int, 2> hips = a.signals.hips;
  Pose p;
  auto ground_at = [&](double frame) {
    const int f0 = std::clamp(static_cast<int>(std::floor(frame)), 0, last), f1 = std::min(f0 + 1, last);
    const double u = std::clamp(frame - f0, 0.0, 1.0);
    forward_kinematics(c.clip, f0, p);
    const Eigen::Vector2d g0 = ground_of(p.positions[static_cast<size_t>(pelvis)], up);
    forward_kinematics(c.clip, f1, p);
    return Eigen::Vector2d((1 - u) * g0 + u * ground_of(p.positions[static_cast<size_t>(pelvis)], up));
  };
  CapturedMotion out;
  double sum = 0;
  int count = 0;
  for (const auto& cyc : a.cycles) {
    if (!cyc.accepted) continue;
    const Eigen::Vector2d d = ground_at(cyc.end) - ground_at(cyc.start);
    sum += d.norm() / cyc.period_s(c.clip.frame_time_s);
    ++count;
    if (hips[0] < 0 || hips[1] < 0) continue;
    std::vector<double> facing;
    for (int f = static_cast<int>(std::ceil(cyc.start)); f <= cyc.end && f <= last; ++f) {
      forward_kinematics(c.clip, f, p);
      facing.push_back(facing_heading(p.positions[static_cast<size_t>(hips[0])], p.positions[static_cast<size_t>(hips[1])], up));
    }
    if (!facing.empty()) out.direction.add(d, mean_heading(facing));
  }
  out.speed = count ? sum / count : 0;
  return out;
}

// A walk propagated from joint signals, `cycles` cycles of N frames each (`signals(c, k)` gives
// frame k of cycle c); the first `settle` cycles are not measured.
struct PropagatedWalk {
  double speed = 0;            // units/s: whole-cycle displacements (a curved path's arc)
  double turn_deg_per_cycle = 0;
  std::optional<double> direction_deg;  // of travel relative to the facing (DirectionSum)
  FootSkate skate;             // measure_foot_skate over the measured cycles
};

template <class Signals>
PropagatedWalk propagate_walk(const Model& m, const FootContacts& fc, const Eigen::Vector2d& travel, double period,
                              int cycles, int settle, Signals&& signals) {
  const int N = m.sample_count();
  const double dt = period / N;
  Clip clip;
  clip.skeleton = m.skeleton;
  clip.up_axis = m.up_axis;
  clip.frame_time_s = dt;
  clip.resize(1);
  PropagationState ps;
  ps.travel = travel;
  std::vector<Pose> poses;
  Pose pose;
  Eigen::Vector2d cycle_start(0, 0);
  double start_heading = 0, path = 0;
  const std::array<int, 2> hips = hip_joints(m.skeleton, m.pelvis, m.feet, [&] {
    forward_kinematics(clip, 0, pose);
    return pose.positions;
  }());
  const bool has_hips = hips[0] >= 0 && hips[1] >= 0;
  DirectionSum direction;
  std::vector<double> facing;  // over the cycle walked
  for (int c = 0; c < cycles; ++c)
    for (int k = 0; k < N; ++k) {
      propagate_frame(m, fc, signals(c, k), ps, clip, 0, pose);
      if (c == settle && k == 0) start_heading = ps.heading_rad;
      if (k == 0) {
        if (c > settle) {
          path += (ps.ground - cycle_start).norm();
          if (has_hips) direction.add(ps.ground - cycle_start, mean_heading(facing));
        }
        cycle_start = ps.ground;
        facing.clear();
      }
      if (has_hips)
        facing.push_back(facing_heading(pose.positions[static_cast<size_t>(hips[0])],
                                        pose.positions[static_cast<size_t>(hips[1])], m.up_axis));
      if (c >= settle) poses.push_back(pose);
    }
  path += (ps.ground - cycle_start).norm();  // the last cycle (one frame short)
  if (has_hips) direction.add(ps.ground - cycle_start, mean_heading(facing));
  PropagatedWalk w;
  w.direction_deg = direction.degrees();
  w.speed = path / ((cycles - settle) * period);
  w.turn_deg_per_cycle = (ps.heading_rad - start_heading) * 180 / std::numbers::pi / (cycles - settle);
  const std::array<FootTrack, 2> feet = foot_tracks(fc, poses);
  std::vector<Eigen::Vector3d> pelvis;
  for (const Pose& p : poses) pelvis.push_back(p.positions[static_cast<size_t>(m.pelvis)]);
  w.skate = measure_foot_skate(feet[0], feet[1], pelvis, m.hip_height, m.up_axis, dt);
  return w;
}

// The model's style of the trial's name, checked against the trial's shape.
int style_of_trial(const Model& m, const Trial& trial) {
  const int s = m.find_style(trial.name);
  if (s < 0) {
    std::string have;
    for (const auto& st : m.styles) have += (have.empty() ? "" : ", ") + st.name;
    throw std::invalid_argument("expected a style of the model (" + have + "), found \"" + trial.name + "\"");
  }
  if (trial.cycle.rows() != m.sample_count() || trial.cycle.cols() != m.signal_count())
    throw std::invalid_argument(trial.name + ": expected cycles of " + std::to_string(m.sample_count()) + " samples x " +
                                std::to_string(m.signal_count()) + " signals (the model's), found " +
                                std::to_string(trial.cycle.rows()) + " x " + std::to_string(trial.cycle.cols()));
  return s;
}

}  // namespace

StyleEvaluation evaluate_style(const Model& m, const TrialSet& set, int t,
                               const std::vector<LabelledClip>& clips, const DriveParameters& drive) {
  const Trial& trial = set.trials.at(static_cast<size_t>(t));
  const int s = style_of_trial(m, trial);
  StyleEvaluation e;
  e.name = trial.name;
  const int N = m.sample_count(), I = m.signal_count();
  const FootContacts fc = foot_contacts(m);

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
  Eigen::VectorXd x(I), xt(I);
  Eigen::MatrixXd scratch, scratch_t, synth(N, I), synth_t(N, I);
  const int cycles = 6, settle = 2;
  const PropagatedWalk walk = propagate_walk(m, fc, mix.travel, period, cycles, settle, [&](int c, int k) -> const Eigen::VectorXd& {
    if (c > 0 || k > 0)
      for (int n = 0; n < sub; ++n)
        for (auto& o : st) o = step_vdp(o, osc, dt);
    joint_signals(maps, mix, st, x, scratch);
    if (c == settle) {
      synth.row(k) = x.transpose();
      joint_signals_table(maps, mix, st, xt, scratch_t);
      synth_t.row(k) = xt.transpose();
    }
    return x;
  });
  e.synthesis_vaf = vaf({trial.cycle}, {synth});
  e.captured_cycle = trial.cycle;
  e.synthesized_cycle = synth;
  e.synthesis_vaf_table = vaf({trial.cycle}, {synth_t});
  // The captured averaged cycle, propagated the same way: what the propagation makes of the
  // capture itself, without the synergies.
  Eigen::VectorXd xc(I);
  const PropagatedWalk captured = propagate_walk(m, fc, mix.travel, period, cycles, settle, [&](int, int k) -> const Eigen::VectorXd& {
    xc = trial.cycle.row(k).transpose();
    return xc;
  });

  double ref_speed = 0, ref_hip = 0, ref_skate = 0;
  int ref_n = 0, ref_skate_n = 0;
  DirectionSum ref_direction;
  for (const auto& c : clips)
    if (c.label == trial.name) {
      const CapturedMotion motion = captured_cycle_motion(c);
      ref_speed += motion.speed;
      ref_direction.sum += motion.direction.sum;
      ref_hip += c.analysis.hip_height;
      if (const FootSkate& sk = c.analysis.foot_skate; sk.skate_cm_s) {
        ref_skate += *sk.skate_cm_s;
        ++ref_skate_n;
      } else {
        e.reference_foot_skate_reason += (e.reference_foot_skate_reason.empty() ? "" : "; ") + c.clip.source + ": " + sk.reason;
      }
      ++ref_n;
    }
  const double captured_speed = ref_n ? ref_speed / ref_hip : 0;  // hip heights per second
  auto ratio = [&](double speed) { return captured_speed > 0 ? (speed / m.hip_height) / captured_speed : 0; };
  e.speed_ratio = ratio(walk.speed);
  e.turn_deg_per_cycle = walk.turn_deg_per_cycle;
  e.reference_turn_deg_per_cycle = trial.turn_deg_per_cycle;
  e.direction_deg = walk.direction_deg;
  e.reference_direction_deg = ref_direction.degrees();
  e.foot_skate_cm_s = walk.skate.skate_cm_s;
  if (!e.foot_skate_cm_s) e.foot_skate_reason = walk.skate.reason;
  // The mean over the clips measured; without one, every clip's reason.
  if (ref_skate_n > 0) {
    e.reference_foot_skate_cm_s = ref_skate / ref_skate_n;
    e.reference_foot_skate_reason.clear();
  } else if (ref_n == 0) {
    e.reference_foot_skate_reason = "no clip of the style";
  }
  e.captured_cycle_speed_ratio = ratio(captured.speed);
  e.captured_cycle_turn_deg_per_cycle = captured.turn_deg_per_cycle;
  return e;
}

CycleComparison compare_cycle(const Model& m, const std::vector<LabelledClip>& clips) {
  const TrialSet set = build_trials(clips, &m.reference_rotations);
  if (set.trials.empty()) throw std::invalid_argument("compare_cycle: expected a clip to compare, found none");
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

ClipComparison compare_clip(const Model& m, const std::string& path, const std::string& label) {
  LearnOptions options;
  if (!label.empty()) options.labels = {label};
  const std::vector<LabelledClip> clips = load_clips({path}, options);
  const TrialSet set = build_trials(clips, &m.reference_rotations);
  if (set.trials.empty()) throw std::invalid_argument(path + ": no gait cycle to compare");
  const Trial& trial = set.trials.front();
  ClipComparison out;
  out.cycle.style = trial.name;
  out.cycle.captured = trial.cycle;
  out.cycle.period_s = trial.frequency_hz > 0 ? 1.0 / trial.frequency_hz : 1.0;
  out.cycle.vaf = std::numeric_limits<double>::quiet_NaN();
  try {
    out.fit = fit_style_onto(m, out.cycle.captured);  // checks the cycle's shape
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
  if (const int style = m.find_style(trial.name); style >= 0) {
    out.cycle.model = model_cycle(m, style);
    out.cycle.vaf = vaf({out.cycle.captured}, {out.cycle.model});
  }
  return out;
}

}  // namespace synergy
