// synergy learn: learn a synergy model from capture files and save it.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "commands.h"
#include "learn_args.h"
#include "progress.h"

namespace synergy::cli {

namespace {

int run_learn(const Args& a) {
  const std::string out = a.value("--output");
  if (a.positional().empty()) throw UsageError("no input file");
  const LearnOptions o = learn_options(a, a.positional());
  const auto t0 = std::chrono::steady_clock::now();
  Model m;
  {
    ProgressLine progress("learning");
    m = learn_model(a.positional(), o, [&](double f) { return progress(f); });
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  save_model(m, out);

  if (a.flag("--json")) {
    nlohmann::json styles = nlohmann::json::array();
    for (const auto& s : m.styles)
      styles.push_back({{"name", s.name}, {"vaf", s.vaf}, {"frequency_hz", s.frequency_hz},
                        {"files", s.files.size()}, {"turn_deg_per_cycle", s.turn_deg_per_cycle}});
    std::cout << nlohmann::json{{"vaf", m.vaf},
                                {"sources", m.source_count()},
                                {"signals", m.signal_count()},
                                {"samples", m.sample_count()},
                                {"iterations", m.iterations},
                                {"styles", styles},
                                {"vaf_table", {{"anechoic", m.vaf_table.anechoic}, {"pca", m.vaf_table.pca},
                                               {"ica", m.vaf_table.ica}, {"fourier", m.vaf_table.fourier}}},
                                {"balance_styles", m.parameters.balance_styles},
                                {"seconds", seconds},
                                {"output", out}}
                     .dump(2)
              << "\n";
    return 0;
  }
  std::printf("model      %s\n", out.c_str());
  std::printf("sources    %d, %d signals, %d samples per cycle, %d iterations, %.2f s\n",
              m.source_count(), m.signal_count(), m.sample_count(), m.iterations, seconds);
  std::printf("VAF        %.4f (anechoic, all styles pooled%s)\n", m.vaf,
              m.parameters.balance_styles ? "; fitted with every style counted equally" : "");
  std::printf("           components:");
  for (size_t k = 0; k < m.vaf_table.pca.size(); ++k) std::printf(" %6zu", k + 1);
  std::printf("\n");
  for (auto [name, v] : {std::pair{"anechoic", &m.vaf_table.anechoic}, std::pair{"pca", &m.vaf_table.pca},
                         std::pair{"ica", &m.vaf_table.ica}, std::pair{"fourier", &m.vaf_table.fourier}}) {
    std::printf("           %-11s", name);
    for (double x : *v) std::printf(" %6.4f", x);
    std::printf("\n");
  }
  std::printf("\n  %-24s %6s %8s %6s %10s\n", "style", "VAF", "freq Hz", "clips", "turn/cycle");
  for (const auto& s : m.styles)
    std::printf("  %-24s %6.4f %8.3f %6zu %9.1f°\n", s.name.c_str(), s.vaf, s.frequency_hz,
                s.files.size(), s.turn_deg_per_cycle);
  return 0;
}

}  // namespace

const Command& learn_command() {
  static const Command c{
      .name = "learn",
      .summary = "Learn a synergy model (sources, delays, style weights) from capture files",
      .operands = "FILE...",
      .about = "Learns an anechoic mixture model (paper eq. 1): J sources and delays shared by all styles, weights "
               "and mean angles per style. Clips with the same style label (from file names of the form "
               "<dataset>_<content>_<style>_<id>.bvh, or --label) are averaged into one style.\n"
               "Progress goes to stderr; the summary table (or with --json one object {\"vaf\", \"sources\", "
               "\"styles\", \"seconds\", ...}) to stdout. The model is saved atomically.",
      .options = Options{text("--output", "MODEL", "Model file to write (MODEL.synergy.json)")
                             .with_alias("-o")
                             .required("no output file")
                             .completes(Complete::file),
                         flag("--json", "Print the summary as JSON")} +
                 fit_options_table() + load_options_table(),
      .run = run_learn,
      .operand_completion = {Complete::capture}};
  return c;
}

}  // namespace synergy::cli
