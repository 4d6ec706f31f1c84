#include "synergy/learn.h"

#include <cmath>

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

}  // namespace

std::vector<LabelledClip> load_clips(const std::vector<std::string>& paths, const LearnOptions& o) {
  AnalysisOptions analysis;
  analysis.samples = o.parameters.samples;
  analysis.left_foot = o.left_foot;
  analysis.right_foot = o.right_foot;
  std::vector<LabelledClip> out;
  for (size_t i = 0; i < paths.size(); ++i) {
    LabelledClip c;
    c.clip = load_clip(paths[i], o.load);
    try {
      c.analysis = analyse_clip(c.clip, analysis);
    } catch (const AnalysisError& e) {
      // Name the file once: some analysis messages already start with the clip's source.
      const std::string what = e.what(), prefix = paths[i] + ": ";
      if (what.rfind(prefix, 0) == 0) throw;
      throw AnalysisError(prefix + what);
    }
    c.label = i < o.labels.size() && !o.labels[i].empty() ? o.labels[i] : c.analysis.label.label;
    out.push_back(std::move(c));
  }
  return out;
}

Model learn_model(const std::vector<std::string>& paths, const LearnOptions& o, const Progress& progress) {
  std::vector<InputFile> inputs;
  for (const auto& p : paths) inputs.push_back({file_name_of(p), sha256_hex(read_text_file(p))});
  const std::vector<LabelledClip> clips = load_clips(paths, o);
  if (progress && !progress(0.05)) throw Cancelled();
  return learn_model(build_trials(clips), inputs, o, part(progress, 0.05, 1.0));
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
  const AnechoicFit fit = fit_trials(fit_data, p, J, part(progress, 0.1, 0.95));
  const std::vector<Eigen::MatrixXd> weights = p.per_cycle ? fit_weights(fit, averaged) : fit.weights;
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
  m.iterations = fit.iterations;
  for (size_t s = 0; s < set.trials.size(); ++s) {
    const Trial& t = set.trials[s];
    StyleModel st;
    st.name = t.name;
    for (const auto& f : t.files) st.files.push_back(file_name_of(f));
    st.frequency_hz = t.frequency_hz;
    st.speed = t.speed;
    st.turn_deg_per_cycle = t.turn_deg_per_cycle;
    st.hip_height = t.hip_height;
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
