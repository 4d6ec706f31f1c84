// synergy export-csv: a model's sources, delays, weights and means as CSV files.
#include <cstdio>
#include <filesystem>
#include <string>

#include "args.h"
#include "commands.h"
#include "model/model.h"
#include "util/file_io.h"

namespace synergy::cli {

namespace {
std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}
std::string csv_field(const std::string& s) {
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

int run_export_csv(const Args& a) {
  if (a.positional().size() != 2) throw UsageError("expected MODEL and DIR");
  const Model m = load_model(a.positional()[0]);
  const std::filesystem::path dir(a.positional()[1]);
  std::filesystem::create_directories(dir);
  const int J = m.source_count(), N = m.sample_count(), I = m.signal_count();
  std::string s = "sample,phase";
  for (int j = 0; j < J; ++j) s += ",source_" + std::to_string(j + 1);
  s += "\n";
  for (int t = 0; t < N; ++t) {
    s += std::to_string(t) + "," + num(static_cast<double>(t) / N);
    for (int j = 0; j < J; ++j) s += "," + num(m.sources(t, j));
    s += "\n";
  }
  write_file_atomic((dir / "sources.csv").string(), s);
  s = "signal";
  for (int j = 0; j < J; ++j) s += ",delay_" + std::to_string(j + 1);
  s += "\n";
  for (int i = 0; i < I; ++i) {
    s += csv_field(m.signal_names[i]);
    for (int j = 0; j < J; ++j) s += "," + num(m.delays(i, j));
    s += "\n";
  }
  write_file_atomic((dir / "delays.csv").string(), s);
  std::string w = "style,signal";
  for (int j = 0; j < J; ++j) w += ",weight_" + std::to_string(j + 1);
  w += "\n";
  std::string mean = "style,signal,mean\n";
  std::string styles = "style,frequency_hz,vaf,turn_deg_per_cycle,files\n";
  for (const auto& st : m.styles) {
    for (int i = 0; i < I; ++i) {
      w += csv_field(st.name) + "," + csv_field(m.signal_names[i]);
      for (int j = 0; j < J; ++j) w += "," + num(st.weights(i, j));
      w += "\n";
      mean += csv_field(st.name) + "," + csv_field(m.signal_names[i]) + "," + num(st.means(i)) + "\n";
    }
    std::string files;
    for (const auto& f : st.files) files += (files.empty() ? "" : ";") + f;
    styles += csv_field(st.name) + "," + num(st.frequency_hz) + "," + num(st.vaf) + "," +
              num(st.turn_deg_per_cycle) + "," + csv_field(files) + "\n";
  }
  write_file_atomic((dir / "weights.csv").string(), w);
  write_file_atomic((dir / "means.csv").string(), mean);
  write_file_atomic((dir / "styles.csv").string(), styles);
  std::printf("wrote sources.csv, delays.csv, weights.csv, means.csv, styles.csv to %s\n", dir.string().c_str());
  return 0;
}

}  // namespace

const Command& export_csv_command() {
  static const Command c{
      .name = "export-csv",
      .summary = "Write a model's sources, delays, weights and means as CSV",
      .operands = "MODEL.synergy.json DIR",
      .about = "Writes into DIR (created if needed), each file atomically:\n"
               "  sources.csv   sample, phase, source_1..source_J (one cycle, unit RMS)\n"
               "  delays.csv    signal, delay_1..delay_J (fractions of a cycle)\n"
               "  weights.csv   style, signal, weight_1..weight_J\n"
               "  means.csv     style, signal, mean\n"
               "  styles.csv    style, frequency_hz, vaf, turn_deg_per_cycle, files",
      .run = run_export_csv,
      .operand_completion = {Complete::json, Complete::directory}};
  return c;
}

}  // namespace synergy::cli
