// Options shared by `synergy learn` and `synergy compare`.
#pragma once

#include "args.h"
#include "synergy/learn.h"

namespace synergy::cli {

// The option names read by learn_options (for Args' option list).
inline const std::vector<std::string> kLearnOptionNames = {
    "--sources", "--samples", "--delay-window", "--seed", "--restarts", "--iterations",
    "--left-foot", "--right-foot", "--amc-fps", "--label"};

inline LearnOptions learn_options(const Args& a, const std::vector<std::string>& files) {
  LearnOptions o;
  LearnParameters& p = o.parameters;
  p.sources = a.integer("--sources", p.sources, 1, 16);
  p.samples = a.integer("--samples", p.samples, 16, 1000);
  p.delay_window = a.number("--delay-window", p.delay_window, 0, 0.5);
  p.seed = static_cast<unsigned>(a.integer("--seed", static_cast<int>(p.seed), 0, 2147483647));
  p.restarts = a.integer("--restarts", p.restarts, 1, 100);
  p.max_iterations = a.integer("--iterations", p.max_iterations, 1, 100000);
  p.per_cycle = a.flag("--per-cycle");
  p.balance_styles = a.flag("--balance-styles");
  o.left_foot = a.value("--left-foot");
  o.right_foot = a.value("--right-foot");
  o.load.amc_frame_rate_hz = a.number("--amc-fps", o.load.amc_frame_rate_hz, 1, 10000);
  if (a.has("--label")) {
    // --label "a,b,,c": one label per file, empty = from the file name.
    const std::string s = a.value("--label");
    size_t start = 0;
    for (;;) {
      const size_t k = s.find(',', start);
      o.labels.push_back(s.substr(start, k == std::string::npos ? std::string::npos : k - start));
      if (k == std::string::npos) break;
      start = k + 1;
    }
    if (o.labels.size() != files.size())
      throw UsageError("--label lists " + std::to_string(o.labels.size()) + " labels for " +
                       std::to_string(files.size()) + " files");
  }
  return o;
}

// The help lines of those options (a string literal, so the commands' help texts can append it).
#define SYNERGY_LEARN_OPTIONS_HELP \
    "  --sources J         Number of sources (1..16, default 3)\n" \
    "  --samples N         Samples per resampled gait cycle (16..1000, default 100)\n" \
    "  --delay-window W    Largest |delay| in cycles (0..0.5, default 0.5: any shift)\n" \
    "  --seed S            Seed of the restarts (default 1); results are deterministic\n" \
    "  --restarts R        Restarts of the demixing, the best is kept (default 6)\n" \
    "  --iterations M      Iteration cap of the demixing (default 150)\n" \
    "  --per-cycle         Fit sources and delays to every cycle as its own trial\n" \
    "  --balance-styles    Every trial counts equally in the fit (each scaled to the same\n" \
    "                      variance): small movements fit as well as large ones\n" \
    "  --label A,B,...     Style label per file (empty: from the file name)\n" \
    "  --left-foot NAME    Left foot joint (default: found by name)\n" \
    "  --right-foot NAME   Right foot joint (default: found by name)\n" \
    "  --amc-fps HZ        Frame rate of AMC files (default 120)\n"

}  // namespace synergy::cli
