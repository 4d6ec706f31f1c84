// synergy compare: VAF of the anechoic model against PCA, ICA and Fourier for 1..K components.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "learn_args.h"
#include "progress.h"

namespace synergy::cli {

namespace {

int run_compare(const Args& a) {
  if (a.positional().empty()) throw UsageError("no input file");
  if (a.flag("--json") && a.flag("--csv")) throw UsageError("--json and --csv exclude each other");
  const int K = a.integer("--max-sources");
  const LearnOptions o = learn_options(a, a.positional());
  const TrialSet set = build_trials(load_clips(a.positional(), o));
  VafTable t;
  {
    ProgressLine progress("comparing");
    t = compare_models(set, K, o.parameters.per_cycle, o.parameters, [&](double f) { return progress(f); });
  }
  if (a.flag("--json")) {
    std::cout << nlohmann::json{{"anechoic", t.anechoic}, {"pca", t.pca}, {"ica", t.ica}, {"fourier", t.fourier},
                                {"styles", set.trials.size()}, {"signals", set.signal_count()},
                                {"per_cycle", o.parameters.per_cycle},
                                {"balance_styles", o.parameters.balance_styles}}
                     .dump(2)
              << "\n";
  } else if (a.flag("--csv")) {
    std::printf("components,anechoic,pca,ica,fourier\n");
    for (int k = 0; k < K; ++k)
      std::printf("%d,%.6f,%.6f,%.6f,%.6f\n", k + 1, t.anechoic[k], t.pca[k], t.ica[k], t.fourier[k]);
  } else {
    std::printf("%zu styles, %d signals%s%s\n\n", set.trials.size(), set.signal_count(),
                o.parameters.per_cycle ? ", every cycle a trial" : "",
                o.parameters.balance_styles ? ", anechoic fits with every trial counted equally" : "");
    std::printf("%10s %9s %9s %9s %9s\n", "components", "anechoic", "pca", "ica", "fourier");
    for (int k = 0; k < K; ++k)
      std::printf("%10d %9.4f %9.4f %9.4f %9.4f\n", k + 1, t.anechoic[k], t.pca[k], t.ica[k], t.fourier[k]);
  }
  return 0;
}

}  // namespace

const Command& compare_command() {
  static const Command c{
      .name = "compare",
      .summary = "VAF of the anechoic model against PCA, ICA and Fourier for 1..K components",
      .operands = "FILE...",
      .about = "VAF = 1 - sum (x - x_hat)^2 / sum (x - x_bar)^2 over all styles, signals and samples of the averaged "
               "cycles (the mean of each style and signal removed), for k = 1..K components of: anechoic (k sources "
               "with delays), PCA, FastICA and a truncated Fourier series per signal.\n"
               "The learning options are synergy learn's, but for the number of sources: 1..K.",
      .options = Options{integer("--max-sources", "K", 1, 12, 8, "Largest number of components"),
                         flag("--json",
                              "Print {\"anechoic\": [...], \"pca\": [...], \"ica\": [...], \"fourier\": [...]} "
                              "(index 0 is one component)"),
                         flag("--csv", "Print a CSV table with a row per k")} +
                 fit_options_table(false) + load_options_table(),
      .run = run_compare,
      .operand_completion = {Complete::capture}};
  return c;
}

}  // namespace synergy::cli
