// synergy bench: one file per benchmark in this directory, each a Command (command.h) with its
// option table, and what they share. Benchmarks print their figures and the machine they ran on;
// they do not judge them.
#pragma once

#include <Eigen/Core>
#include <chrono>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../command.h"
#include "drive/phase_map.h"

namespace synergy::cli {

const Command& io_benchmark();
const Command& learn_benchmark();
const Command& starts_benchmark();
const Command& stability_benchmark();
const Command& maps_benchmark();
const Command& runtime_benchmark();
const Command& navigation_benchmark();
const Command& video_benchmark();  // video.cpp: built into synergy and synergy-render (renderer.h)
const Command& soak_benchmark();
const Command& avoidance_benchmark();

// The machine a benchmark runs on: the CPU model (/proc/cpuinfo), the cores online and the load
// average over 1, 5 and 15 minutes (/proc/loadavg); what is unknown is left empty.
struct Machine {
  std::string cpu;
  int cores_online = 0;
  std::vector<double> load_average;
};
Machine this_machine();
// "machine: AMD EPYC 7B13, 2 cores online, load average 1.52 1.31 1.20"
std::string machine_line(const Machine& m);
nlohmann::json machine_json(const Machine& m);

// Every benchmark's start in text mode: the machine line on stdout.
void print_machine();
// Every benchmark's JSON: `j` with "machine" added, on stdout (indented by `indent`, -1: one line).
void print_json(nlohmann::json j, int indent = -1);

// --json: one JSON object instead of the text.
Option json_option();
// --no-give-way, --no-reciprocal-sides: two navigation rules off (docs/scenarios.md), to compare.
Option give_way_option();
Option reciprocal_sides_option();

double seconds_since(std::chrono::steady_clock::time_point t0);

// The machine's cores (at least 1): the default of --threads.
int hardware_threads();

// --avatars L: a comma-separated list of avatar counts, each 1..1,000,000 (runtime, navigation).
Option avatar_counts_option(const std::string& fallback);
std::vector<int> avatar_counts(const Args& args);

// Time of evaluating all maps of one oscillator at states around its cycle: the shared-kernel
// evaluator, the tabulated one and libsvm's svm_predict once per map (all give the same values).
struct EvaluatorTiming {
  double fast_us = 0, libsvm_us = 0, table_us = 0;
  double speedup() const { return libsvm_us / fast_us; }
  double table_speedup() const { return libsvm_us / table_us; }
};
EvaluatorTiming time_evaluators(const PhaseMaps& p, const char* who);

// The averaged gait cycles of the capture files (the operands), cut with synergy learn's
// default options; UsageError "bench NAME needs capture files" without any.
std::vector<Eigen::MatrixXd> capture_cycles(const Args& args, const std::string& bench);

// Correlation of two sources (mean-free; the model's conventions fix their shift, sign and order).
double source_correlation(const Eigen::VectorXd& a, const Eigen::VectorXd& b);
// The largest |correlation| over circular shifts of b (quarter-sample steps): the same source up
// to the shift and sign that the delays can absorb (for odd harmonics, half a cycle is a sign).
double matched_correlation(const Eigen::VectorXd& a, const Eigen::VectorXd& b);

}  // namespace synergy::cli
