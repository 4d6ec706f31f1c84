// Options shared by `synergy info`, `learn`, `compare` and `evaluate`: how capture files are read
// and labelled (load_options_table) and how the model is fitted (fit_options_table).
#pragma once

#include <string>
#include <vector>

#include "args.h"
#include "synergy/learn.h"

namespace synergy::cli {

// --left-foot, --right-foot, --amc-fps: how capture files are read (synergy info's too).
inline Options capture_options_table() {
  return {text("--left-foot", "NAME", "Left foot joint").default_is("found by name"),
          text("--right-foot", "NAME", "Right foot joint").default_is("found by name"),
          number("--amc-fps", "HZ", 1, 10000, LoadOptions{}.amc_frame_rate_hz,
                 "Frame rate of AMC files, which do not record it")};
}

// --label and the capture options.
inline Options load_options_table() {
  return Options{text("--label", "A,B,...", "Style label per file (empty: from the file name)")} +
         capture_options_table();
}

// --sources (unless `with_sources` is false: compare sets the count itself), --samples,
// --delay-window, --seed, --restarts, --iterations, --per-cycle, --balance-styles; the defaults
// are LearnParameters'.
inline Options fit_options_table(bool with_sources = true) {
  const LearnParameters p;
  Options o;
  if (with_sources) o.push_back(integer("--sources", "J", 1, 16, p.sources, "Number of sources"));
  return o + Options{
      integer("--samples", "N", 16, 1000, p.samples, "Samples per resampled gait cycle"),
      number("--delay-window", "W", 0, 0.5, p.delay_window, "Largest |delay| in cycles; 0.5: any shift"),
      integer("--seed", "S", 0, 2147483647, p.seed, "Seed of the restarts; results are deterministic"),
      integer("--restarts", "R", 1, 100, p.restarts, "Restarts of the demixing, the best is kept"),
      integer("--iterations", "M", 1, 100000, p.max_iterations, "Iteration cap of the demixing"),
      flag("--per-cycle", "Fit sources and delays to every cycle as its own trial"),
      flag("--balance-styles",
           "Every trial counts equally in the fit (each scaled to the same variance): small movements fit as well "
           "as large ones")};
}

// "a,b,,c" -> {"a", "b", "", "c"}: the items of a comma-separated option value (--label, --role).
inline std::vector<std::string> comma_items(const std::string& s) {
  std::vector<std::string> out;
  size_t start = 0;
  for (;;) {
    const size_t k = s.find(',', start);
    out.push_back(s.substr(start, k == std::string::npos ? std::string::npos : k - start));
    if (k == std::string::npos) return out;
    start = k + 1;
  }
}

// The options of the two tables that `a`'s table has (LearnParameters' defaults for the others).
inline LearnOptions learn_options(const Args& a, const std::vector<std::string>& files) {
  LearnOptions o;
  LearnParameters& p = o.parameters;
  if (a.accepts("--samples")) {
    if (a.accepts("--sources")) p.sources = a.integer("--sources");
    p.samples = a.integer("--samples");
    p.delay_window = a.number("--delay-window");
    p.seed = static_cast<unsigned>(a.integer("--seed"));
    p.restarts = a.integer("--restarts");
    p.max_iterations = a.integer("--iterations");
    p.per_cycle = a.flag("--per-cycle");
    p.balance_styles = a.flag("--balance-styles");
  }
  o.left_foot = a.value("--left-foot");
  o.right_foot = a.value("--right-foot");
  o.load.amc_frame_rate_hz = a.number("--amc-fps");
  if (a.accepts("--label") && a.has("--label")) {
    // --label "a,b,,c": one label per file, empty = from the file name.
    o.labels = comma_items(a.value("--label"));
    if (o.labels.size() != files.size())
      throw UsageError("--label lists " + std::to_string(o.labels.size()) + " labels for " +
                       std::to_string(files.size()) + " files");
  }
  return o;
}

}  // namespace synergy::cli
