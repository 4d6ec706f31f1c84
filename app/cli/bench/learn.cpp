// synergy bench learn: the time of learning a model, and how it grows with the data.
#include <cmath>
#include <cstdio>

#include "bench.h"
#include "synergy/anechoic.h"
#include "synergy/learn.h"

namespace synergy::cli {

namespace {

int bench_learn(const Args& args) {
  const std::vector<std::string>& files = args.positional();
  if (files.empty()) throw UsageError("bench learn needs capture files");
  LearnOptions o;
  if (!args.flag("--json")) print_machine();
  auto t0 = std::chrono::steady_clock::now();
  const TrialSet set = build_trials(load_clips(files, o));
  const double load_s = seconds_since(t0);
  AnechoicOptions a;
  a.sources = o.parameters.sources;
  t0 = std::chrono::steady_clock::now();
  const AnechoicFit fit = fit_anechoic(trial_cycles(set), a);
  const double learn_s = seconds_since(t0);

  // Scaling: subsets of styles and signals, and other cycle lengths (resampled by the Fourier
  // series of each averaged cycle, so the data stay the same).
  nlohmann::json scaling = nlohmann::json::array();
  auto measure = [&](const std::vector<Eigen::MatrixXd>& data, const std::string& what, double value) {
    const auto t = std::chrono::steady_clock::now();
    const AnechoicFit f = fit_anechoic(data, a);
    scaling.push_back({{"vary", what}, {"value", value}, {"seconds", seconds_since(t)},
                       {"iterations", f.iterations}, {"vaf", f.vaf}});
  };
  const std::vector<Eigen::MatrixXd> all = trial_cycles(set);
  for (size_t s : {size_t(5), size_t(10), all.size()})
    if (s <= all.size()) measure(std::vector<Eigen::MatrixXd>(all.begin(), all.begin() + s), "styles", double(s));
  for (int i : {16, 32, set.signal_count()}) {
    if (i > set.signal_count()) continue;
    std::vector<Eigen::MatrixXd> d;
    for (const auto& x : all) d.push_back(x.leftCols(i));
    measure(d, "signals", i);
  }
  for (int n : {50, 200}) {
    std::vector<Eigen::MatrixXd> d;
    for (const auto& x : all) {
      Eigen::MatrixXd y(n, x.cols());
      for (Eigen::Index c = 0; c < x.cols(); ++c)
        for (int t = 0; t < n; ++t) {
          // Linear interpolation around the cycle.
          const double u = static_cast<double>(t) * x.rows() / n;
          const Eigen::Index k = static_cast<Eigen::Index>(u) % x.rows();
          const double w = u - std::floor(u);
          y(t, c) = (1 - w) * x(k, c) + w * x((k + 1) % x.rows(), c);
        }
      d.push_back(y);
    }
    measure(d, "samples", n);
  }
  if (args.flag("--json")) {
    print_json({{"bench", "learn"}, {"files", files.size()}, {"styles", all.size()},
                {"signals", set.signal_count()}, {"samples", set.sample_count()}, {"sources", a.sources},
                {"load_seconds", load_s}, {"learn_seconds", learn_s}, {"iterations", fit.iterations},
                {"vaf", fit.vaf}, {"scaling", scaling}},
               2);
    return 0;
  }
  std::printf("load + cycles: %zu files in %.3f s\n", files.size(), load_s);
  std::printf("learn:         %d sources, %zu styles x %d signals x %d samples: %.3f s, %d iterations, VAF %.4f\n",
              a.sources, all.size(), set.signal_count(), set.sample_count(), learn_s, fit.iterations, fit.vaf);
  std::printf("scaling:\n");
  for (const auto& r : scaling)
    std::printf("  %-8s %5.0f   %.3f s  %4d iterations  VAF %.4f\n", r["vary"].get<std::string>().c_str(),
                r["value"].get<double>(), r["seconds"].get<double>(), r["iterations"].get<int>(),
                r["vaf"].get<double>());
  return 0;
}

}  // namespace

const Command& learn_benchmark() {
  static const Command c{
      .name = "learn",
      .summary = "Time of learning a model",
      .operands = "FILE...",
      .about = "Time of learning a 3-source model from the files' averaged cycles (the default options of synergy "
               "learn), and how it grows with the number of styles, of signals and of samples per cycle (N). Loading "
               "and cycle cutting are timed separately.",
      .options = {json_option()},
      .run = bench_learn,
      .operand_completion = {Complete::capture}};
  return c;
}

}  // namespace synergy::cli
