#include "synergy/learn.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "mocap/error.h"
#include "synergy/baselines.h"
#include "synergy/vaf.h"
#include "synergy_version.h"
#include "util/error.h"
#include "util/file_io.h"
#include "util/sha256.h"

namespace synergy {

namespace {

AnechoicOptions anechoic_options(const LearnParameters& p, int sources) {
  AnechoicOptions o;
  o.sources = sources;
  o.delay_window = p.delay_window;
  o.restarts = p.restarts;
  o.max_iterations = p.max_iterations;
  o.tolerance = p.tolerance;
  o.seed = p.seed;
  return o;
}

// Progress of a sub-task mapped into [from, to] of the whole.
Progress part(const Progress& whole, double from, double to) {
  if (!whole) return {};
  return [=](double f) { return whole(from + f * (to - from)); };
}

// The anechoic fit of `data` (one trial per averaged style or per cycle) with `sources`
// sources. With balance_styles every trial is first scaled to the mean total variance (its
// signals' means removed), so the demixing minimises the sum of the trials' unexplained
// fractions; a trial without variance keeps its scale (it adds nothing either way). The
// weights are then those of the unscaled trials (least squares, as fit_weights) and the VAF the
// pooled one of the unscaled data, so both mean what they mean without the option.
AnechoicFit fit_trials(const std::vector<Eigen::MatrixXd>& data, const LearnParameters& p,
                       int sources, const Progress& progress) {
  if (!p.balance_styles || data.empty())
    return fit_anechoic(data, anechoic_options(p, sources), progress);
  const std::vector<Eigen::MatrixXd> centred = remove_means(data);
  double mean_ss = 0;
  for (const auto& c : centred) mean_ss += c.squaredNorm();
  mean_ss /= static_cast<double>(centred.size());
  std::vector<Eigen::MatrixXd> scaled = data;
  for (size_t s = 0; s < data.size(); ++s)
    if (const double ss = centred[s].squaredNorm(); ss > 0 && mean_ss > 0)
      scaled[s] *= std::sqrt(mean_ss / ss);
  AnechoicFit f = fit_anechoic(scaled, anechoic_options(p, sources), progress);
  f.weights = fit_weights(f, data);
  f.vaf = vaf(data, reconstruct(f));
  return f;
}

// analyse_clip, its AnalysisError naming the file once (some analysis messages already start
// with the clip's source).
ClipAnalysis analyse_named(const Clip& clip, const AnalysisOptions& analysis,
                           const std::string& path) {
  try {
    return analyse_clip(clip, analysis);
  } catch (const AnalysisError& e) {
    const std::string what = e.what(), prefix = path + ": ";
    if (what.rfind(prefix, 0) == 0) throw;
    throw AnalysisError(prefix + what);
  }
}

// The analysis the options ask for: samples per cycle and the feet they name.
AnalysisOptions analysis_options(const LearnOptions& o) {
  AnalysisOptions analysis;
  analysis.samples = o.parameters.samples;
  analysis.left_foot = o.left_foot;
  analysis.right_foot = o.right_foot;
  return analysis;
}

std::string label_of(const LearnOptions& o, size_t i, const ClipAnalysis& a) {
  return i < o.labels.size() && !o.labels[i].empty() ? o.labels[i] : a.label.label;
}

std::vector<InputFile> inputs_of(const std::vector<std::string>& paths) {
  std::vector<InputFile> inputs;
  for (const auto& p : paths) inputs.push_back({file_name_of(p), sha256_hex(read_text_file(p))});
  return inputs;
}

// The clip's skeleton against the model's: its up axis, joint count, then each joint's name and
// parent.
void check_model_skeleton(const Model& m, const Clip& clip, const std::string& path) {
  const char* axes[] = {"X", "Y", "Z"};
  if (clip.up_axis != m.up_axis && clip.up_axis >= 0 && clip.up_axis < 3 && m.up_axis >= 0 && m.up_axis < 3)
    throw AnalysisError(path + ": up axis is " + axes[clip.up_axis] + ", the model's " + axes[m.up_axis]);
  const auto &want = m.skeleton.joints, &have = clip.skeleton.joints;
  if (have.size() != want.size())
    throw AnalysisError(path + ": skeleton has " + std::to_string(have.size()) +
                        " joints, the model's " + std::to_string(want.size()));
  for (size_t j = 0; j < have.size(); ++j) {
    if (have[j].name != want[j].name)
      throw AnalysisError(path + ": joint " + std::to_string(j) + " is '" + have[j].name +
                          "', in the model '" + want[j].name + "'");
    if (have[j].parent != want[j].parent) {
      auto name = [](const std::vector<Joint>& js, int p) {
        return p < 0 ? std::string("none") : "'" + js[static_cast<size_t>(p)].name + "'";
      };
      throw AnalysisError(path + ": joint '" + have[j].name + "' has parent " +
                          name(have, have[j].parent) + ", in the model " +
                          name(want, want[j].parent));
    }
  }
}

// Why a clip without an accepted cycle gives none.
std::string no_cycle_reason(const ClipUse& use, const ClipAnalysis& a) {
  const std::string why = "no accepted gait cycle to learn from";
  if (use.cycles_found == 0)
    return why + " (no complete cycle: " + std::to_string(a.touchdowns_left.size()) +
           " touch-down(s) of the left foot)";
  return why + " (" + cycles_summary(use) + ")";
}

// load_usable_clips; with `onto`, every clip must have the model's skeleton and rotating
// joints, and is analysed with its samples per cycle and (unless the options name others) feet.
// `progress` gets the fraction of the files done before each (false cancels).
UsableClips load_usable(const std::vector<std::string>& paths, const LearnOptions& o,
                        const Model* onto, const Progress& progress) {
  AnalysisOptions analysis = analysis_options(o);
  if (onto) {
    analysis.samples = onto->sample_count();
    const auto& joints = onto->skeleton.joints;
    auto name = [&](int j) {
      return j >= 0 && j < static_cast<int>(joints.size()) ? joints[static_cast<size_t>(j)].name
                                                           : "";
    };
    if (analysis.left_foot.empty()) analysis.left_foot = name(onto->feet.left);
    if (analysis.right_foot.empty()) analysis.right_foot = name(onto->feet.right);
  }
  UsableClips out;
  for (size_t i = 0; i < paths.size(); ++i) {
    if (progress && !progress(static_cast<double>(i) / static_cast<double>(paths.size())))
      throw Cancelled();
    const std::string& path = paths[i];
    ClipUse use;
    use.path = path;
    LabelledClip c;
    c.clip = load_clip(path, o.load);
    if (onto) check_model_skeleton(*onto, c.clip, path);
    try {
      c.analysis = analyse_named(c.clip, analysis, path);
    } catch (const AnalysisError& e) {
      if (o.strict) throw;
      use.skipped_because = e.what();
      if (use.skipped_because.rfind(path + ": ", 0) == 0)
        use.skipped_because.erase(0, path.size() + 2);
      out.uses.push_back(std::move(use));
      continue;
    }
    const ClipAnalysis& a = c.analysis;
    c.label = use.label = label_of(o, i, a);
    use.cycles_found = static_cast<int>(a.cycles.size());
    use.cycles_accepted = a.accepted_cycles();
    for (const GaitCycle& cy : a.cycles) {
      if (cy.accepted) continue;
      const std::string kind = rejection_kind(cy.rejected_because);
      auto it = std::find_if(use.rejected.begin(), use.rejected.end(),
                             [&](const auto& r) { return r.first == kind; });
      if (it == use.rejected.end())
        use.rejected.emplace_back(kind, 1);
      else
        ++it->second;
    }
    if (a.accepted_cycles() == 0) {
      if (o.strict) throw AnalysisError(path + ": no accepted gait cycle to learn from");
      use.skipped_because = no_cycle_reason(use, a);
      out.uses.push_back(std::move(use));
      continue;
    }
    // The model's length unit: a clip of the same skeleton in other units (metres against
    // centimetres) would give weights and speeds a hundred times off.
    if (onto && onto->hip_height > 0 && !(a.hip_height > 0.5 * onto->hip_height && a.hip_height < 2 * onto->hip_height)) {
      char b[160];
      std::snprintf(b, sizeof b, ": hip height %.4g units, the model's %.4g (another length unit?)", a.hip_height,
                    onto->hip_height);
      throw AnalysisError(path + b);
    }
    if (onto && a.signals.joints != onto->joints)
      throw AnalysisError(path + ": expected the model's " + std::to_string(onto->joints.size()) +
                          " rotating joints, found " +
                          (a.signals.joints.size() == onto->joints.size()
                               ? std::string("others")
                               : std::to_string(a.signals.joints.size())));
    out.uses.push_back(std::move(use));
    out.clips.push_back(std::move(c));
    out.paths.push_back(path);
  }
  if (out.clips.empty()) {
    std::string list;
    for (const ClipUse& u : out.uses)
      list += (list.empty() ? "" : "; ") + u.path + ": " + u.skipped_because;
    throw AnalysisError(paths.empty() ? "expected a clip to learn from, found none"
                                      : "no clip to learn from: " + list);
  }
  return out;
}

}  // namespace

std::vector<LabelledClip> load_clips(const std::vector<std::string>& paths, const LearnOptions& o) {
  const AnalysisOptions analysis = analysis_options(o);
  std::vector<LabelledClip> out;
  for (size_t i = 0; i < paths.size(); ++i) {
    LabelledClip c;
    c.clip = load_clip(paths[i], o.load);
    c.analysis = analyse_named(c.clip, analysis, paths[i]);
    c.label = label_of(o, i, c.analysis);
    out.push_back(std::move(c));
  }
  return out;
}

std::string rejection_kind(const std::string& why) {
  auto starts = [&](const char* p) { return why.rfind(p, 0) == 0; };
  auto has = [&](const char* p) { return why.find(p) != std::string::npos; };
  if (starts("slower than")) return "too slow";
  if (starts("period") && has("far from the median")) return "period far from the median";
  if (starts("period") && has("outside")) return "period out of range";
  if (const char* p = "the other foot touched down "; starts(p)) {
    const size_t from = std::string(p).size(), to = why.find(" instead of once");
    if (to != std::string::npos) return "other foot touched down " + why.substr(from, to - from);
  }
  return why;
}

std::string cycles_summary(const ClipUse& c) {
  if (!c.used()) return "skipped: " + c.skipped_because;
  std::string s =
      std::to_string(c.cycles_accepted) + " of " + std::to_string(c.cycles_found) + " accepted";
  for (size_t k = 0; k < c.rejected.size(); ++k)
    s += (k == 0 ? "; " : ", ") + std::to_string(c.rejected[k].second) + " " + c.rejected[k].first;
  return s;
}

UsableClips load_usable_clips(const std::vector<std::string>& paths, const LearnOptions& o,
                              const Progress& progress) {
  return load_usable(paths, o, nullptr, progress);
}

StyleModel measured_style(const Trial& t) {
  StyleModel st;
  st.name = t.name;
  st.role = default_role(t.name);
  for (const auto& f : t.files) st.files.push_back(file_name_of(f));
  st.frequency_hz = t.frequency_hz;
  st.speed = t.speed;
  st.turn_deg_per_cycle = t.turn_deg_per_cycle;
  st.hip_height = t.hip_height;
  st.travel_deg = t.travel_deg;
  return st;
}

LearnResult learn_from_files(const std::vector<std::string>& paths, const LearnOptions& o,
                             const Progress& progress) {
  UsableClips usable = load_usable_clips(paths, o, part(progress, 0, 0.05));
  if (progress && !progress(0.05)) throw Cancelled();
  LearnResult r;
  r.model = learn_model(build_trials(usable.clips), inputs_of(usable.paths), o,
                        part(progress, 0.05, 1.0));
  r.clips = std::move(usable.uses);
  return r;
}

Model learn_model(const std::vector<std::string>& paths, const LearnOptions& o,
                  const Progress& progress) {
  return learn_from_files(paths, o, progress).model;
}

Model learn_model(const TrialSet& set, const std::vector<InputFile>& inputs, const LearnOptions& o,
                  const Progress& progress) {
  const LearnParameters& p = o.parameters;
  const int J = p.sources;
  const std::vector<Eigen::MatrixXd> averaged = trial_cycles(set);
  const std::vector<Eigen::MatrixXd> fit_data = p.per_cycle ? all_cycles(set) : averaged;
  // The smaller models of the VAF table first (cheap), the model itself last.
  VafTable table;
  for (int k = 1; k < J; ++k) {
    const AnechoicFit f =
        fit_trials(averaged, p, k, part(progress, 0.1 * (k - 1) / J, 0.1 * k / J));
    table.anechoic.push_back(f.vaf);
  }
  AnechoicFit fit = fit_trials(fit_data, p, J, part(progress, 0.1, 0.95));
  std::vector<Eigen::MatrixXd> weights = p.per_cycle ? fit_weights(fit, averaged) : fit.weights;
  // Each source through the fewest harmonics holding harmonic_energy of its variance, back to
  // unit RMS, and the weights fitted again on the averaged cycles (docs/learning.md).
  std::vector<int> kept;
  double vaf_unlimited = 0;
  if (p.harmonic_energy > 0) {
    AnechoicFit unlimited = fit;
    unlimited.weights = weights;
    vaf_unlimited = vaf(averaged, reconstruct(unlimited));
    for (int j = 0; j < J; ++j) {
      kept.push_back(harmonics_holding(fit.sources.col(j), p.harmonic_energy));
      Eigen::VectorXd s = through_harmonics(fit.sources.col(j), kept.back());
      const double rms = std::sqrt(s.squaredNorm() / static_cast<double>(s.size()));
      fit.sources.col(j) = rms > 0 ? Eigen::VectorXd(s / rms) : s;
    }
    weights = fit_weights(fit, averaged);
  }
  AnechoicFit on_averages = fit;
  on_averages.weights = weights;
  const std::vector<Eigen::MatrixXd> model_cycles = reconstruct(on_averages);

  Model m;
  m.skeleton = set.skeleton;
  m.units = set.units;
  m.up_axis = set.up_axis;
  m.frame_time_s = set.frame_time_s;
  m.pelvis = set.pelvis;
  m.feet = set.feet;
  m.hip_height = set.trials.front().hip_height;
  m.joints = set.joints;
  m.signal_names = set.signal_names;
  m.reference_rotations = set.reference_rotations;
  m.sources = fit.sources;
  m.delays = fit.delays;
  m.vaf = vaf(averaged, model_cycles);
  m.source_harmonics = kept;
  m.vaf_unlimited = vaf_unlimited;
  m.iterations = fit.iterations;
  for (size_t s = 0; s < set.trials.size(); ++s) {
    const Trial& t = set.trials[s];
    StyleModel st = measured_style(t);
    st.means = trial_mean(t);
    st.weights = weights[s];
    st.vaf = vaf({averaged[s]}, {model_cycles[s]});
    m.styles.push_back(std::move(st));
  }
  table.anechoic.push_back(m.vaf);
  table.pca = pca_vaf(averaged, o.baseline_components);
  table.ica = ica_vaf(averaged, o.baseline_components, p.seed);
  table.fourier = fourier_vaf(averaged, o.baseline_components);
  m.vaf_table = table;
  m.parameters = p;
  m.inputs = inputs;
  m.software_version = SYNERGY_VERSION;
  if (progress && !progress(1.0)) throw Cancelled();
  return m;
}

OntoResult learn_onto(const Model& m, const std::vector<std::string>& paths, const LearnOptions& o,
                      bool replace, const Progress& progress) {
  UsableClips usable = load_usable(paths, o, &m, part(progress, 0, 0.9));
  if (progress && !progress(0.9)) throw Cancelled();
  const TrialSet set = build_trials(usable.clips, &m.reference_rotations);
  // Eq. 1 with the sources and delays held: per signal the weights that fit the trial's
  // mean-free averaged cycle best in least squares, the means those of the cycle.
  AnechoicFit held;
  held.sources = m.sources;
  held.delays = m.delays;
  const std::vector<Eigen::MatrixXd> cycles = trial_cycles(set);
  held.weights = fit_weights(held, cycles);
  const std::vector<Eigen::MatrixXd> fitted = reconstruct(held);
  OntoResult r;
  r.model = m;
  for (size_t s = 0; s < set.trials.size(); ++s) {
    const Trial& t = set.trials[s];
    StyleModel st = measured_style(t);
    st.means = trial_mean(t);
    st.weights = held.weights[s];
    st.vaf = vaf({cycles[s]}, {fitted[s]});
    r.styles.push_back(st.name);
    if (const int k = r.model.find_style(st.name); k >= 0) {
      if (!replace) {
        std::string from;
        for (const auto& f : r.model.styles[static_cast<size_t>(k)].files)
          from += (from.empty() ? "" : ", ") + f;
        throw StyleExistsError("style \"" + st.name + "\" is already in the model (learned from " +
                               from + "): give the new clips another label, or replace it");
      }
      r.model.styles[static_cast<size_t>(k)] = std::move(st);
      r.replaced.push_back(r.styles.back());
    } else {
      r.model.styles.push_back(std::move(st));
    }
  }
  for (InputFile& f : inputs_of(usable.paths))
    if (std::none_of(r.model.inputs.begin(), r.model.inputs.end(),
                     [&](const InputFile& g) { return g.name == f.name && g.sha256 == f.sha256; }))
      r.model.inputs.push_back(std::move(f));
  r.clips = std::move(usable.uses);
  if (progress && !progress(1.0)) throw Cancelled();
  return r;
}

VafTable compare_models(const TrialSet& set, int max_components, bool per_cycle,
                        const LearnParameters& p, const Progress& progress) {
  const std::vector<Eigen::MatrixXd> data = per_cycle ? all_cycles(set) : trial_cycles(set);
  VafTable t;
  // Cost grows with the number of sources; weight the progress accordingly.
  double total = 0;
  for (int k = 1; k <= max_components; ++k) total += k;
  double done = 0;
  for (int k = 1; k <= max_components; ++k) {
    t.anechoic.push_back(
        fit_trials(data, p, k, part(progress, done / total, (done + k) / total)).vaf);
    done += k;
  }
  t.pca = pca_vaf(data, max_components);
  t.ica = ica_vaf(data, max_components, p.seed);
  t.fourier = fourier_vaf(data, max_components);
  return t;
}

}  // namespace synergy
