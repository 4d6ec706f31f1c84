// From capture files to a model: load, analyse, build trials, demix, compare (paper 2.1-2.2).
#pragma once

#include <string>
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
};

// Loads and analyses the files (in order), labelled from their names or `options.labels`.
// Throws the reader's MocapError, or AnalysisError naming the file.
std::vector<LabelledClip> load_clips(const std::vector<std::string>& paths, const LearnOptions& options);

// Learns the model: trials from the clips, anechoic demixing with the options' parameters,
// per-style weights and means, the VAF table (anechoic for 1..J sources; PCA, ICA, Fourier for
// 1..baseline_components) and provenance (file names with SHA-256 of their bytes).
// `progress` gets the fraction done; returning false cancels (Cancelled, util/error.h).
Model learn_model(const std::vector<std::string>& paths, const LearnOptions& options,
                  const Progress& progress = {});
Model learn_model(const TrialSet& trials, const std::vector<InputFile>& inputs,
                  const LearnOptions& options, const Progress& progress = {});

// VAF for 1..max_components of every model on the trials' averaged cycles, or on every cycle as
// its own trial (`per_cycle`). The anechoic fits use `parameters` but for the source count.
VafTable compare_models(const TrialSet& trials, int max_components, bool per_cycle,
                        const LearnParameters& parameters, const Progress& progress = {});

}  // namespace synergy
