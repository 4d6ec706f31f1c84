// synergy bench starts: the demixing's optima, every start run on its own.
#include <algorithm>
#include <cstdio>

#include "bench.h"
#include "synergy/anechoic.h"

namespace synergy::cli {

namespace {

// Every start of the demixing run on its own to convergence: the spread of the optima (VAF) and
// how well the sources agree with the best one's.
int bench_starts(const Args& args) {
  const std::vector<Eigen::MatrixXd> data = capture_cycles(args, "starts");
  AnechoicOptions a;
  a.sources = args.integer("--sources");
  a.max_iterations = args.integer("--iterations");
  a.refine_steps = args.integer("--refine");
  a.seed = static_cast<unsigned>(args.integer("--seed"));
  const int starts = args.integer("--starts");
  struct Run {
    int start;
    double vaf, seconds;
    int iterations;
    Eigen::MatrixXd sources;
  };
  std::vector<Run> runs;
  if (!args.flag("--json")) print_machine();
  for (int r = 0; r < starts; ++r) {
    a.only_start = r;
    const auto t0 = std::chrono::steady_clock::now();
    const AnechoicFit f = fit_anechoic(data, a);
    runs.push_back({r, f.vaf, seconds_since(t0), f.iterations, f.sources});
    if (!args.flag("--json")) {
      std::fprintf(stderr, "start %3d: VAF %.5f  %4d iterations  %.2f s\n", r, f.vaf, f.iterations, runs.back().seconds);
    }
  }
  size_t best = 0;
  for (size_t k = 1; k < runs.size(); ++k)
    if (runs[k].vaf > runs[best].vaf) best = k;
  std::vector<double> vafs;
  for (const auto& r : runs) vafs.push_back(r.vaf);
  std::sort(vafs.begin(), vafs.end());
  nlohmann::json out_runs = nlohmann::json::array();
  // Per source: the smallest |correlation| with the best run's source among runs within 0.001
  // VAF of the best (the near-optimal ones).
  std::vector<double> worst(static_cast<size_t>(a.sources), 1.0);
  int near = 0;
  for (const auto& r : runs) {
    std::vector<double> c, m;
    for (int j = 0; j < a.sources; ++j) {
      c.push_back(source_correlation(r.sources.col(j), runs[best].sources.col(j)));
      m.push_back(matched_correlation(runs[best].sources.col(j), r.sources.col(j)));
    }
    if (runs[best].vaf - r.vaf <= 1e-3) {
      ++near;
      for (int j = 0; j < a.sources; ++j) worst[j] = std::min(worst[j], m[j]);
    }
    out_runs.push_back({{"start", r.start}, {"vaf", r.vaf}, {"iterations", r.iterations}, {"seconds", r.seconds},
                        {"correlation_with_best", c}, {"matched_correlation_with_best", m}});
  }
  if (args.flag("--json")) {
    print_json({{"bench", "starts"}, {"styles", data.size()}, {"sources", a.sources},
                {"refine_steps", a.refine_steps}, {"best_vaf", vafs.back()}, {"median_vaf", vafs[vafs.size() / 2]},
                {"worst_vaf", vafs.front()}, {"near_best", near}, {"near_best_min_correlation", worst},
                {"runs", out_runs}},
               2);
    return 0;
  }
  std::printf("%zu styles, %d sources, %d starts (refine %d steps)\n", data.size(), a.sources, starts, a.refine_steps);
  std::printf("%6s %9s %6s %7s  correlation with the best run's sources; | over shifts |\n", "start", "VAF", "iter",
              "s");
  for (const auto& r : out_runs) {
    std::printf("%6d %9.5f %6d %7.2f ", r["start"].get<int>(), r["vaf"].get<double>(), r["iterations"].get<int>(),
                r["seconds"].get<double>());
    for (double c : r["correlation_with_best"]) std::printf(" %6.3f", c);
    std::printf("  |");
    for (double c : r["matched_correlation_with_best"]) std::printf(" %5.3f", c);
    std::printf("\n");
  }
  std::printf("VAF: best %.5f (start %d), median %.5f, worst %.5f\n", vafs.back(), runs[best].start,
              vafs[vafs.size() / 2], vafs.front());
  std::printf("%d runs within 0.001 of the best; their smallest |correlation| over shifts per source:", near);
  for (double c : worst) std::printf(" %.3f", c);
  std::printf("\n");
  return 0;
}

}  // namespace

const Command& starts_benchmark() {
  static const Command c{
      .name = "starts",
      .summary = "The demixing's optima, start by start",
      .operands = "FILE...",
      .about = "The demixing's optima: each of the starts 0..R-1 (0 PCA, 1 harmonics, then random delays) run on its "
               "own for up to M passes and refined (default: the learner's steps); the VAF of each, and the "
               "correlation of its sources with the best run's (plain, and the largest |correlation| over circular "
               "shifts).",
      .options = {integer("--sources", "J", 1, 16, 3, "Sources"),
                  integer("--starts", "R", 1, 10000, 20, "Starts run one by one"),
                  integer("--iterations", "M", 1, 100000, 1000, "Pass cap"),
                  integer("--refine", "STEPS", -1, 100000, -1,
                          "Levenberg-Marquardt steps after the passes; -1: the learner's"),
                  integer("--seed", "S", 0, 2147483647, 1, "Seed of the random starts"), json_option()},
      .run = bench_starts,
      .operand_completion = {Complete::capture}};
  return c;
}

}  // namespace synergy::cli
