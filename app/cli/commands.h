// The synergy subcommands. Each takes its arguments (after the subcommand name) and returns the
// process exit status; errors it cannot report itself propagate to main, which prints one line.
#pragma once

#include <string>
#include <vector>

namespace synergy::cli {

int run_info(const std::vector<std::string>& args);
int run_bench(const std::vector<std::string>& args);
int run_learn(const std::vector<std::string>& args);
int run_compare(const std::vector<std::string>& args);
int run_export_csv(const std::vector<std::string>& args);
int run_evaluate(const std::vector<std::string>& args);
int run_simulate(const std::vector<std::string>& args);
int run_render(const std::vector<std::string>& args);
int run_bench_video(const std::vector<std::string>& args);

extern const char* const kInfoHelp;
extern const char* const kBenchHelp;
extern const char* const kLearnHelp;
extern const char* const kCompareHelp;
extern const char* const kExportCsvHelp;
extern const char* const kEvaluateHelp;
extern const char* const kSimulateHelp;
extern const char* const kRenderHelp;

}  // namespace synergy::cli
