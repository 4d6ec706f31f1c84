// synergy bench: the list of benchmarks (one file each in this directory).
#include "../commands.h"
#include "bench.h"

namespace synergy::cli {

const Command& bench_command() {
  static const Command c{
      .name = "bench",
      .summary = "Measure the speed of parts of the program",
      .about = "Measures parts of the program and prints the figures, after a line naming the machine they ran on: "
               "its CPU model, the cores online and the load average over 1, 5 and 15 minutes (other processes "
               "only slow a run down). With --json, one object with \"bench\", \"machine\": {\"cpu\", "
               "\"cores_online\", \"load_average\"} and the figures. synergy bench BENCHMARK --help shows one "
               "benchmark alone.",
      .subcommands = {&io_benchmark(), &learn_benchmark(), &starts_benchmark(), &stability_benchmark(),
                      &maps_benchmark(), &runtime_benchmark(), &navigation_benchmark(), &soak_benchmark(),
                      &video_benchmark(), &avoidance_benchmark()},
      .subcommand_kind = "benchmark"};
  return c;
}

}  // namespace synergy::cli
