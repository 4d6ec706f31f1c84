// synergy info: what is in capture files, and the gait cycles found in them.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "args.h"
#include "commands.h"
#include "learn_args.h"
#include "mocap/analysis.h"
#include "mocap/load.h"
#include "util/file_io.h"

namespace synergy::cli {

namespace {

struct Report {
  std::string path;
  Clip clip;
  std::optional<ClipAnalysis> analysis;
  std::string analysis_error;
};

nlohmann::json to_json(const Report& r) {
  const Clip& c = r.clip;
  nlohmann::json j;
  j["path"] = r.path;
  j["joints"] = c.joint_count();
  j["frames"] = c.frame_count();
  j["fps"] = c.fps();
  j["duration_s"] = c.duration_s();
  j["units"] = c.units;
  if (!r.analysis) {
    j["cycles"] = 0;
    j["analysis_error"] = r.analysis_error;
    return j;
  }
  const ClipAnalysis& a = *r.analysis;
  j["style"] = {{"label", a.label.label}, {"dataset", a.label.dataset},
                {"content", a.label.content}, {"style", a.label.style}, {"id", a.label.id}};
  j["rotating_joints"] = a.signals.joints.size();
  j["signals"] = a.signals.signal_count();
  j["pelvis"] = c.skeleton.joints[static_cast<size_t>(a.signals.pelvis)].name;
  j["hip_height"] = a.hip_height;
  j["metres_per_unit_guess"] = guess_metres_per_unit(a.hip_height);
  j["feet"] = {{"left", c.skeleton.joints[static_cast<size_t>(a.feet.left)].name},
               {"right", c.skeleton.joints[static_cast<size_t>(a.feet.right)].name}};
  j["cycles"] = a.accepted_cycles();
  j["cycle_candidates"] = a.cycles.size();
  j["period_s"] = a.period_mean_s;
  j["period_sd_s"] = a.period_sd_s;
  j["frequency_hz"] = a.frequency_hz;
  j["contact_fraction"] = {{"left", a.contact_fraction_left}, {"right", a.contact_fraction_right}};
  j["foot_skate_cm_s"] = a.foot_skate.skate_cm_s ? nlohmann::json(*a.foot_skate.skate_cm_s) : nlohmann::json(nullptr);
  if (!a.foot_skate.skate_cm_s) j["foot_skate_reason"] = a.foot_skate.reason;
  j["touchdowns_from"] = a.cycles_from_stance ? "stance" : "ankle";
  j["walk_speed"] = a.walk_speed;
  j["turn_deg_per_cycle"] = a.turn_deg_per_cycle;
  nlohmann::json rejected = nlohmann::json::array();
  for (const auto& cy : a.cycles)
    if (!cy.accepted)
      rejected.push_back({{"start_frame", cy.start}, {"end_frame", cy.end},
                          {"reason", cy.rejected_because}});
  j["rejected_cycles"] = rejected;
  return j;
}

void print_text(const Report& r) {
  const Clip& c = r.clip;
  std::printf("%s\n", r.path.c_str());
  std::printf("  joints     %d\n", c.joint_count());
  std::printf("  frames     %d at %.2f fps (%.2f s)\n", c.frame_count(), c.fps(), c.duration_s());
  if (!r.analysis) {
    std::printf("  cycles     none: %s\n", r.analysis_error.c_str());
    return;
  }
  const ClipAnalysis& a = *r.analysis;
  const double m = guess_metres_per_unit(a.hip_height);
  std::printf("  style      %s\n", a.label.label.c_str());
  std::printf("  scale      hip height %.3g (units %s", a.hip_height, c.units.c_str());
  if (m > 0) std::printf("; about %.2f m", a.hip_height * m);
  std::printf(")\n");
  std::printf("  feet       %s, %s\n", c.skeleton.joints[static_cast<size_t>(a.feet.left)].name.c_str(),
              c.skeleton.joints[static_cast<size_t>(a.feet.right)].name.c_str());
  std::printf("  signals    %d (%zu rotating joints x 3 + pelvis height)\n",
              a.signals.signal_count(), a.signals.joints.size());
  if (a.accepted_cycles() > 0)
    std::printf("  cycles     %d of %zu accepted, period %.3f +- %.3f s (%.2f Hz)\n",
                a.accepted_cycles(), a.cycles.size(), a.period_mean_s, a.period_sd_s,
                a.frequency_hz);
  else
    std::printf("  cycles     none of %zu candidates accepted\n", a.cycles.size());
  for (const auto& cy : a.cycles)
    if (!cy.accepted)
      std::printf("             rejected frames %.1f-%.1f: %s\n", cy.start, cy.end,
                  cy.rejected_because.c_str());
  if (a.cycles_from_stance)
    std::printf("             cut at the touch-downs of the stance (no cycle where the ankle slows)\n");
  std::printf("  contact    left %.0f %%, right %.0f %%\n", 100 * a.contact_fraction_left,
              100 * a.contact_fraction_right);
  if (a.foot_skate.skate_cm_s)
    std::printf("  skate      %.2f cm/s in stance\n", *a.foot_skate.skate_cm_s);
  else
    std::printf("  skate      not measured: %s\n", a.foot_skate.reason.c_str());
  std::printf("  speed      %.3g units/s, turning %.1f deg per cycle\n", a.walk_speed,
              a.turn_deg_per_cycle);
}

int run_info(const Args& args) {
  if (args.positional().empty()) throw UsageError("no input file");
  AnalysisOptions options;
  options.left_foot = args.value("--left-foot");
  options.right_foot = args.value("--right-foot");
  const bool json = args.flag("--json");
  LoadOptions load;
  load.amc_frame_rate_hz = args.number("--amc-fps");

  nlohmann::json files = nlohmann::json::array(), errors = nlohmann::json::array();
  int failed = 0;
  for (const std::string& path : args.positional()) {
    Report r;
    r.path = path;
    try {
      r.clip = load_clip(path, load);
    } catch (const std::exception& e) {
      ++failed;
      std::fprintf(stderr, "%s\n", e.what());
      errors.push_back({{"path", path}, {"message", e.what()}});
      continue;
    }
    try {
      r.analysis = analyse_clip(r.clip, options);
    } catch (const std::exception& e) {
      r.analysis_error = e.what();
    }
    if (json)
      files.push_back(to_json(r));
    else
      print_text(r);
  }
  if (json) std::cout << nlohmann::json{{"files", files}, {"errors", errors}}.dump(2) << "\n";
  return failed > 0 ? 1 : 0;
}

}  // namespace

const Command& info_command() {
  static const Command c{
      .name = "info",
      .summary = "Report joints, frames, frame rate, scale, feet and gait cycles of capture files",
      .operands = "FILE...",
      .about = "Reports per capture file (BVH, or ASF/AMC given as the .amc file with its .asf beside it): joints, "
               "frames, frame rate, duration, scale (hip height), the feet used, the gait cycles found (count, mean "
               "period +- sd), the fraction of frames each foot is in stance (its lowest point within 0.02 hip heights of "
               "the floor, moving up or down slower than 0.3 hip heights/s and not forward relative to the pelvis, "
               "however fast it slides over the floor) and the foot "
               "skate (the mean horizontal speed of the held point in stance, cm/s; not measured, with the reason, "
               "without stance or without a unit that makes the hip height 0.6-1.3 m). A file that cannot be read "
               "gives one line on stderr naming it and the reason; the other files are still reported and the exit "
               "status is 1.",
      .options = Options{flag("--json", "One JSON object on stdout: {\"files\": [...], \"errors\": [...]}")} +
                 capture_options_table(),
      .run = run_info,
      .operand_completion = {Complete::capture}};
  return c;
}

}  // namespace synergy::cli
