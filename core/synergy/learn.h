// From capture files to a model: load, analyse, build trials, demix, compare (paper 2.1-2.2);
// and new styles fitted onto a learned model's sources and delays.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "mocap/analysis.h"
#include "mocap/load.h"
#include "model/model.h"
#include "synergy/anechoic.h"
#include "synergy/trials.h"

namespace synergy {

struct LearnOptions {
  LearnParameters parameters;
  std::string left_foot, right_foot;   // found by name when empty
  LoadOptions load;
  std::vector<std::string> labels;     // per file; empty entries (or none) use the file name's
  int baseline_components = 8;         // PCA/ICA/Fourier VAF for 1..this many components
  // A clip that fails analysis or gives no accepted gait cycle is an error (AnalysisError
  // naming the file) instead of being skipped.
  bool strict = false;
};

// What learning made of one input file: its gait cycles, and whether it was used.
struct ClipUse {
  std::string path;      // as given
  std::string label;     // style label (empty when the analysis failed)
  int cycles_found = 0;  // candidates between successive touch-downs of the left foot
  int cycles_accepted = 0;
  // Why the others were rejected: a short reason (rejection_kind) and how many, in order of
  // first appearance.
  std::vector<std::pair<std::string, int>> rejected;
  std::string skipped_because;  // empty when the clip was used
  bool used() const { return skipped_because.empty(); }
};

// A cycle's rejection reason (GaitCycle::rejected_because) without its figures, to count alike
// reasons together: "too slow", "period far from the median", "period out of range", "other foot
// touched down 2 times"; another reason as it is.
std::string rejection_kind(const std::string& rejected_because);
// "5 of 6 accepted; 1 too slow", or "skipped: REASON".
std::string cycles_summary(const ClipUse& clip);

// Loads and analyses the files (in order), labelled from their names or `options.labels`.
// Throws the reader's MocapError, or AnalysisError naming the file.
std::vector<LabelledClip> load_clips(const std::vector<std::string>& paths, const LearnOptions& options);

// The clips learning can use, and a ClipUse for every file. A clip whose analysis fails
// (AnalysisError) or that gives no accepted gait cycle is skipped, with the reason in its
// ClipUse. With options.strict either throws AnalysisError naming the file instead. Throws the
// reader's MocapError, and AnalysisError naming every file with its reason when none is usable.
// `progress` gets the fraction of the files done; returning false cancels (Cancelled).
struct UsableClips {
  std::vector<LabelledClip> clips;  // the usable clips, in input order
  std::vector<std::string> paths;   // their files
  std::vector<ClipUse> uses;        // every input file, in order
};
UsableClips load_usable_clips(const std::vector<std::string>& paths, const LearnOptions& options,
                              const Progress& progress = {});

// The fields of a style measured from its trial: name, files (names, no directories),
// frequency, speed, turn per cycle, hip height, direction of travel. What learn_model and learn_onto both fill their
// styles from; the weights, means and VAF are the fit's.
StyleModel measured_style(const Trial& trial);

// Learns the model: trials from the clips, anechoic demixing with the options' parameters,
// per-style weights and means, the VAF table (anechoic for 1..J sources; PCA, ICA, Fourier for
// 1..baseline_components) and provenance (file names with SHA-256 of their bytes).
// `progress` gets the fraction done; returning false cancels (Cancelled, util/error.h).
// From files: learn_from_files' model (unusable clips skipped unless options.strict).
Model learn_model(const std::vector<std::string>& paths, const LearnOptions& options,
                  const Progress& progress = {});
Model learn_model(const TrialSet& trials, const std::vector<InputFile>& inputs,
                  const LearnOptions& options, const Progress& progress = {});

// learn_model of the usable files (load_usable_clips), with what became of every file. The
// model's provenance holds the files used only. Throws as load_usable_clips and learn_model.
struct LearnResult {
  Model model;
  std::vector<ClipUse> clips;  // every input file, in order
};
LearnResult learn_from_files(const std::vector<std::string>& paths, const LearnOptions& options,
                             const Progress& progress = {});

// learn_onto: the model has a style of a new style's name already.
class StyleExistsError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// New styles on a learned model's sources and delays (synergy learn --onto). The clips are
// analysed with the model's samples per cycle (and its feet, unless the options name others),
// their signals expressed against the model's reference rotations, grouped by label into
// trials as learn does; each trial's weights are then the least-squares fit of its averaged
// cycle with the sources and delays held (fit_weights), its means the cycle's means, and its
// frequency, speed, turn and hip height measured_style's. The model's sources, delays, other
// styles, VAF table and parameters are kept; its inputs grow by the files used.
// A style name the model has already is replaced when `replace`, else StyleExistsError naming
// the style and its files. Throws AnalysisError naming the file and the first difference when a
// clip's skeleton (joint count, names, parents) or rotating joints are not the model's, and as
// load_usable_clips.
struct OntoResult {
  Model model;
  std::vector<ClipUse> clips;         // every input file, in order
  std::vector<std::string> styles;    // the styles fitted, in order
  std::vector<std::string> replaced;  // those of them that replaced a style of the same name
};
OntoResult learn_onto(const Model& model, const std::vector<std::string>& paths,
                      const LearnOptions& options, bool replace, const Progress& progress = {});

// VAF for 1..max_components of every model on the trials' averaged cycles, or on every cycle as
// its own trial (`per_cycle`). The anechoic fits use `parameters` but for the source count.
VafTable compare_models(const TrialSet& trials, int max_components, bool per_cycle,
                        const LearnParameters& parameters, const Progress& progress = {});

}  // namespace synergy
