// synergy bench io: BVH parse throughput.
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "bench.h"
#include "mocap/bvh.h"
#include "mocap/rotation.h"
#include "util/file_io.h"

namespace synergy::cli {

namespace {

// A walking-like clip of 22 joints x 6 channels, enough frames for `megabytes` of BVH text.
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
  const int repeat = args.integer("--repeat");
  std::vector<std::pair<std::string, std::string>> inputs;
  if (!args.positional().empty()) {
    for (const std::string& path : args.positional()) inputs.emplace_back(path, read_text_file(path));
  } else {
    inputs.emplace_back("generated.bvh", generated_bvh(args.number("--mb")));
  }
  if (!args.flag("--json")) print_machine();
  double bytes = 0, seconds = 0;
  for (const auto& [name, text] : inputs) {
    bytes += static_cast<double>(text.size());
    seconds += best_parse_seconds(text, name, repeat);
  }
  const double mbps = bytes / 1e6 / seconds;
  if (args.flag("--json")) {
    print_json({{"bench", "io"}, {"files", inputs.size()}, {"bytes", bytes}, {"seconds", seconds}, {"mb_per_s", mbps}});
  } else {
    std::printf("BVH parse: %zu file(s), %.1f MB in %.3f s = %.1f MB/s (best of %d)\n", inputs.size(), bytes / 1e6,
                seconds, mbps, repeat);
  }
  return 0;
}

}  // namespace

const Command& io_benchmark() {
  static const Command c{
      .name = "io",
      .summary = "BVH parse throughput",
      .operands = "[FILE.bvh...]",
      .about = "BVH parse throughput in MB/s (best of N runs). Without files it parses a generated BVH of SIZE "
               "megabytes with the Bandai clips' layout: 22 joints with 6 channels each, values written with 9 "
               "significant digits.",
      .options = {number("--mb", "SIZE", 1, 2000, 50, "Size of the generated BVH in MB"),
                  integer("--repeat", "N", 1, 100, 3, "Runs per input, the best is reported"), json_option()},
      .run = bench_io,
      .operand_completion = {Complete::bvh}};
  return c;
}

}  // namespace synergy::cli
