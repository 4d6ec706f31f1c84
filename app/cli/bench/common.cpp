// What the benchmarks share: the machine line, the JSON output, common options and measurements.
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <numbers>
#include <thread>

#include "../args.h"
#include "bench.h"
#include "synergy/anechoic.h"
#include "synergy/learn.h"

namespace synergy::cli {

Machine this_machine() {
  Machine m;
  std::ifstream cpuinfo("/proc/cpuinfo");
  for (std::string line; std::getline(cpuinfo, line);) {
    // x86: "model name\t: AMD EPYC 7B13"; some ARM kernels give only "Hardware" or "Model".
    const size_t colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::string key = line.substr(0, colon);
    key.erase(key.find_last_not_of(" \t") + 1);
    if (key != "model name" && key != "Hardware" && key != "Model") continue;
    const size_t start = line.find_first_not_of(" \t", colon + 1);
    if (start == std::string::npos) continue;
    m.cpu = line.substr(start);
    if (key == "model name") break;
  }
  const long cores = ::sysconf(_SC_NPROCESSORS_ONLN);
  m.cores_online = cores > 0 ? static_cast<int>(cores) : 0;
  std::ifstream loadavg("/proc/loadavg");
  double l = 0;
  for (int k = 0; k < 3 && loadavg >> l; ++k) m.load_average.push_back(l);
  return m;
}

std::string machine_line(const Machine& m) {
  std::string s = "machine: " + (m.cpu.empty() ? std::string("unknown CPU") : m.cpu) + ", ";
  s += m.cores_online > 0 ? std::to_string(m.cores_online) + (m.cores_online == 1 ? " core" : " cores") + " online"
                          : "cores online unknown";
  s += ", load average";
  if (m.load_average.empty()) s += " unknown";
  char b[32];
  for (double l : m.load_average) {
    std::snprintf(b, sizeof b, " %.2f", l);
    s += b;
  }
  return s;
}

nlohmann::json machine_json(const Machine& m) {
  return {{"cpu", m.cpu.empty() ? nlohmann::json() : nlohmann::json(m.cpu)},
          {"cores_online", m.cores_online > 0 ? nlohmann::json(m.cores_online) : nlohmann::json()},
          {"load_average", m.load_average}};
}

void print_machine() {
  std::printf("%s\n", machine_line(this_machine()).c_str());
  std::fflush(stdout);
}

void print_json(nlohmann::json j, int indent) {
  j["machine"] = machine_json(this_machine());
  std::cout << j.dump(indent) << "\n";
}

Option json_option() { return flag("--json", "One JSON object: \"bench\", \"machine\" and the figures"); }

Option give_way_option() {
  return flag("--no-give-way",
              "The giving-way rule off: both of a pair slow for a predicted collision (docs/scenarios.md)");
}

Option reciprocal_sides_option() {
  return flag("--no-reciprocal-sides",
              "The reciprocal-sides rule off: each of a pair swerves by where it sees the other (docs/scenarios.md)");
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int hardware_threads() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

Option avatar_counts_option(const std::string& fallback) {
  return text("--avatars", "L", fallback, "Comma-separated avatar counts, each 1..1000000");
}

std::vector<int> avatar_counts(const Args& args) {
  std::vector<int> counts;
  const std::string list = args.value("--avatars");
  size_t start = 0;
  for (;;) {
    const size_t k = list.find(',', start);
    const std::string item = list.substr(start, k == std::string::npos ? std::string::npos : k - start);
    int v = 0;
    auto [p, ec] = std::from_chars(item.data(), item.data() + item.size(), v);
    if (ec != std::errc() || p != item.data() + item.size() || v < 1 || v > 1000000)
      throw UsageError("--avatars: expected counts 1..1000000 separated by commas, got '" + item + "'");
    counts.push_back(v);
    if (k == std::string::npos) break;
    start = k + 1;
  }
  return counts;
}

EvaluatorTiming time_evaluators(const PhaseMaps& p, const char* who) {
  const int states = 2000;
  Eigen::VectorXd out(p.signal_count());
  double sink = 0;
  auto t0 = std::chrono::steady_clock::now();
  for (int n = 0; n < states; ++n) {
    const double a = 2 * std::numbers::pi * n / states;
    p.predict(Eigen::Vector2d(std::cos(a), std::sin(a)), out);
    sink += out.sum();
  }
  EvaluatorTiming t;
  t.fast_us = 1e6 * seconds_since(t0) / states;
  // The tabulated evaluator, 50x more states (it is fast; the timer needs more work).
  t0 = std::chrono::steady_clock::now();
  for (int n = 0; n < 50 * states; ++n) {
    const double a = 2 * std::numbers::pi * n / (50 * states);
    p.predict_table(Eigen::Vector2d(std::cos(a), std::sin(a)), out);
    sink += out.sum() / 50;
  }
  t.table_us = 1e6 * seconds_since(t0) / (50 * states);
  for (int n = 0; n < states; ++n) {  // balance the sink: minus the kernel evaluator's sum
    const double a = 2 * std::numbers::pi * n / states;
    p.predict(Eigen::Vector2d(std::cos(a), std::sin(a)), out);
    sink -= out.sum();
  }
  t0 = std::chrono::steady_clock::now();
  for (int n = 0; n < states; ++n) {
    const double a = 2 * std::numbers::pi * n / states;
    for (int i = 0; i < p.signal_count(); ++i) sink -= p.predict_libsvm(i, Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  t.libsvm_us = 1e6 * seconds_since(t0) / states;
  if (std::abs(sink) > 1e-3 * states * p.signal_count()) std::fprintf(stderr, "%s: evaluators disagree\n", who);
  return t;
}

std::vector<Eigen::MatrixXd> capture_cycles(const Args& args, const std::string& bench) {
  if (args.positional().empty()) throw UsageError("bench " + bench + " needs capture files");
  return trial_cycles(build_trials(load_clips(args.positional(), LearnOptions{})));
}

double source_correlation(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const Eigen::VectorXd x = a.array() - a.mean(), y = b.array() - b.mean();
  const double d = x.norm() * y.norm();
  return d > 0 ? x.dot(y) / d : 0.0;
}

double matched_correlation(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  double best = 0;
  const int steps = 4 * static_cast<int>(b.size());
  for (int k = 0; k < steps; ++k)
    best = std::max(best, std::abs(source_correlation(a, delayed(b, static_cast<double>(k) / steps))));
  return best;
}

}  // namespace synergy::cli
