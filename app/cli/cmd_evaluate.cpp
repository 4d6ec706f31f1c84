// synergy evaluate: how faithful the synthesized walk of each style is to its capture.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "resources.h"
#include "learn_args.h"
#include "synthesis/evaluate.h"

namespace synergy::cli {

const char* const kEvaluateHelp =
    "Usage: synergy evaluate [--model MODEL] [--json] [OPTIONS] FILE...\n"
    "\n"
    "For every style found in FILE... (labelled as synergy learn does) that the model knows, runs\n"
    "the oscillators, the SVR phase maps, synthesis and stance-foot propagation to steady state\n"
    "and prints: model_vaf (the model's eq. 1 reconstruction vs the clips' averaged cycle),\n"
    "synthesis_vaf (one synthesized cycle vs the same), svr_rms_max, speed_ratio (synthesized /\n"
    "captured speed, each per hip height), the turn per cycle of both, and foot_skate_cm_s (mean\n"
    "horizontal speed of the stance foot) with reference_foot_skate_cm_s (the same on the clips).\n"
    "\n"
    "Options:\n"
    "  --model MODEL       Model file (default: the bundled default model)\n"
    "  --json              {\"styles\": [{\"name\", \"model_vaf\", \"synthesis_vaf\", ...}]}\n"
    "  --label, --left-foot, --right-foot, --amc-fps: as for synergy learn (the cycles are\n"
    "                      resampled to the model's samples per cycle)\n";

int run_evaluate(const std::vector<std::string>& argv) {
  std::vector<std::string> options = kLearnOptionNames;
  options.push_back("--model");
  Args a(argv, {"--json", "--per-cycle"}, options);
  if (a.positional().empty()) throw UsageError("no input file");
  const Model model = load_model(a.value("--model", default_model_path()));
  LearnOptions o = learn_options(a, a.positional());
  o.parameters.samples = model.sample_count();
  const std::vector<LabelledClip> clips = load_clips(a.positional(), o);
  const TrialSet set = build_trials(clips, &model.reference_rotations);
  nlohmann::json styles = nlohmann::json::array();
  if (!a.flag("--json"))
    std::printf("%-16s %9s %9s %9s %7s %7s %8s %8s %8s %8s\n", "style", "model", "synth", "synth-tab", "svr", "speed",
                "turn", "captured", "skate", "captured");
  int skipped = 0;
  for (size_t t = 0; t < set.trials.size(); ++t) {
    if (model.find_style(set.trials[t].name) < 0) {
      std::fprintf(stderr, "synergy evaluate: the model has no style '%s'; skipped\n", set.trials[t].name.c_str());
      ++skipped;
      continue;
    }
    const StyleEvaluation e = evaluate_style(model, set, static_cast<int>(t), clips);
    styles.push_back({{"name", e.name}, {"model_vaf", e.model_vaf}, {"synthesis_vaf", e.synthesis_vaf},
                      {"synthesis_vaf_table", e.synthesis_vaf_table},
                      {"svr_rms_max", e.svr_rms_max}, {"speed_ratio", e.speed_ratio},
                      {"turn_deg_per_cycle", e.turn_deg_per_cycle},
                      {"reference_turn_deg_per_cycle", e.reference_turn_deg_per_cycle},
                      {"foot_skate_cm_s", e.foot_skate_cm_s},
                      {"reference_foot_skate_cm_s", e.reference_foot_skate_cm_s}});
    if (!a.flag("--json"))
      std::printf("%-16s %9.4f %9.4f %9.4f %7.4f %7.3f %7.1f° %7.1f° %8.2f %8.2f\n", e.name.c_str(), e.model_vaf,
                  e.synthesis_vaf, e.synthesis_vaf_table, e.svr_rms_max, e.speed_ratio, e.turn_deg_per_cycle,
                  e.reference_turn_deg_per_cycle, e.foot_skate_cm_s, e.reference_foot_skate_cm_s);
  }
  if (a.flag("--json")) std::cout << nlohmann::json{{"styles", styles}}.dump(2) << "\n";
  return styles.empty() && skipped > 0 ? 1 : 0;
}

}  // namespace synergy::cli
