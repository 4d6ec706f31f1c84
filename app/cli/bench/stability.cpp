// synergy bench stability: how far the learner's sources move with the seed and with rounding.
#include <cmath>
#include <cstdio>
#include <random>

#include "bench.h"
#include "synergy/anechoic.h"

namespace synergy::cli {

namespace {

// The learner as synergy learn runs it (all restarts, keep the best), for several seeds and on
// slightly perturbed data: how far its sources move (correlation with the first seed's).
int bench_stability(const Args& args) {
  const std::vector<Eigen::MatrixXd> data = capture_cycles(args, "stability");
  AnechoicOptions a;
  a.sources = args.integer("--sources");
  a.restarts = args.integer("--restarts");
  a.max_iterations = args.integer("--iterations");
  a.refine_steps = args.integer("--refine");
  const int seeds = args.integer("--seeds");
  const double eps = args.number("--perturb");
  struct Run {
    std::string what;
    double vaf, seconds;
    Eigen::MatrixXd sources;
  };
  std::vector<Run> runs;
  if (!args.flag("--json")) print_machine();
  auto run = [&](const std::vector<Eigen::MatrixXd>& d, unsigned seed, const std::string& what) {
    a.seed = seed;
    const auto t0 = std::chrono::steady_clock::now();
    const AnechoicFit f = fit_anechoic(d, a);
    runs.push_back({what, f.vaf, seconds_since(t0), f.sources});
    std::fprintf(stderr, "%s: VAF %.5f, %.2f s\n", what.c_str(), f.vaf, runs.back().seconds);
  };
  for (int s = 1; s <= seeds; ++s) run(data, static_cast<unsigned>(s), "seed " + std::to_string(s));
  // The same seed on data changed by a relative `eps` (noise of a fixed generator): what a
  // different build's rounding would do.
  std::vector<Eigen::MatrixXd> noisy = data;
  std::mt19937 rng(12345);
  std::normal_distribution<double> g(0, 1);
  for (auto& x : noisy) {
    const double rms = std::sqrt(x.squaredNorm() / static_cast<double>(x.size()));
    for (Eigen::Index k = 0; k < x.size(); ++k) x(k) += eps * rms * g(rng);
  }
  run(noisy, 1, "seed 1, perturbed");
  nlohmann::json out = nlohmann::json::array();
  std::vector<double> worst(static_cast<size_t>(a.sources), 1.0), worst_matched = worst;
  for (const auto& r : runs) {
    std::vector<double> c, m;
    for (int j = 0; j < a.sources; ++j) {
      c.push_back(source_correlation(r.sources.col(j), runs[0].sources.col(j)));
      m.push_back(matched_correlation(runs[0].sources.col(j), r.sources.col(j)));
      worst[j] = std::min(worst[j], c.back());
      worst_matched[j] = std::min(worst_matched[j], m.back());
    }
    out.push_back({{"run", r.what}, {"vaf", r.vaf}, {"seconds", r.seconds}, {"correlation_with_seed_1", c},
                   {"matched_correlation_with_seed_1", m}});
  }
  if (args.flag("--json")) {
    print_json({{"bench", "stability"}, {"sources", a.sources}, {"restarts", a.restarts},
                {"refine_steps", a.refine_steps}, {"perturbation", eps}, {"runs", out}, {"min_correlation", worst},
                {"min_matched_correlation", worst_matched}},
               2);
    return 0;
  }
  std::printf("%zu styles, %d sources, %d restarts, refine %d steps; perturbation %.1e\n", data.size(), a.sources,
              a.restarts, a.refine_steps, eps);
  for (const auto& r : out) {
    std::printf("%-20s VAF %.5f %6.2f s  correlation with seed 1:", r["run"].get<std::string>().c_str(),
                r["vaf"].get<double>(), r["seconds"].get<double>());
    for (double c : r["correlation_with_seed_1"]) std::printf(" %6.3f", c);
    std::printf("  | over shifts:");
    for (double c : r["matched_correlation_with_seed_1"]) std::printf(" %5.3f", c);
    std::printf("\n");
  }
  std::printf("smallest correlation per source:");
  for (double c : worst) std::printf(" %.3f", c);
  std::printf("; smallest |correlation| over shifts:");
  for (double c : worst_matched) std::printf(" %.3f", c);
  std::printf("\n");
  return 0;
}

}  // namespace

const Command& stability_benchmark() {
  const AnechoicOptions a;
  static const Command c{
      .name = "stability",
      .summary = "How far the learner's sources move with the seed and with rounding",
      .operands = "FILE...",
      .about = "The learner as synergy learn runs it (R restarts) for seeds 1..K and for seed 1 on the data with "
               "relative noise EPS (what another build's rounding does): VAF and the correlation of the sources with "
               "seed 1's.",
      .options = {integer("--sources", "J", 1, 16, a.sources, "Sources"),
                  integer("--restarts", "R", 1, 1000, a.restarts, "Restarts of each learn"),
                  integer("--iterations", "M", 1, 100000, a.max_iterations, "Pass cap"),
                  integer("--refine", "STEPS", -1, 100000, a.refine_steps,
                          "Levenberg-Marquardt steps after the passes; -1: the learner's"),
                  integer("--seeds", "K", 1, 1000, 4, "Seeds 1..K"),
                  number("--perturb", "EPS", 0, 1, 1e-9, "Relative noise added to the data"), json_option()},
      .run = bench_stability,
      .operand_completion = {Complete::capture}};
  return c;
}

}  // namespace synergy::cli
