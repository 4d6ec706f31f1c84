#include "synergy/trials.h"

#include <map>
#include <numbers>

#include "mocap/error.h"
#include "mocap/rotation.h"

namespace synergy {

namespace {

void check_same_skeleton(const Skeleton& a, const Clip& b) {
  const Skeleton& s = b.skeleton;
  if (s.joints.size() != a.joints.size())
    throw AnalysisError(b.source + ": skeleton has " + std::to_string(s.joints.size()) +
                        " joints, the first clip " + std::to_string(a.joints.size()));
  for (size_t j = 0; j < s.joints.size(); ++j)
    if (s.joints[j].name != a.joints[j].name || s.joints[j].parent != a.joints[j].parent)
      throw AnalysisError(b.source + ": joint " + std::to_string(j) + " is '" + s.joints[j].name +
                          "', in the first clip '" + a.joints[j].name + "'");
}

// A cycle of clip-relative signals re-expressed against the reference rotations.
Eigen::MatrixXd to_reference(const Eigen::MatrixXd& cyc, const Signals& sig,
                             const std::vector<Eigen::Quaterniond>& ref, double hip_height) {
  Eigen::MatrixXd out = cyc;
  const int nr = static_cast<int>(sig.joints.size());
  for (int k = 0; k < nr; ++k) {
    const Eigen::Quaterniond to_ref = ref[k].conjugate() * sig.mean_rotations[k];
    for (Eigen::Index t = 0; t < cyc.rows(); ++t) {
      const Eigen::Vector3d v = cyc.block<1, 3>(t, 3 * k).transpose();
      out.block<1, 3>(t, 3 * k) = quat_log(to_ref * quat_exp(v)).transpose();
    }
  }
  out.col(out.cols() - 1) /= hip_height;
  return out;
}

}  // namespace

TrialSet build_trials(const std::vector<LabelledClip>& clips,
                      const std::vector<Eigen::Quaterniond>* reference) {
  if (clips.empty()) throw AnalysisError("expected a clip to learn from, found none");
  TrialSet set;
  const LabelledClip& first = clips.front();
  set.skeleton = first.clip.skeleton;
  set.units = first.clip.units;
  set.up_axis = first.clip.up_axis;
  set.frame_time_s = first.clip.frame_time_s;
  set.pelvis = first.analysis.signals.pelvis;
  set.feet = first.analysis.feet;
  set.joints = first.analysis.signals.joints;
  set.signal_names = first.analysis.signals.names;
  const int nr = static_cast<int>(set.joints.size());
  const Eigen::Index samples = first.analysis.average_cycle.rows();

  for (const auto& c : clips) {
    check_same_skeleton(set.skeleton, c.clip);
    if (c.analysis.accepted_cycles() == 0)
      throw AnalysisError(c.clip.source + ": no accepted gait cycle to learn from");
    if (c.analysis.average_cycle.rows() != samples)
      throw AnalysisError(c.clip.source + ": expected " + std::to_string(samples) + " samples per cycle (the first clip's), found " +
                          std::to_string(c.analysis.average_cycle.rows()));
    if (c.analysis.signals.joints != set.joints)
      throw AnalysisError(c.clip.source + ": expected the rotating joints of the first clip (" +
                          std::to_string(set.joints.size()) + "), found " +
                          (c.analysis.signals.joints.size() == set.joints.size()
                               ? "others"
                               : std::to_string(c.analysis.signals.joints.size())));
  }
  // Reference rotation per joint: the mean of the clips' mean rotations (or the one given).
  if (reference && static_cast<int>(reference->size()) != nr)
    throw AnalysisError("the reference has " + std::to_string(reference->size()) +
                        " rotations for " + std::to_string(nr) + " rotating joints");
  if (reference) set.reference_rotations = *reference;
  for (int k = 0; k < nr && !reference; ++k) {
    std::vector<Eigen::Quaterniond> means;
    for (const auto& c : clips) means.push_back(c.analysis.signals.mean_rotations[k]);
    set.reference_rotations.push_back(quat_mean(means));
  }
  // Group by label, in order of first appearance.
  std::map<std::string, size_t> index;
  std::vector<double> periods_sum, speed_sum, turn_sum, hip_sum;
  std::vector<int> clip_count;
  for (const auto& c : clips) {
    auto [it, fresh] = index.emplace(c.label, set.trials.size());
    if (fresh) {
      Trial t;
      t.name = c.label;
      set.trials.push_back(t);
      periods_sum.push_back(0);
      speed_sum.push_back(0);
      turn_sum.push_back(0);
      hip_sum.push_back(0);
      clip_count.push_back(0);
    }
    const size_t s = it->second;
    Trial& t = set.trials[s];
    const ClipAnalysis& a = c.analysis;
    const double travel_deg = a.signals.travel_rad * 180 / std::numbers::pi;
    if (fresh)
      t.travel_deg = travel_deg;
    else if (travel_deg != t.travel_deg)
      throw AnalysisError(c.clip.source + ": walks " + (travel_deg != 0 ? "backwards" : "forwards") +
                          " while the other clips of style \"" + c.label + "\" walk " +
                          (travel_deg != 0 ? "forwards" : "backwards") +
                          "; give it a style label of its own (--label)");
    t.files.push_back(c.clip.source);
    for (const auto& cyc : a.cycle_samples)
      t.cycles.push_back(to_reference(cyc, a.signals, set.reference_rotations, a.hip_height));
    periods_sum[s] += a.period_mean_s * a.accepted_cycles();
    speed_sum[s] += a.walk_speed;
    turn_sum[s] += a.turn_deg_per_cycle * a.accepted_cycles();
    hip_sum[s] += a.hip_height;
    clip_count[s] += 1;
  }
  for (size_t s = 0; s < set.trials.size(); ++s) {
    Trial& t = set.trials[s];
    const double n = static_cast<double>(t.cycles.size());
    t.cycle = Eigen::MatrixXd::Zero(samples, set.signal_count());
    for (const auto& cyc : t.cycles) t.cycle += cyc;
    t.cycle /= n;
    t.frequency_hz = n / periods_sum[s];
    t.turn_deg_per_cycle = turn_sum[s] / n;
    t.speed = speed_sum[s] / clip_count[s];
    t.hip_height = hip_sum[s] / clip_count[s];
  }
  return set;
}

std::vector<Eigen::MatrixXd> trial_cycles(const TrialSet& set) {
  std::vector<Eigen::MatrixXd> out;
  for (const auto& t : set.trials) out.push_back(t.cycle.rowwise() - t.cycle.colwise().mean());
  return out;
}

std::vector<Eigen::MatrixXd> all_cycles(const TrialSet& set) {
  std::vector<Eigen::MatrixXd> out;
  for (const auto& t : set.trials)
    for (const auto& c : t.cycles) out.push_back(c.rowwise() - c.colwise().mean());
  return out;
}

Eigen::VectorXd trial_mean(const Trial& trial) { return trial.cycle.colwise().mean().transpose(); }

}  // namespace synergy
