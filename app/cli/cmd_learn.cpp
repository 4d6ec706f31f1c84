// synergy learn: learn a synergy model from capture files and save it, or (--onto) add styles
// to a learned model on its sources and delays.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "commands.h"
#include "learn_args.h"
#include "progress.h"
#include "util/file_io.h"

namespace synergy::cli {

namespace {

// Every input file: its gait cycles, and whether it was used (--json "clips").
nlohmann::json clips_json(const std::vector<ClipUse>& clips) {
  nlohmann::json out = nlohmann::json::array();
  for (const ClipUse& c : clips) {
    nlohmann::json rejected = nlohmann::json::object();
    for (const auto& [kind, n] : c.rejected) rejected[kind] = n;
    nlohmann::json j{{"file", file_name_of(c.path)},       {"label", c.label},
                     {"cycles_found", c.cycles_found}, {"cycles_accepted", c.cycles_accepted},
                     {"rejected", rejected},           {"used", c.used()}};
    if (!c.used()) j["skipped_because"] = c.skipped_because;
    out.push_back(j);
  }
  return out;
}

// The skipped files with their reasons (--json "skipped").
nlohmann::json skipped_json(const std::vector<ClipUse>& clips) {
  nlohmann::json out = nlohmann::json::array();
  for (const ClipUse& c : clips)
    if (!c.used()) out.push_back({{"file", file_name_of(c.path)}, {"reason", c.skipped_because}});
  return out;
}

// Each skipped file on stderr once learning is done, whatever the summary's format.
void warn_skipped(const std::vector<ClipUse>& clips) {
  for (const ClipUse& c : clips)
    if (!c.used())
      std::fprintf(stderr, "synergy learn: skipped %s: %s\n", c.path.c_str(), c.skipped_because.c_str());
}

// The per-clip table of the text summary: cycles found and accepted, or why it was skipped.
void print_clips(const std::vector<ClipUse>& clips) {
  size_t used = 0, width = 4, label_width = 5;
  for (const ClipUse& c : clips) {
    used += c.used();
    width = std::max(width, file_name_of(c.path).size());
    label_width = std::max(label_width, c.label.size());
  }
  std::printf("\nclips      %zu of %zu used\n", used, clips.size());
  const int w = static_cast<int>(width), lw = static_cast<int>(label_width);
  std::printf("  %-*s %-*s %s\n", w, "clip", lw, "style", "cycles");
  for (const ClipUse& c : clips)
    std::printf("  %-*s %-*s %s\n", w, file_name_of(c.path).c_str(), lw, c.label.empty() ? "-" : c.label.c_str(),
                cycles_summary(c).c_str());
}

nlohmann::json style_json(const StyleModel& s) {
  return {{"name", s.name}, {"role", role_name(s.role)}, {"vaf", s.vaf}, {"frequency_hz", s.frequency_hz},
          {"files", s.files.size()}, {"turn_deg_per_cycle", s.turn_deg_per_cycle}};
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// --role ROLE=STYLE,...: what each named style is for in a crowd (model.h StyleRole); the others
// keep the role their names suggest.
Option role_option() {
  return text("--role", "ROLE=STYLE,...",
              "Each STYLE's role in crowds: straight, turn-left or turn-right (scenarios turn by morphing toward "
              "the turn-left and turn-right styles, or pivot without them)")
      .default_is("turn-left, turn-right for styles named so, else straight");
}

using Roles = std::vector<std::pair<std::string, StyleRole>>;

// --role's items, checked before anything is learnt.
Roles parse_roles(const Args& a) {
  Roles out;
  if (!a.has("--role")) return out;
  for (const std::string& item : comma_items(a.value("--role"))) {
    const size_t eq = item.find('=');
    StyleRole role{};
    if (eq == std::string::npos || eq + 1 == item.size() || !role_from_name(item.substr(0, eq), role))
      throw UsageError("--role: expected ROLE=STYLE with ROLE straight, turn-left or turn-right, found \"" + item + "\"");
    out.emplace_back(item.substr(eq + 1), role);
  }
  return out;
}

// The roles set on the learnt model; a style it does not have is a usage error (nothing saved).
void apply_roles(const Roles& roles, Model& m) {
  for (const auto& [name, role] : roles) {
    const int k = m.find_style(name);
    if (k < 0) {
      std::string have;
      for (const StyleModel& st : m.styles) have += (have.empty() ? "" : ", ") + st.name;
      throw UsageError("--role " + std::string(role_name(role)) + "=" + name + ": no style \"" + name +
                       "\" in the model (it has " + have + ")");
    }
    m.styles[static_cast<size_t>(k)].role = role;
  }
}

// --harmonic-energy: learn's own (compare fits no sources to keep).
Option harmonic_energy_option() {
  return number("--harmonic-energy", "E", 0, 1, LearnParameters{}.harmonic_energy,
                "Each source kept to the fewest harmonics holding this share of its variance (0: all)");
}

// The fitting options say how sources and delays are learnt; --onto keeps the model's.
void refuse_fit_options(const Args& a) {
  for (const Option& o : fit_options_table() + Options{harmonic_energy_option()})
    if (o.kind == Option::Kind::flag ? a.flag(o.name) : a.has(o.name))
      throw UsageError(o.name + ": not with --onto (the model's sources, delays and samples are kept)");
}

int run_onto(const Args& a, const std::string& out) {
  refuse_fit_options(a);
  const Roles roles = parse_roles(a);
  const std::string model_path = a.value("--onto");
  const Model model = load_model(model_path);
  LearnOptions o = learn_options(a, a.positional());
  o.strict = a.flag("--strict");
  const auto t0 = std::chrono::steady_clock::now();
  OntoResult r;
  {
    ProgressLine progress("fitting");
    try {
      r = learn_onto(model, a.positional(), o, a.flag("--replace"), [&](double f) { return progress(f); });
    } catch (const StyleExistsError& e) {
      throw StyleExistsError(model_path + ": " + e.what() + " with --replace");
    }
  }
  const double seconds = seconds_since(t0);
  warn_skipped(r.clips);
  apply_roles(roles, r.model);
  save_model(r.model, out);
  auto replaced = [&](const std::string& name) {
    return std::find(r.replaced.begin(), r.replaced.end(), name) != r.replaced.end();
  };

  if (a.flag("--json")) {
    nlohmann::json styles = nlohmann::json::array();
    for (const std::string& name : r.styles) {
      nlohmann::json s = style_json(r.model.styles[static_cast<size_t>(r.model.find_style(name))]);
      s["replaced"] = replaced(name);
      styles.push_back(s);
    }
    std::cout << nlohmann::json{{"onto", model_path},
                                {"sources", r.model.source_count()},
                                {"signals", r.model.signal_count()},
                                {"samples", r.model.sample_count()},
                                {"styles", styles},
                                {"model_styles", r.model.styles.size()},
                                {"clips", clips_json(r.clips)},
                                {"skipped", skipped_json(r.clips)},
                                {"seconds", seconds},
                                {"output", out}}
                     .dump(2)
              << "\n";
    return 0;
  }
  std::printf("model      %s: %s with %zu new style(s) (%zu replaced), %zu in all\n", out.c_str(),
              model_path.c_str(), r.styles.size(), r.replaced.size(), r.model.styles.size());
  std::printf("sources    %d held with their delays, %d signals, %d samples per cycle, %.2f s\n",
              r.model.source_count(), r.model.signal_count(), r.model.sample_count(), seconds);
  std::printf("\n  %-24s %-10s %6s %8s %6s %10s\n", "style", "role", "VAF", "freq Hz", "clips", "turn/cycle");
  for (const std::string& name : r.styles) {
    const StyleModel& s = r.model.styles[static_cast<size_t>(r.model.find_style(name))];
    std::printf("  %-24s %-10s %6.4f %8.3f %6zu %9.1f°%s\n", s.name.c_str(), role_name(s.role), s.vaf, s.frequency_hz,
                s.files.size(), s.turn_deg_per_cycle, replaced(name) ? "  (replaced the model's)" : "");
  }
  print_clips(r.clips);
  return 0;
}

int run_learn(const Args& a) {
  const std::string out = a.value("--output");
  if (a.positional().empty()) throw UsageError("no input file");
  if (a.has("--onto")) return run_onto(a, out);
  if (a.flag("--replace")) throw UsageError("--replace: only with --onto");
  LearnOptions o = learn_options(a, a.positional());
  o.strict = a.flag("--strict");
  o.parameters.harmonic_energy = a.number("--harmonic-energy");
  const Roles roles = parse_roles(a);
  const auto t0 = std::chrono::steady_clock::now();
  LearnResult r;
  {
    ProgressLine progress("learning");
    r = learn_from_files(a.positional(), o, [&](double f) { return progress(f); });
  }
  const double seconds = seconds_since(t0);
  warn_skipped(r.clips);
  apply_roles(roles, r.model);
  const Model& m = r.model;
  save_model(m, out);

  if (a.flag("--json")) {
    nlohmann::json styles = nlohmann::json::array();
    for (const auto& s : m.styles) styles.push_back(style_json(s));
    std::cout << nlohmann::json{{"vaf", m.vaf},
                                {"sources", m.source_count()},
                                {"signals", m.signal_count()},
                                {"samples", m.sample_count()},
                                {"iterations", m.iterations},
                                {"styles", styles},
                                {"vaf_table", {{"anechoic", m.vaf_table.anechoic}, {"pca", m.vaf_table.pca},
                                               {"ica", m.vaf_table.ica}, {"fourier", m.vaf_table.fourier}}},
                                {"balance_styles", m.parameters.balance_styles},
                                {"harmonic_energy", m.parameters.harmonic_energy},
                                {"source_harmonics", m.source_harmonics},
                                {"vaf_unlimited", m.source_harmonics.empty() ? nlohmann::json() : nlohmann::json(m.vaf_unlimited)},
                                {"clips", clips_json(r.clips)},
                                {"skipped", skipped_json(r.clips)},
                                {"seconds", seconds},
                                {"output", out}}
                     .dump(2)
              << "\n";
    return 0;
  }
  std::printf("model      %s\n", out.c_str());
  std::printf("sources    %d, %d signals, %d samples per cycle, %d iterations, %.2f s\n",
              m.source_count(), m.signal_count(), m.sample_count(), m.iterations, seconds);
  std::printf("VAF        %.4f (anechoic, all styles pooled%s)\n", m.vaf,
              m.parameters.balance_styles ? "; fitted with every style counted equally" : "");
  if (!m.source_harmonics.empty()) {
    std::printf("harmonics ");
    for (size_t j = 0; j < m.source_harmonics.size(); ++j)
      std::printf("%s s%zu %d", j ? "," : "", j + 1, m.source_harmonics[j]);
    std::printf(" (the fewest holding %g %% of each source's variance); VAF %.4f before the limit, %+.4f\n",
                100 * m.parameters.harmonic_energy, m.vaf_unlimited, m.vaf - m.vaf_unlimited);
  }
  std::printf("           components:");
  for (size_t k = 0; k < m.vaf_table.pca.size(); ++k) std::printf(" %6zu", k + 1);
  std::printf("\n");
  for (auto [name, v] : {std::pair{"anechoic", &m.vaf_table.anechoic}, std::pair{"pca", &m.vaf_table.pca},
                         std::pair{"ica", &m.vaf_table.ica}, std::pair{"fourier", &m.vaf_table.fourier}}) {
    std::printf("           %-11s", name);
    for (double x : *v) std::printf(" %6.4f", x);
    std::printf("\n");
  }
  std::printf("\n  %-24s %-10s %6s %8s %6s %10s\n", "style", "role", "VAF", "freq Hz", "clips", "turn/cycle");
  for (const auto& s : m.styles)
    std::printf("  %-24s %-10s %6.4f %8.3f %6zu %9.1f°\n", s.name.c_str(), role_name(s.role), s.vaf, s.frequency_hz,
                s.files.size(), s.turn_deg_per_cycle);
  print_clips(r.clips);
  return 0;
}

}  // namespace

const Command& learn_command() {
  static const Command c{
      .name = "learn",
      .summary = "Learn a synergy model (sources, delays, style weights) from capture files",
      .operands = "FILE...",
      .about = "Learns an anechoic mixture model (paper eq. 1): J sources and delays shared by all styles, weights "
               "and mean angles per style. Clips with the same style label (from file names of the form "
               "<dataset>_<content>_<style>_<id>.bvh, or --label) are averaged into one style. A clip that gives "
               "no accepted gait cycle, or whose analysis fails, is reported on stderr and skipped (--strict: an "
               "error); the model's provenance lists the clips used.\n"
               "With --onto MODEL the clips become new styles of MODEL: their signals are expressed against the "
               "model's reference rotations, and each style's weights are the least-squares fit on the model's "
               "sources and delays, which are kept (the fitting options do not apply). A style the model already "
               "has is an error unless --replace. The clips need the model's skeleton; their feet are the model's unless --left-foot "
               "and --right-foot name others.\n"
               "Progress goes to stderr; the summary (styles with their VAF, every clip's gait cycles found and "
               "accepted or why it was skipped), or with --json one object {\"vaf\", \"sources\", \"styles\", "
               "\"clips\", \"skipped\", \"seconds\", ...} (with --onto {\"onto\", \"styles\" (the new ones), "
               "\"model_styles\", \"clips\", \"skipped\", \"output\", ...}), to stdout. The model is saved atomically; --onto "
               "writes it to --output, MODEL is left as it is unless --output names it.\n"
               "--role says which styles a crowd turns with (turn-left, turn-right: the curved walks eq. 14 morphs "
               "toward); a model without both turns its avatars by pivoting on the stance foot. The Data tab's "
               "role column does the same.",
      .options = Options{text("--output", "MODEL", "Model file to write (MODEL.synergy.json)")
                             .with_alias("-o")
                             .required("no output file")
                             .completes(Complete::file),
                         flag("--json", "Print the summary as JSON"),
                         flag("--strict", "A clip without an accepted gait cycle, or whose analysis fails, is an error"),
                         text("--onto", "MODEL", "Add the clips' styles to this model on its sources and delays")
                             .completes(Complete::json),
                         flag("--replace", "With --onto: a style the model has is replaced by the clips' fit"),
                         harmonic_energy_option(), role_option()} +
                 fit_options_table() + load_options_table(),
      .run = run_learn,
      .operand_completion = {Complete::capture}};
  return c;
}

}  // namespace synergy::cli
