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
    "captured speed, each per hip height and measured over whole gait cycles), the turn per cycle\n"
    "of both, and foot_skate_cm_s (mean horizontal speed of a foot's lowest point while the foot is\n"
    "in contact) with reference_foot_skate_cm_s (the same on the clips). captured_cycle_speed_ratio\n"
    "and captured_cycle_turn_deg_per_cycle propagate the clips' own averaged cycle the same way:\n"
    "what the propagation makes of the capture without the synergies.\n"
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
    std::printf("%-16s %7s %7s %9s %7s %6s %7s %7s %7s %6s %6s %7s\n", "style", "model", "synth", "synth-tab",
                "svr", "speed", "turn", "captured", "skate", "clip", "cyc-sp", "cyc-turn");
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
                      {"reference_foot_skate_cm_s", e.reference_foot_skate_cm_s},
                      {"captured_cycle_speed_ratio", e.captured_cycle_speed_ratio},
                      {"captured_cycle_turn_deg_per_cycle", e.captured_cycle_turn_deg_per_cycle}});
    if (!a.flag("--json"))
      std::printf("%-16s %7.4f %7.4f %9.4f %7.4f %6.3f %6.1f° %7.1f° %7.2f %6.2f %6.3f %6.1f°\n", e.name.c_str(),
                  e.model_vaf, e.synthesis_vaf, e.synthesis_vaf_table, e.svr_rms_max, e.speed_ratio,
                  e.turn_deg_per_cycle, e.reference_turn_deg_per_cycle, e.foot_skate_cm_s,
                  e.reference_foot_skate_cm_s, e.captured_cycle_speed_ratio, e.captured_cycle_turn_deg_per_cycle);
  }
  if (a.flag("--json")) std::cout << nlohmann::json{{"styles", styles}}.dump(2) << "\n";
  return styles.empty() && skipped > 0 ? 1 : 0;
}

}  // namespace synergy::cli
