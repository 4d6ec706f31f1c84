// synergy bench: the list of benchmarks (one file each in this directory).
#include "../commands.h"
#include "bench.h"

namespace synergy::cli {

const Command& bench_command() {
  static const Command c{
      .name = "bench",
      .summary = "Measure the speed of parts of the program",
      .about = "Measures the speed of parts of the program and prints the figures; with --json, one object with "
               "\"bench\" and the figures. synergy bench BENCHMARK --help shows one benchmark alone.",
      .subcommands = {&io_benchmark(), &learn_benchmark(), &starts_benchmark(), &stability_benchmark(),
                      &maps_benchmark(), &runtime_benchmark(), &navigation_benchmark(), &soak_benchmark(),
                      &video_benchmark(), &avoidance_benchmark()},
      .subcommand_kind = "benchmark"};
  return c;
}

}  // namespace synergy::cli
