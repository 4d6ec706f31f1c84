// synergy evaluate: how faithful the synthesized walk of each style is to its capture.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "commands.h"
#include "resources.h"
#include "common_options.h"
#include "learn_args.h"
#include "synergy/vaf.h"
#include "synthesis/evaluate.h"

namespace synergy::cli {

namespace {

// The synthesis issue's targets over the evaluated styles.
struct EvaluationSummary {
  double pooled_synthesis_vaf = 0, min_vaf = 1;
  std::string min_vaf_style, skate_misses, speed_misses, direction_misses;
  int vaf_ok = 0, skate_ok = 0, speed_ok = 0, direction_ok = 0;
  struct Turn {
    std::string name;
    double synthesized_deg = 0, captured_deg = 0, relative_error = 0;
  };
  std::vector<Turn> turns;  // curved walks
};

// A skate figure for the text output: "n/a" when it was not measured (the reason follows the table).
std::string skate_text(const std::optional<double>& cm_s) {
  if (!cm_s) return "n/a";
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", *cm_s);
  return b;
}

// A direction that may be missing: "-" in the table.
std::string degrees_text(const std::optional<double>& v) {
  if (!v) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.1f°", *v);
  return b;
}

// A figure that may be missing: null in JSON.
nlohmann::json or_null(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

EvaluationSummary summarize(const std::vector<StyleEvaluation>& styles) {
  EvaluationSummary s;
  std::vector<Eigen::MatrixXd> captured, synthesized;
  char b[96];
  for (const StyleEvaluation& e : styles) {
    captured.push_back(e.captured_cycle);
    synthesized.push_back(e.synthesized_cycle);
    if (e.synthesis_vaf < s.min_vaf) {
      s.min_vaf = e.synthesis_vaf;
      s.min_vaf_style = e.name;
    }
    if (e.synthesis_vaf >= 0.90) ++s.vaf_ok;
    // A skate that was not measured, or a clip's that was not, is not within the target.
    if (e.foot_skate_cm_s && e.reference_foot_skate_cm_s && *e.foot_skate_cm_s <= 2 &&
        *e.foot_skate_cm_s <= *e.reference_foot_skate_cm_s + 1) {
      ++s.skate_ok;
    } else {
      std::snprintf(b, sizeof b, "%s %s %s (clip %s)", s.skate_misses.empty() ? "; not:" : ",", e.name.c_str(),
                    skate_text(e.foot_skate_cm_s).c_str(), skate_text(e.reference_foot_skate_cm_s).c_str());
      s.skate_misses += b;
    }
    if (e.speed_ratio >= 0.9 && e.speed_ratio <= 1.1) {
      ++s.speed_ok;
    } else {
      std::snprintf(b, sizeof b, "%s %s %.3f", s.speed_misses.empty() ? "; outside:" : ",", e.name.c_str(), e.speed_ratio);
      s.speed_misses += b;
    }
    // A direction that was not measured is not within the target.
    if (e.direction_deg && e.reference_direction_deg &&
        std::abs(std::remainder(*e.direction_deg - *e.reference_direction_deg, 360.0)) <= 10) {
      ++s.direction_ok;
    } else {
      if (e.direction_deg && e.reference_direction_deg)
        std::snprintf(b, sizeof b, "%s %s %+.1f°", s.direction_misses.empty() ? "; outside:" : ",", e.name.c_str(),
                      std::remainder(*e.direction_deg - *e.reference_direction_deg, 360.0));
      else
        std::snprintf(b, sizeof b, "%s %s not measured", s.direction_misses.empty() ? "; outside:" : ",", e.name.c_str());
      s.direction_misses += b;
    }
    // A curved walk: the capture turns at least 10 degrees a cycle.
    if (std::abs(e.reference_turn_deg_per_cycle) >= 10)
      s.turns.push_back({e.name, e.turn_deg_per_cycle, e.reference_turn_deg_per_cycle,
                         e.turn_deg_per_cycle / e.reference_turn_deg_per_cycle - 1});
  }
  s.pooled_synthesis_vaf = vaf(captured, synthesized);
  return s;
}

int run_evaluate(const Args& a) {
  if (a.positional().empty()) throw UsageError("no input file");
  const Model model = load_model(a.value("--model", default_model_path()));
  LearnOptions o = learn_options(a, a.positional());
  o.parameters.samples = model.sample_count();
  // As synergy learn: a clip without an accepted cycle is named and left out (--strict: an
  // error). A single clip's failure is the error itself.
  o.strict = a.flag("--strict") || a.positional().size() == 1;
  const UsableClips usable = load_usable_clips(a.positional(), o);
  for (const ClipUse& c : usable.uses)
    if (!c.used()) std::fprintf(stderr, "synergy evaluate: skipped %s: %s\n", c.path.c_str(), c.skipped_because.c_str());
  const std::vector<LabelledClip>& clips = usable.clips;
  const TrialSet set = build_trials(clips, &model.reference_rotations);
  nlohmann::json styles = nlohmann::json::array();
  if (!a.flag("--json"))
    std::printf("%-16s %7s %7s %9s %7s %6s %7s %7s %7s %6s %6s %7s %7s %7s\n", "style", "model", "synth", "synth-tab",
                "svr", "speed", "turn", "captured", "skate", "clip", "cyc-sp", "cyc-turn", "dir", "clip-dir");
  int skipped = 0;
  std::vector<StyleEvaluation> done;
  for (size_t t = 0; t < set.trials.size(); ++t) {
    if (model.find_style(set.trials[t].name) < 0) {
      std::fprintf(stderr, "synergy evaluate: the model has no style '%s'; skipped\n", set.trials[t].name.c_str());
      ++skipped;
      continue;
    }
    const StyleEvaluation& e = done.emplace_back(evaluate_style(model, set, static_cast<int>(t), clips));
    styles.push_back({{"name", e.name}, {"model_vaf", e.model_vaf}, {"synthesis_vaf", e.synthesis_vaf},
                      {"synthesis_vaf_table", e.synthesis_vaf_table},
                      {"svr_rms_max", e.svr_rms_max}, {"speed_ratio", e.speed_ratio},
                      {"turn_deg_per_cycle", e.turn_deg_per_cycle},
                      {"reference_turn_deg_per_cycle", e.reference_turn_deg_per_cycle},
                      {"direction_deg", or_null(e.direction_deg)},
                      {"reference_direction_deg", or_null(e.reference_direction_deg)},
                      {"foot_skate_cm_s", or_null(e.foot_skate_cm_s)},
                      {"reference_foot_skate_cm_s", or_null(e.reference_foot_skate_cm_s)},
                      {"captured_cycle_speed_ratio", e.captured_cycle_speed_ratio},
                      {"captured_cycle_turn_deg_per_cycle", e.captured_cycle_turn_deg_per_cycle}});
    if (!e.foot_skate_cm_s) styles.back()["foot_skate_reason"] = e.foot_skate_reason;
    if (!e.reference_foot_skate_cm_s) styles.back()["reference_foot_skate_reason"] = e.reference_foot_skate_reason;
    if (!a.flag("--json"))
      std::printf("%-16s %7.4f %7.4f %9.4f %7.4f %6.3f %6.1f° %7.1f° %7s %6s %6.3f %6.1f° %8s %9s\n", e.name.c_str(),
                  e.model_vaf, e.synthesis_vaf, e.synthesis_vaf_table, e.svr_rms_max, e.speed_ratio,
                  e.turn_deg_per_cycle, e.reference_turn_deg_per_cycle, skate_text(e.foot_skate_cm_s).c_str(),
                  skate_text(e.reference_foot_skate_cm_s).c_str(), e.captured_cycle_speed_ratio,
                  e.captured_cycle_turn_deg_per_cycle, degrees_text(e.direction_deg).c_str(),
                  degrees_text(e.reference_direction_deg).c_str());
  }
  if (!a.flag("--json"))
    for (const StyleEvaluation& e : done) {
      if (!e.foot_skate_cm_s) std::printf("%s: foot skate not measured: %s\n", e.name.c_str(), e.foot_skate_reason.c_str());
      if (!e.reference_foot_skate_cm_s)
        std::printf("%s: the clips' foot skate not measured: %s\n", e.name.c_str(), e.reference_foot_skate_reason.c_str());
    }
  if (done.empty()) {
    if (a.flag("--json")) std::cout << nlohmann::json{{"styles", styles}}.dump(2) << "\n";
    return skipped > 0 ? 1 : 0;
  }
  const EvaluationSummary sum = summarize(done);
  if (a.flag("--json")) {
    nlohmann::json turns = nlohmann::json::array();
    for (const auto& t : sum.turns) turns.push_back({{"name", t.name}, {"relative_error", t.relative_error}});
    std::cout << nlohmann::json{{"styles", styles},
                                {"summary",
                                 {{"styles", done.size()},
                                  {"pooled_synthesis_vaf", sum.pooled_synthesis_vaf},
                                  {"min_synthesis_vaf", sum.min_vaf},
                                  {"min_synthesis_vaf_style", sum.min_vaf_style},
                                  {"styles_vaf_at_least_0_90", sum.vaf_ok},
                                  {"styles_skate_within_target", sum.skate_ok},
                                  {"styles_speed_within_target", sum.speed_ok},
                                  {"styles_direction_within_target", sum.direction_ok},
                                  {"curved_walks", turns}}}}
                     .dump(2)
              << "\n";
    return 0;
  }
  const int n = static_cast<int>(done.size());
  std::printf("\ntargets over these %d styles:\n", n);
  std::printf("  pooled synthesis_vaf %.4f (>= 0.95: %s)\n", sum.pooled_synthesis_vaf,
              sum.pooled_synthesis_vaf >= 0.95 ? "met" : "not met");
  std::printf("  synthesis_vaf >= 0.90: %d of %d (lowest %.4f, %s)\n", sum.vaf_ok, n, sum.min_vaf,
              sum.min_vaf_style.c_str());
  std::printf("  foot skate <= 2 cm/s and <= the clip's + 1: %d of %d%s\n", sum.skate_ok, n, sum.skate_misses.c_str());
  std::printf("  speed_ratio within 0.9-1.1: %d of %d%s\n", sum.speed_ok, n, sum.speed_misses.c_str());
  std::printf("  direction of travel within 10° of the capture's: %d of %d%s\n", sum.direction_ok, n,
              sum.direction_misses.c_str());
  for (const auto& t : sum.turns)
    std::printf("  %s: turns %.1f° a cycle, the capture %.1f° (%+.0f %%; within 20 %%: %s)\n", t.name.c_str(),
                t.synthesized_deg, t.captured_deg, 100 * t.relative_error,
                std::abs(t.relative_error) <= 0.2 ? "met" : "not met");
  return 0;
}

}  // namespace

const Command& evaluate_command() {
  static const Command c{
      .name = "evaluate",
      .summary = "How faithful synthesized walking (oscillators, SVR maps) is to the capture",
      .operands = "FILE...",
      .about =
          "For every style found in FILE... (labelled as synergy learn does) that the model knows, runs the "
          "oscillators, the SVR phase maps, synthesis and stance-foot propagation to steady state and prints: "
          "model_vaf (the model's eq. 1 reconstruction vs the clips' averaged cycle), synthesis_vaf (one synthesized "
          "cycle vs the same), svr_rms_max, speed_ratio (synthesized / captured speed, each per hip height and "
          "measured over whole gait cycles), the turn per cycle of both, direction_deg and reference_direction_deg "
          "(the direction of travel relative to the way the hips face, degrees, positive to the left, 180 "
          "backwards, of the synthesized walk and of the clips), and foot_skate_cm_s (mean horizontal speed "
          "of the point a foot holds while it is in stance: its lowest point within 0.02 hip heights of the floor, "
          "moving up or down slower than 0.3 hip heights/s and not forward relative to the pelvis, however fast it "
          "slides over the floor) with reference_foot_skate_cm_s "
          "(the same on the clips); null with \"foot_skate_reason\" / \"reference_foot_skate_reason\" when it "
          "cannot be measured (no stance, or no unit that makes the hip height 0.6-1.3 m). captured_cycle_speed_ratio and captured_cycle_turn_deg_per_cycle propagate the clips' own "
          "averaged cycle the same way: what the propagation makes of the capture without the synergies.\n"
          "\n"
          "Then the targets over the styles evaluated: synthesis_vaf pooled over them (>= 0.95) and per style (>= "
          "0.90), foot skate (<= 2 cm/s and <= the clip's + 1; a skate not measured is not within it), speed_ratio (0.9-1.1), "
          "direction_deg (within 10 deg of the clips') and, for curved walks "
          "(captured turn >= 10 deg a cycle), the turn relative to the capture's (within 20 %). --json adds them as "
          "\"summary\": {\"styles\", \"pooled_synthesis_vaf\", \"min_synthesis_vaf\", "
          "\"min_synthesis_vaf_style\", \"styles_vaf_at_least_0_90\", \"styles_skate_within_target\", "
          "\"styles_speed_within_target\", \"styles_direction_within_target\", \"curved_walks\": [{\"name\", \"relative_error\"}]}.\n"
          "\n"
          "The cycles are resampled to the model's samples per cycle; --label and the feet are as for synergy learn. "
          "A clip that gives no accepted gait cycle, or whose analysis fails, is named on stderr and left out "
          "(--strict: an error), as synergy learn does.",
      .options = Options{model_option(),
                         flag("--json", "{\"styles\": [{\"name\", \"model_vaf\", \"synthesis_vaf\", ...}]}"),
                         flag("--strict", "A clip without an accepted gait cycle, or whose analysis fails, is an error")} +
                 load_options_table(),
      .run = run_evaluate,
      .operand_completion = {Complete::capture}};
  return c;
}

}  // namespace synergy::cli
