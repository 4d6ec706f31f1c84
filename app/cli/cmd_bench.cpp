// synergy bench: speed measurements that print their figures.
//   synergy bench io [--mb SIZE] [--repeat N] [--json] [FILE.bvh...]
#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <charconv>
#include <chrono>
#include <numbers>
#include <random>
#include <optional>
#include <thread>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "args.h"
#include "commands.h"
#include "resources.h"
#include "mocap/bvh.h"
#include "mocap/rotation.h"
#include "crowd/simulation.h"
#include "drive/phase_map.h"
#include "synergy/learn.h"
#include "util/file_io.h"

namespace synergy::cli {

const char* const kBenchHelp =
    "Usage: synergy bench io [--mb SIZE] [--repeat N] [--json] [FILE.bvh...]\n"
    "       synergy bench learn [--json] FILE...\n"
    "       synergy bench starts [--sources J] [--starts R] [--iterations M] [--refine STEPS] [--seed S] [--json] FILE...\n"
    "       synergy bench stability [--sources J] [--restarts R] [--iterations M] [--refine STEPS] [--seeds K]\n"
    "                               [--perturb EPS] [--json] FILE...\n"
    "       synergy bench maps [--model MODEL] [--style NAME] [--table-phases P] [--table-radii R] [--json]\n"
    "       synergy bench runtime [--avatars 1,100,1000,10000] [--threads T] [--seconds S] [--repeat R]\n"
    "                             [--no-foot-lock] [--json]\n"
    "       synergy bench navigation [--avatars 5000,10000] [--threads T] [--seconds S]\n"
    "                                [--sensing-hz HZ] [--no-give-way] [--no-reciprocal-sides] [--json]\n"
    "       synergy bench video [--avatars 50] [--size 1280x720] [--frames 150] [--codec avc1] [--json]\n"
    "       synergy bench soak [--avatars 1000] [--simulated-seconds 3600] [--threads T] [--json]\n"
    "       synergy bench avoidance SCENARIO [--runs 20] [--jitter 0.3] [--avatars N] [--duration S]\n"
    "                               [--threads T] [--sensing-hz HZ] [--no-give-way]\n"
    "                               [--no-reciprocal-sides] [--json]\n"
    "\n"
    "Benchmarks:\n"
    "  io          BVH parse throughput in MB/s (best of N runs). Without files it parses a\n"
    "              generated BVH of SIZE megabytes (default 50) with the Bandai clips' layout:\n"
    "              22 joints with 6 channels each, values written with 9 significant digits.\n"
    "  learn       Time of learning a 3-source model from the files' averaged cycles (the\n"
    "              default options of synergy learn), and how it grows with the number of\n"
    "              styles, of signals and of samples per cycle (N). Loading and cycle cutting\n"
    "              are timed separately.\n"
    "  starts      The demixing's optima: each of the starts 0..R-1 (0 PCA, 1 harmonics, then\n"
    "              random delays; default 20) run on its own for up to M passes (default 1000)\n"
    "              and refined (default: the learner's steps); the VAF of each, and the\n"
    "              correlation of its sources with the best run's (plain, and the largest\n"
    "              |correlation| over circular shifts).\n"
    "  stability   The learner as synergy learn runs it (R restarts, default 6) for seeds 1..K\n"
    "              (default 4) and for seed 1 on the data with relative noise EPS (default 1e-9,\n"
    "              what another build's rounding does): VAF and the correlation of the sources\n"
    "              with seed 1's.\n"
    "  maps        Time of training the SVR phase-space maps of all sources of a model (default:\n"
    "              the bundled one, style normal), their worst residual, and the speed of the\n"
    "              shared-kernel evaluator against calling libsvm's svm_predict once per map;\n"
    "              the tabulated evaluator the crowds use (P directions, a multiple of 256,\n"
    "              default 512; R relative radii across the annulus, 2..16, default 9): its\n"
    "              speed and its largest error against the kernel evaluator, relative to the\n"
    "              source SD, inside the annulus and beyond it.\n"
    "  runtime     Crowd steps per second of the scenario simulation with the avatars only\n"
    "              walking (oscillators + maps + style mix + kinematics + propagation; no\n"
    "              sensing, steering, coupling or emotion), a grid of avatars of the bundled\n"
    "              model walking straight on, for each avatar count, with 1 and T threads\n"
    "              (default: the machine's cores), each measured R times (default 3) for S\n"
    "              seconds (default 1): the best and the median rate; and the bytes of state per\n"
    "              avatar. The best is the rate the machine gives when nothing else takes its\n"
    "              cores. --no-foot-lock leaves out the legs' IK that keeps the feet on the floor\n"
    "              from sliding in double support.\n"
    "  navigation  Crowd simulation steps (synergy simulate's) of a plaza with one avatar per\n"
    "              25 m2 walking between random goals: milliseconds per step of the neighbour\n"
    "              grid plus navigation (eq. 11-13, emotion, follower, coupling forces), of the\n"
    "              whole step (synthesis included), and whole steps per second, for each avatar\n"
    "              count with T threads. Each avatar senses the others (neighbour search,\n"
    "              avoidance, predicted collisions, speed rule) at HZ (default 30, the\n"
    "              simulation's; 0: every step), staggered over the crowd. --no-give-way and\n"
    "              --no-reciprocal-sides as for avoidance.\n"
    "  video       Frames per second of the offline video export (simulation, VTK off-screen\n"
    "              render, read-back, encoding) for the plaza scenario with N avatars; needs an\n"
    "              X display (xvfb-run on a headless machine).\n"
    "  soak        A long run (not part of the tests): N avatars (default 1,000) in a plaza with\n"
    "              100 goals each, in groups of 100 whose Oc1 follow the group's first avatar\n"
    "              (leader coupling: velocity term 1/s, phase term 0.4, alpha 2, as lockstep-crowd;\n"
    "              no speed modulation, which would take avatars out of step), for S simulated\n"
    "              seconds (default 3,600). Checks every step that no root or oscillator is NaN\n"
    "              or infinite and every simulated second all joints; prints, every simulated\n"
    "              10 minutes and at the end, the coupled groups' Oc1 phase spread, the guard's\n"
    "              resets, the resident and peak memory (RSS) and the wall time; then whether\n"
    "              phase lock held (spread below 0.1 rad at every check after it first locked)\n"
    "              and the peak RSS at the start (after the first simulated second) and end.\n"
    "  avoidance   How robust a scenario's collision avoidance is: runs it (synergy simulate's\n"
    "              simulation) N times (default 20), run 0 as in the file, run r with the seed\n"
    "              plus r (new random start phases) and every start moved by up to M metres\n"
    "              along x and y (default 0.3); per run collisions, min_distance_m and goals\n"
    "              reached, then the runs with a collision, the worst closest approach and the\n"
    "              runs that missed a goal. Runs go in parallel on T threads. --no-give-way and\n"
    "              --no-reciprocal-sides switch off those two rules (docs/scenarios.md) to compare.\n"
    "\n"
    "Options:\n"
    "  --mb SIZE       Size of the generated BVH in MB (1..2000, default 50)\n"
    "  --repeat N      Runs per input, the best is reported (1..100, default 3)\n"
    "  --model MODEL   Model file (maps, runtime, navigation, video, avoidance; default: the\n"
    "                  bundled one)\n"
    "  --style NAME    Style whose maps are trained (maps; default normal)\n"
    "  --avatars L     Comma-separated avatar counts (runtime, navigation); one count (video,\n"
    "                  soak, and avoidance of a generated scenario)\n"
    "  --threads T     Worker threads (runtime, navigation, soak, avoidance; default: the cores)\n"
    "  --seconds S     Seconds measured per count (runtime default 1, navigation default 2)\n"
    "  --sensing-hz HZ How often each avatar senses the others (navigation, avoidance; default 30)\n"
    "  --simulated-seconds S  Simulated time of the soak (1..1,000,000, default 3,600)\n"
    "  --runs N        Runs of the scenario (avoidance; 1..10,000, default 20)\n"
    "  --jitter M      Largest start displacement in metres (avoidance; 0..100, default 0.3)\n"
    "  --duration S    Simulated seconds per run (avoidance; default: the scenario's)\n"
    "  --size WxH      Frame size (video; default 1280x720)\n"
    "  --frames N      Frames rendered (video; default 150)\n"
    "  --codec C       Video codec FOURCC (video; default avc1)\n"
    "  --sources J     Sources (starts, stability; default 3)\n"
    "  --starts R      Starts run one by one (starts; default 20)\n"
    "  --restarts R    Restarts of each learn (stability; default 6)\n"
    "  --iterations M  Pass cap (starts default 1000; stability default 150)\n"
    "  --refine STEPS  Levenberg-Marquardt steps after the passes (default: the learner's)\n"
    "  --seeds K       Seeds 1..K (stability; default 4)\n"
    "  --perturb EPS   Relative noise added to the data (stability; default 1e-9)\n"
    "  --json          One JSON object: io {\"bench\", \"bytes\", \"seconds\", \"mb_per_s\"};\n"
    "                  learn {\"bench\", \"load_seconds\", \"learn_seconds\", \"vaf\", \"scaling\": [...]};\n"
    "                  the others {\"bench\", ...} with their figures\n";

namespace {

// A walking-like clip of 22 joints x 6 channels, enough frames for `bytes` of BVH text.
std::string generated_bvh(double megabytes) {
  Clip clip;
  clip.source = "generated.bvh";
  clip.frame_time_s = 1.0 / 30;
  const std::vector<Channel> six = {Channel::Xposition, Channel::Yposition, Channel::Zposition,
                                    Channel::Zrotation, Channel::Xrotation, Channel::Yrotation};
  for (int j = 0; j < 22; ++j) {
    Joint joint;
    joint.name = "joint_" + std::to_string(j);
    joint.parent = j == 0 ? -1 : (j - 1) / 2;
    joint.offset = Eigen::Vector3d(10.0 + j, 0.5 * j, -0.25 * j);
    joint.channels = six;
    if (j >= 11) joint.end_site = Eigen::Vector3d(1, 2, 3);
    clip.skeleton.joints.push_back(joint);
  }
  const double bytes_per_frame = 22 * 6 * 11.0;
  const int frames = static_cast<int>(megabytes * 1e6 / bytes_per_frame) + 1;
  clip.resize(frames);
  for (int f = 0; f < frames; ++f)
    for (int j = 0; j < 22; ++j) {
      const double t = f / 30.0;
      clip.translation(f, j) += Eigen::Vector3d(std::sin(t + j), std::cos(t), 0.1 * t);
      const Eigen::Vector3d v(0.3 * std::sin(6 * t + j), 0.2 * std::cos(6 * t), 0.4 * std::sin(t * j));
      clip.rotation(f, j) = quat_exp(v);
    }
  return format_bvh(clip);
}

double best_parse_seconds(const std::string& text, const std::string& name, int repeat) {
  double best = 1e300;
  for (int r = 0; r < repeat; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    Clip c = parse_bvh(text, name);
    const auto t1 = std::chrono::steady_clock::now();
    if (c.frame_count() < 0) std::abort();  // keeps the parse from being optimised away
    best = std::min(best, std::chrono::duration<double>(t1 - t0).count());
  }
  return best;
}

int bench_io(const Args& args) {
  const int repeat = args.integer("--repeat", 3, 1, 100);
  std::vector<std::pair<std::string, std::string>> inputs;
  if (args.positional().size() > 1) {
    for (size_t i = 1; i < args.positional().size(); ++i)
      inputs.emplace_back(args.positional()[i], read_text_file(args.positional()[i]));
  } else {
    inputs.emplace_back("generated.bvh", generated_bvh(args.number("--mb", 50, 1, 2000)));
  }
  double bytes = 0, seconds = 0;
  for (const auto& [name, text] : inputs) {
    bytes += static_cast<double>(text.size());
    seconds += best_parse_seconds(text, name, repeat);
  }
  const double mbps = bytes / 1e6 / seconds;
  if (args.flag("--json")) {
    std::cout << nlohmann::json{{"bench", "io"}, {"files", inputs.size()}, {"bytes", bytes},
                                {"seconds", seconds}, {"mb_per_s", mbps}}
                     .dump()
              << "\n";
  } else {
    std::printf("BVH parse: %zu file(s), %.1f MB in %.3f s = %.1f MB/s (best of %d)\n",
                inputs.size(), bytes / 1e6, seconds, mbps, repeat);
  }
  return 0;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int bench_learn(const Args& args) {
  std::vector<std::string> files(args.positional().begin() + 1, args.positional().end());
  if (files.empty()) throw UsageError("bench learn needs capture files");
  LearnOptions o;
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
    std::cout << nlohmann::json{{"bench", "learn"}, {"files", files.size()}, {"styles", all.size()},
                                {"signals", set.signal_count()}, {"samples", set.sample_count()},
                                {"sources", a.sources}, {"load_seconds", load_s}, {"learn_seconds", learn_s},
                                {"iterations", fit.iterations}, {"vaf", fit.vaf}, {"scaling", scaling}}
                     .dump(2)
              << "\n";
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

// Time of evaluating all maps of one oscillator at states around its cycle: the shared-kernel
// evaluator against libsvm's svm_predict once per map (both give the same values).
struct EvaluatorTiming {
  double fast_us = 0, libsvm_us = 0, table_us = 0;
  double speedup() const { return libsvm_us / fast_us; }
  double table_speedup() const { return libsvm_us / table_us; }
};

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

int bench_maps(const Args& args) {
  const std::string path = args.value("--model", default_model_path());
  const Model m = load_model(path);
  const std::string style = args.value("--style", "normal");
  const int s = m.find_style(style);
  if (s < 0) throw UsageError("no style '" + style + "' in " + path);
  const VdpParams osc{2.0, 1.0, omega0_for_period(1.0 / m.styles[s].frequency_hz, 2.0, 1.0)};
  auto t0 = std::chrono::steady_clock::now();
  std::vector<PhaseMaps> maps;
  double worst = 0;
  PhaseMapOptions options;
  options.table_phases = args.integer("--table-phases", options.table_phases, 256, 8192);
  options.table_radii = args.integer("--table-radii", options.table_radii, 2, 16);
  if (options.table_phases % 256 != 0) throw UsageError("--table-phases: expected a multiple of 256");
  for (int j = 0; j < m.source_count(); ++j) maps.emplace_back(m.sources.col(j), m.delays.col(j), osc, options);
  const double train_s = seconds_since(t0);
  for (const auto& p : maps) worst = std::max(worst, p.residual_rms().maxCoeff());
  // The tabulated evaluator against the kernel one, every source, in and beyond the annulus.
  TableError table;
  std::size_t table_bytes = 0;
  for (const auto& p : maps) {
    const TableError e = p.table_error();
    table.annulus = std::max(table.annulus, e.annulus);
    table.beyond = std::max(table.beyond, e.beyond);
    table.inputs += e.inputs;
    table_bytes += p.table_bytes();
  }
  const EvaluatorTiming timing = time_evaluators(maps.front(), "bench maps");
  const PhaseMaps& p = maps.front();
  const double speedup = timing.speedup();
  if (args.flag("--json")) {
    std::cout << nlohmann::json{{"bench", "maps"}, {"maps", m.source_count() * m.signal_count()},
                                {"train_seconds", train_s}, {"worst_residual", worst},
                                {"fast_us_per_oscillator", timing.fast_us},
                                {"libsvm_us_per_oscillator", timing.libsvm_us},
                                {"fast_vs_libsvm_speedup", speedup},
                                {"table_us_per_oscillator", timing.table_us},
                                {"table_vs_libsvm_speedup", timing.table_speedup()},
                                {"table_error_annulus", table.annulus},
                                {"table_error_beyond", table.beyond},
                                {"table_error_inputs", table.inputs},
                                {"table_bytes", table_bytes}}
                     .dump(2)
              << "\n";
    return 0;
  }
  std::printf("train:    %d maps (%d sources x %d signals) in %.3f s, worst residual %.4f of the source SD\n",
              m.source_count() * m.signal_count(), m.source_count(), m.signal_count(), train_s, worst);
  std::printf("evaluate: all %d maps of one oscillator: shared kernels %.1f us, svm_predict per map %.1f us: %.1fx\n",
              p.signal_count(), timing.fast_us, timing.libsvm_us, speedup);
  std::printf("table:    %.3f us (%.0fx svm_predict, %.1fx shared kernels), %zu bytes for %d sources;\n"
              "          max error vs shared kernels %.2e of the source SD in the annulus, %.2e beyond it"
              " (%d inputs each)\n",
              timing.table_us, timing.table_speedup(), timing.fast_us / timing.table_us, table_bytes,
              m.source_count(), table.annulus, table.beyond, table.inputs);
  return 0;
}

// --avatars: a comma-separated list of avatar counts, each 1..1,000,000.
std::vector<int> avatar_counts(const Args& args, const std::string& fallback) {
  std::vector<int> counts;
  const std::string list = args.value("--avatars", fallback);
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

int bench_runtime(const Args& args) {
  const Model m = load_model(args.value("--model", default_model_path()));
  const std::vector<int> counts = avatar_counts(args, "1,100,1000,10000");
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = args.integer("--threads", hw, 1, 256);
  const double seconds = args.number("--seconds", 1.0, 0.05, 600);
  const int repeat = args.integer("--repeat", 3, 1, 100);
  std::vector<std::string> styles;
  for (const char* name : {"normal", "sad", "happy", "proud"})
    if (m.find_style(name) >= 0) styles.push_back(name);
  if (styles.empty()) styles.push_back(m.styles.front().name);
  const std::vector<PhaseMaps> maps = train_maps(m, style_mix(m, m.find_style(styles.front())));
  nlohmann::json results = nlohmann::json::array();
  std::size_t bytes = 0;
  std::vector<int> thread_counts = {1};
  if (threads > 1) thread_counts.push_back(threads);
  double target_rate = -1;  // the best rate of 10,000 avatars on 2 threads, when measured
  // The scenario simulation's own step, with the avatars only walking (no sensing, steering,
  // coupling or emotion): synthesis, propagation and the oscillators.
  SimulationOptions options;
  options.interaction = false;
  options.lock_feet = !args.flag("--no-foot-lock");
  if (!args.flag("--json")) std::printf("foot locking: %s\n", options.lock_feet ? "on" : "off (--no-foot-lock)");
  for (int n : counts)
    for (int t : thread_counts) {
      const Scenario grid = walking_grid_scenario(styles, n, 2 * m.hip_height / options.units_per_m, 1);
      Simulation crowd(m, grid, maps, options);
      bytes = bytes_per_avatar(crowd.state());
      crowd.step(t);  // warm-up
      // Each repeat for `seconds`: other processes on the machine only ever slow a repeat down,
      // so the best shows the machine's own rate and the median how steady it was.
      std::vector<double> rates;
      for (int r = 0; r < repeat; ++r) {
        long steps = 0;
        const auto t0 = std::chrono::steady_clock::now();
        while (seconds_since(t0) < seconds || steps == 0) {
          crowd.step(t);
          ++steps;
        }
        rates.push_back(static_cast<double>(steps) * n / seconds_since(t0));
      }
      std::sort(rates.begin(), rates.end());
      const double best = rates.back(), median = rates[rates.size() / 2];
      results.push_back({{"avatars", n}, {"threads", t}, {"avatar_steps_per_s", best},
                         {"median_avatar_steps_per_s", median}, {"repeats", repeat}});
      if (!args.flag("--json"))
        std::printf("%6d avatars, %d thread(s): %10.0f avatar-steps/s (%.1f steps/s of the crowd; "
                    "median of %d: %.0f)\n",
                    n, t, best, best / n, repeat, median);
      if (n == 10000 && t == 2) target_rate = best;
    }
  const EvaluatorTiming timing = time_evaluators(maps.front(), "bench runtime");
  const double speedup = timing.speedup();
  if (args.flag("--json")) {
    std::cout << nlohmann::json{{"results", results}, {"bytes_per_avatar", bytes},
                                {"fast_vs_libsvm_speedup", speedup},
                                {"table_vs_libsvm_speedup", timing.table_speedup()}, {"dt_s", Scenario{}.dt_s},
                                {"foot_lock", options.lock_feet}}
                     .dump(2)
              << "\n";
  } else {
    std::printf("state: %zu bytes per avatar; maps: shared kernels %.1fx faster than svm_predict per map, the"
                " crowd's table %.0fx\n",
                bytes, speedup, timing.table_speedup());
    if (target_rate >= 0)
      std::printf("target: >= 1000000 avatar-steps/s with 10000 avatars on 2 threads: %s (best %.0f)\n",
                  target_rate >= 1e6 ? "met" : "not met", target_rate);
  }
  return 0;
}

int bench_navigation(const Args& args) {
  const Model m = load_model(args.value("--model", default_model_path()));
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = args.integer("--threads", hw, 1, 256);
  const double seconds = args.number("--seconds", 2.0, 0.05, 600);
  const std::vector<PhaseMaps> maps = train_maps(m, style_mix(m, neutral_style(m)));
  const std::vector<int> counts = avatar_counts(args, "5000,10000");
  SimulationOptions options;
  options.navigation.sensing_hz = args.number("--sensing-hz", options.navigation.sensing_hz, 0, 1e6);
  options.navigation.give_way = !args.flag("--no-give-way");
  options.navigation.reciprocal_sides = !args.flag("--no-reciprocal-sides");
  nlohmann::json results = nlohmann::json::array();
  for (int n : counts) {
    Scenario s;
    s.name = "bench-plaza";
    ScenarioGenerator g;
    g.type = "plaza";
    g.avatars = n;
    g.size_m = std::sqrt(25.0 * n);
    g.styles = {"normal", "happy", "sad"};
    s.avatars = generate_avatars(g, 1);
    s.generator = g;
    Simulation sim(m, s, maps, options);
    sim.step(threads);  // warm-up
    const SimulationTiming before = sim.timing();
    const auto t0 = std::chrono::steady_clock::now();
    long steps = 0;
    while (seconds_since(t0) < seconds || steps < 3) {
      sim.step(threads);
      ++steps;
    }
    const double wall = seconds_since(t0);
    const SimulationTiming& t = sim.timing();
    const double nav_ms = 1e3 * (t.grid_s - before.grid_s + t.navigation_s - before.navigation_s) / steps;
    const double step_ms = 1e3 * wall / steps;
    results.push_back({{"avatars", n}, {"threads", threads}, {"sensing_hz", sim.sensing_hz()},
                       {"navigation_ms_per_step", nav_ms}, {"step_ms", step_ms}, {"steps_per_s", steps / wall}});
    if (!args.flag("--json"))
      std::printf("%6d avatars, %d thread(s), sensing at %.3g Hz: grid + navigation %.3f ms/step; whole step %.2f ms ="
                  " %.1f steps/s\n",
                  n, threads, sim.sensing_hz(), nav_ms, step_ms, steps / wall);
  }
  if (args.flag("--json")) std::cout << nlohmann::json{{"bench", "navigation"}, {"results", results}}.dump(2) << "\n";
  return 0;
}

// One scenario run many times from slightly different starts (perturbed_scenario): how robust
// its collision avoidance is.
int bench_avoidance(const Args& args) {
  if (args.positional().size() != 2) throw UsageError("bench avoidance: expected one scenario file");
  const std::string path = args.positional()[1];
  Scenario base = load_scenario(path);
  if (args.has("--avatars")) base = with_avatar_count(base, args.integer("--avatars", 0, 1, 1000000), path);
  if (args.has("--duration")) base.duration_s = args.number("--duration", 0, 0.01, 1e6);
  const int runs = args.integer("--runs", 20, 1, 10000);
  const double jitter = args.number("--jitter", 0.3, 0, 100);
  const Model model = load_crowd_model(args.value("--model", default_model_path()));
  const std::vector<PhaseMaps> maps = train_maps(model, style_mix(model, neutral_style(model)));
  SimulationOptions options;
  options.navigation.sensing_hz = args.number("--sensing-hz", options.navigation.sensing_hz, 0, 1e6);
  options.navigation.give_way = !args.flag("--no-give-way");
  options.navigation.reciprocal_sides = !args.flag("--no-reciprocal-sides");
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = std::min(args.integer("--threads", hw, 1, 256), runs);
  std::vector<SimulationMetrics> metrics(static_cast<size_t>(runs));
  std::vector<std::uint64_t> seeds(static_cast<size_t>(runs));
  // The scenario's own problems (a style the model lacks, ...) are reported before any run starts.
  const double sensing_hz = Simulation(model, base, maps, options).sensing_hz();
  std::atomic<int> next{0};
  std::mutex failure_mutex;
  std::exception_ptr failure;  // the first run that threw; the others stop taking runs
  auto work = [&] {
    try {
      for (int r = next++; r < runs; r = next++) {
        const Scenario s = perturbed_scenario(base, r, jitter);
        Simulation sim(model, s, maps, options);
        const long long steps = std::llround(s.duration_s / s.dt_s);
        for (long long k = 0; k < steps; ++k) sim.step(1);
        metrics[static_cast<size_t>(r)] = sim.metrics();
        seeds[static_cast<size_t>(r)] = s.seed;
      }
    } catch (...) {
      const std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      next = runs;
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  nlohmann::json results = nlohmann::json::array();
  int with_collisions = 0, missing = 0, worst_run = -1;
  long long collisions = 0;
  double worst = 1e300;
  for (int r = 0; r < runs; ++r) {
    const SimulationMetrics& m = metrics[static_cast<size_t>(r)];
    with_collisions += m.collisions > 0;
    collisions += m.collisions;
    missing += m.goals_reached < m.goals_total;
    if (m.min_distance_m && *m.min_distance_m < worst) {
      worst = *m.min_distance_m;
      worst_run = r;
    }
    results.push_back({{"run", r}, {"seed", seeds[static_cast<size_t>(r)]}, {"collisions", m.collisions},
                       {"min_distance_m", m.min_distance_m ? nlohmann::json(*m.min_distance_m) : nlohmann::json()},
                       {"goals_reached", m.goals_reached}, {"goals_total", m.goals_total}});
  }
  const nlohmann::json worst_json = worst_run >= 0 ? nlohmann::json(worst) : nlohmann::json();
  if (args.flag("--json")) {
    std::cout << nlohmann::json{{"bench", "avoidance"}, {"scenario", base.name}, {"avatars", base.avatars.size()},
                                {"runs", runs}, {"jitter_m", jitter}, {"sensing_hz", sensing_hz},
                                {"give_way", options.navigation.give_way},
                                {"reciprocal_sides", options.navigation.reciprocal_sides},
                                {"results", results}, {"runs_with_collisions", with_collisions},
                                {"collisions", collisions}, {"worst_min_distance_m", worst_json},
                                {"runs_missing_goals", missing}}
                     .dump(2)
              << "\n";
    return 0;
  }
  auto metres = [](const nlohmann::json& v) {
    char b[32] = "null";
    if (!v.is_null()) std::snprintf(b, sizeof b, "%.3f", v.get<double>());
    return std::string(b);
  };
  std::printf("avoidance: %s, %zu avatars, %d runs (run 0 as in the file; run r: seed + r, starts moved by up to"
              " %.2f m), sensing at %.3g Hz; give-way %s, reciprocal sides %s\n",
              base.name.c_str(), base.avatars.size(), runs, jitter, sensing_hz, options.navigation.give_way ? "on" : "off",
              options.navigation.reciprocal_sides ? "on" : "off");
  for (const auto& r : results)
    std::printf("run %4d  seed %llu  collisions %lld  closest %s m  goals %d of %d\n", r["run"].get<int>(),
                static_cast<unsigned long long>(r["seed"].get<std::uint64_t>()), r["collisions"].get<long long>(),
                metres(r["min_distance_m"]).c_str(), r["goals_reached"].get<int>(), r["goals_total"].get<int>());
  std::printf("runs with collisions: %d of %d (%lld collisions in all); worst closest approach %s m (run %d);"
              " runs missing a goal: %d\n",
              with_collisions, runs, collisions, metres(worst_json).c_str(), worst_run, missing);
  return 0;
}

// Correlation of two sources (mean-free; the model's conventions fix their shift, sign and order).
double source_correlation(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const Eigen::VectorXd x = a.array() - a.mean(), y = b.array() - b.mean();
  const double d = x.norm() * y.norm();
  return d > 0 ? x.dot(y) / d : 0.0;
}

// The largest |correlation| over circular shifts of b (quarter-sample steps): the same source up
// to the shift and sign that the delays can absorb (for odd harmonics, half a cycle is a sign).
double matched_correlation(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  double best = 0;
  const int steps = 4 * static_cast<int>(b.size());
  for (int k = 0; k < steps; ++k)
    best = std::max(best, std::abs(source_correlation(a, delayed(b, static_cast<double>(k) / steps))));
  return best;
}

// The averaged gait cycles of the capture files after the bench's name, cut with synergy learn's
// default options.
std::vector<Eigen::MatrixXd> capture_cycles(const Args& args, const std::string& bench) {
  const std::vector<std::string> files(args.positional().begin() + 1, args.positional().end());
  if (files.empty()) throw UsageError("bench " + bench + " needs capture files");
  return trial_cycles(build_trials(load_clips(files, LearnOptions{})));
}

// Every start of the demixing run on its own to convergence: the spread of the optima (VAF) and
// how well the sources agree with the best one's.
int bench_starts(const Args& args) {
  const std::vector<Eigen::MatrixXd> data = capture_cycles(args, "starts");
  AnechoicOptions a;
  a.sources = args.integer("--sources", 3, 1, 16);
  a.max_iterations = args.integer("--iterations", 1000, 1, 100000);
  a.refine_steps = args.integer("--refine", -1, -1, 100000);
  a.seed = static_cast<unsigned>(args.integer("--seed", 1, 0, 2147483647));
  const int starts = args.integer("--starts", 20, 1, 10000);
  struct Run {
    int start;
    double vaf, seconds;
    int iterations;
    Eigen::MatrixXd sources;
  };
  std::vector<Run> runs;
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
    std::cout << nlohmann::json{{"bench", "starts"}, {"styles", data.size()}, {"sources", a.sources},
                                {"refine_steps", a.refine_steps}, {"best_vaf", vafs.back()},
                                {"median_vaf", vafs[vafs.size() / 2]}, {"worst_vaf", vafs.front()},
                                {"near_best", near}, {"near_best_min_correlation", worst}, {"runs", out_runs}}
                     .dump(2)
              << "\n";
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

// The learner as synergy learn runs it (all restarts, keep the best), for several seeds and on
// slightly perturbed data: how far its sources move (correlation with the first seed's).
int bench_stability(const Args& args) {
  const std::vector<Eigen::MatrixXd> data = capture_cycles(args, "stability");
  AnechoicOptions a;
  a.sources = args.integer("--sources", a.sources, 1, 16);
  a.restarts = args.integer("--restarts", a.restarts, 1, 1000);
  a.max_iterations = args.integer("--iterations", a.max_iterations, 1, 100000);
  a.refine_steps = args.integer("--refine", a.refine_steps, -1, 100000);
  const int seeds = args.integer("--seeds", 4, 1, 1000);
  const double eps = args.number("--perturb", 1e-9, 0, 1);
  struct Run {
    std::string what;
    double vaf, seconds;
    Eigen::MatrixXd sources;
  };
  std::vector<Run> runs;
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
    std::cout << nlohmann::json{{"bench", "stability"}, {"sources", a.sources}, {"restarts", a.restarts},
                                {"refine_steps", a.refine_steps}, {"perturbation", eps}, {"runs", out},
                                {"min_correlation", worst}, {"min_matched_correlation", worst_matched}}
                     .dump(2)
              << "\n";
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



// Resident and peak resident memory of this process, MB (/proc/self/status VmRSS, VmHWM).
std::pair<double, double> rss_mb() {
  double rss = 0, peak = 0;
  std::FILE* f = std::fopen("/proc/self/status", "r");
  if (!f) return {0, 0};
  char line[256];
  while (std::fgets(line, sizeof line, f)) {
    long kb = 0;
    if (std::sscanf(line, "VmRSS: %ld kB", &kb) == 1) rss = kb / 1024.0;
    if (std::sscanf(line, "VmHWM: %ld kB", &kb) == 1) peak = kb / 1024.0;
  }
  std::fclose(f);
  return {rss, peak};
}

// The soak's crowd: a plaza of n avatars with 100 goals each, in groups of 100 led by their
// first member (the lock-step scenario's coupling).
Scenario soak_scenario(int n, double seconds) {
  Scenario s;
  s.name = "soak-plaza";
  s.duration_s = seconds;
  s.alpha = 2.0;
  ScenarioGenerator g;
  g.type = "plaza";
  g.avatars = n;
  g.size_m = std::sqrt(25.0 * n);
  g.goals = 100;
  s.avatars = generate_avatars(g, s.seed);
  s.generator = g;
  for (int a = 0; a < n; ++a) s.avatars[static_cast<size_t>(a)].group = a / 100;
  // Each group locked to its first avatar as lockstep-crowd locks (velocity term 1/s, phase term
  // 0.4). Speed modulation is off: it sets an avatar's eigenfrequency, so one that slows for
  // another ahead falls out of step (measured, 60 s: spread 1.2-3.1 rad with it, 0.02-0.03 without).
  s.speed_control = false;
  for (int leader = 0; leader < n; leader += 100) {
    if (leader + 1 >= n) continue;
    Coupling c;
    c.group = leader / 100;
    c.mode = Coupling::Mode::leader;
    c.leader = leader;
    c.strength = 1.0;
    c.phase_gain = 0.4;
    s.couplings.push_back(c);
  }
  return s;
}

bool all_finite(const Simulation& sim, bool joints) {
  for (int a = 0; a < sim.size(); ++a) {
    if (!sim.root_m(a).allFinite()) return false;
    for (const OscState& o : sim.oscillators(a))
      if (!std::isfinite(o.y) || !std::isfinite(o.v)) return false;
    if (joints)
      for (const Eigen::Vector3d& q : sim.pose(a).positions)
        if (!q.allFinite()) return false;
  }
  return true;
}

int bench_soak(const Args& args) {
  const Model m = load_model(args.value("--model", default_model_path()));
  const int n = args.integer("--avatars", 1000, 1, 1000000);
  const double seconds = args.number("--simulated-seconds", 3600, 1, 1e6);
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = args.integer("--threads", hw, 1, 256);
  const bool json = args.flag("--json");
  const std::vector<PhaseMaps> maps = train_maps(m, style_mix(m, neutral_style(m)));
  const Scenario s = soak_scenario(n, seconds);
  Simulation sim(m, s, maps);
  const long long steps = std::llround(seconds / sim.dt_s());
  const long long per_second = std::llround(1 / sim.dt_s());
  const long long per_report = 600 * per_second;
  long long bad_steps = 0;
  double first_bad_s = -1;
  std::optional<double> locked_since_s;  // first check with the spread below the threshold
  double worst_spread_locked = 0;        // largest spread at the checks after that
  const double threshold = SimulationOptions{}.sync_threshold_rad;
  std::pair<double, double> start_rss{0, 0};
  nlohmann::json reports = nlohmann::json::array();
  if (!json)
    std::printf("soak: %d avatars in %zu coupled groups, %.0f s simulated = %lld steps of %.4f s, %d thread(s)\n", n,
                s.couplings.size(), seconds, steps, sim.dt_s(), threads);
  const auto t0 = std::chrono::steady_clock::now();
  for (long long k = 1; k <= steps; ++k) {
    sim.step(threads);
    const bool second = k % per_second == 0;
    if (!all_finite(sim, second)) {
      if (bad_steps++ == 0) first_bad_s = sim.time_s();
    }
    if (!second && k != steps) continue;
    const double spread = sim.metrics().phase_spread_rad;
    if (locked_since_s) worst_spread_locked = std::max(worst_spread_locked, spread);
    else if (!s.couplings.empty() && spread < threshold) locked_since_s = sim.time_s();
    if (k == per_second) {
      start_rss = rss_mb();
      if (!json)  // printed at once, so that a run stopped early still has it
        std::printf("  start (after 1 simulated s): RSS %.1f MB, peak %.1f MB\n", start_rss.first, start_rss.second);
    }
    if (k % per_report == 0 || k == steps) {
      const auto [rss, peak] = rss_mb();
      const GuardCounts g = sim.metrics().guard;
      reports.push_back({{"simulated_s", sim.time_s()}, {"wall_s", seconds_since(t0)}, {"rss_mb", rss},
                         {"peak_rss_mb", peak}, {"phase_spread_rad", spread}, {"non_finite_steps", bad_steps},
                         {"oscillator_resets", g.resets()}});
      if (!json)
        std::printf("  t %7.0f s  wall %7.1f s  RSS %7.1f MB  peak %7.1f MB  spread %.4f rad  non-finite steps %lld"
                    "  resets %lld\n",
                    sim.time_s(), seconds_since(t0), rss, peak, spread, bad_steps, g.resets());
      std::fflush(stdout);
    }
  }
  const auto end_rss = rss_mb();
  const bool lock_holds = locked_since_s && worst_spread_locked < threshold;
  const SimulationMetrics mt = sim.metrics();
  if (json) {
    std::cout << nlohmann::json{{"bench", "soak"}, {"avatars", n}, {"simulated_s", sim.time_s()},
                                {"steps", mt.steps}, {"threads", threads}, {"wall_s", seconds_since(t0)},
                                {"non_finite_steps", bad_steps},
                                {"first_non_finite_s", bad_steps ? nlohmann::json(first_bad_s) : nlohmann::json()},
                                {"phase_lock_holds", lock_holds},
                                {"locked_since_s", locked_since_s ? nlohmann::json(*locked_since_s) : nlohmann::json()},
                                {"worst_spread_after_lock_rad", worst_spread_locked},
                                {"oscillator_resets", mt.guard.resets()},
                                {"substepped_steps", mt.guard.substepped_steps},
                                {"start_peak_rss_mb", start_rss.second}, {"end_peak_rss_mb", end_rss.second},
                                {"end_rss_mb", end_rss.first}, {"reports", reports}}
                     .dump(2)
              << "\n";
  } else {
    std::printf("NaN/inf: %s\n", bad_steps ? ("in " + std::to_string(bad_steps) + " steps, first at " +
                                               std::to_string(first_bad_s) + " s").c_str()
                                            : "none (roots and oscillators every step, all joints every second)");
    if (locked_since_s)
      std::printf("phase lock: %s (locked at %.0f s; largest spread since %.4f rad, threshold %.2f)\n",
                  lock_holds ? "holds" : "LOST", *locked_since_s, worst_spread_locked, threshold);
    else
      std::printf("phase lock: never reached (spread %.4f rad at the end, threshold %.2f)\n", mt.phase_spread_rad,
                  threshold);
    std::printf("oscillator guard: %lld resets, %lld steps sub-stepped\n", mt.guard.resets(),
                mt.guard.substepped_steps);
    std::printf("peak RSS: %.1f MB at the start (after 1 simulated s), %.1f MB at the end (RSS now %.1f MB)\n",
                start_rss.second, end_rss.second, end_rss.first);
    std::printf("goals reached: %d of %d avatars; collisions %lld; wall %.1f s\n", mt.goals_reached, mt.goals_total,
                mt.collisions, seconds_since(t0));
  }
  return bad_steps == 0 ? 0 : 1;
}
}  // namespace

int run_bench(const std::vector<std::string>& argv) {
  if (!argv.empty() && argv[0] == "video") return run_bench_video({argv.begin() + 1, argv.end()});
  Args args(argv, {"--json", "--no-give-way", "--no-reciprocal-sides", "--no-foot-lock"},
            {"--mb", "--repeat", "--model", "--style", "--avatars", "--threads", "--seconds", "--table-phases",
             "--table-radii", "--sources", "--iterations", "--refine", "--seed", "--starts", "--restarts", "--seeds",
             "--perturb", "--simulated-seconds", "--sensing-hz", "--runs", "--jitter", "--duration"});
  const char* const kList = "(io, learn, starts, stability, maps, runtime, navigation, soak, video, avoidance)";
  if (args.positional().empty()) throw UsageError(std::string("which benchmark? ") + kList);
  if (args.positional()[0] == "io") return bench_io(args);
  if (args.positional()[0] == "learn") return bench_learn(args);
  if (args.positional()[0] == "starts") return bench_starts(args);
  if (args.positional()[0] == "stability") return bench_stability(args);
  if (args.positional()[0] == "maps") return bench_maps(args);
  if (args.positional()[0] == "runtime") return bench_runtime(args);
  if (args.positional()[0] == "navigation") return bench_navigation(args);
  if (args.positional()[0] == "soak") return bench_soak(args);
  if (args.positional()[0] == "avoidance") return bench_avoidance(args);
  throw UsageError("unknown benchmark '" + args.positional()[0] + "' " + kList);
}

}  // namespace synergy::cli
