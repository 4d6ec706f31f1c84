// synergy: the headless front end. One file per subcommand; this file only dispatches and turns
// errors into one line on stderr with a non-zero exit status.
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "args.h"
#include "commands.h"
#include "synergy_version.h"

namespace {

const char* const kHelp =
    "Usage: synergy COMMAND [OPTIONS] [ARGS]\n"
    "\n"
    "Synergy Studio's command line: learn synergies from motion capture and animate with them.\n"
    "\n"
    "Commands:\n"
    "  info        Report joints, frames, frame rate, scale, feet and gait cycles of capture files\n"
    "  learn       Learn a synergy model (sources, delays, style weights) from capture files\n"
    "  compare     VAF of the anechoic model against PCA, ICA and Fourier for 1..K components\n"
    "  export-csv  Write a model's sources, delays, weights and means as CSV\n"
    "  evaluate    How faithful synthesized walking (oscillators, SVR maps) is to the capture\n"
    "  simulate    Run a crowd scenario: coupled, navigating, emotional avatars; print metrics\n"
    "  render      Render a scenario to a video file (H.264 .mp4 by default; needs an X display)\n"
    "  bench       Measure the speed of parts of the program (io, learn, maps, runtime, navigation,\n"
    "              video)\n"
    "\n"
    "Options:\n"
    "  -h, --help     Show this help (synergy COMMAND --help for a command's own)\n"
    "  --version      Print the version\n"
    "\n"
    "Environment:\n"
    "  SYNERGY_RESOURCES_DIR  Directory with the bundled models/ and scenarios/ (default: the\n"
    "                         installed share/synergy-studio beside the program's bin/)\n";

struct Command {
  const char* name;
  int (*run)(const std::vector<std::string>&);
  const char* help;
};

const Command kCommands[] = {
    {"info", synergy::cli::run_info, synergy::cli::kInfoHelp},
    {"learn", synergy::cli::run_learn, synergy::cli::kLearnHelp},
    {"compare", synergy::cli::run_compare, synergy::cli::kCompareHelp},
    {"export-csv", synergy::cli::run_export_csv, synergy::cli::kExportCsvHelp},
    {"evaluate", synergy::cli::run_evaluate, synergy::cli::kEvaluateHelp},
    {"simulate", synergy::cli::run_simulate, synergy::cli::kSimulateHelp},
    {"render", synergy::cli::run_render, synergy::cli::kRenderHelp},
    {"bench", synergy::cli::run_bench, synergy::cli::kBenchHelp},
};

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    std::fputs(kHelp, stderr);
    return 2;
  }
  const std::string cmd = args[0];
  if (cmd == "-h" || cmd == "--help" || cmd == "help") {
    std::fputs(kHelp, stdout);
    return 0;
  }
  if (cmd == "--version") {
    std::printf("synergy %s\n", SYNERGY_VERSION);
    return 0;
  }
  for (const Command& c : kCommands) {
    if (cmd != c.name) continue;
    std::vector<std::string> rest(args.begin() + 1, args.end());
    for (const auto& a : rest)
      if (a == "-h" || a == "--help") {
        std::fputs(c.help, stdout);
        return 0;
      }
    try {
      return c.run(rest);
    } catch (const synergy::cli::UsageError& e) {
      std::fprintf(stderr, "synergy %s: %s (see synergy %s --help)\n", c.name, e.what(), c.name);
      return 2;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "synergy %s: %s\n", c.name, e.what());
      return 1;
    }
  }
  std::fprintf(stderr, "synergy: unknown command '%s' (see synergy --help)\n", cmd.c_str());
  return 2;
}
