// synergy export-csv: a model's sources, delays, weights, means, styles, skeleton and signals as
// CSV files, with a README.txt naming every column's unit and meaning.
#include <cstdio>
#include <filesystem>
#include <string>

#include "args.h"
#include "commands.h"
#include "mocap/analysis.h"
#include "model/model.h"
#include "synergy_version.h"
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

// README.txt: every file's columns with their units and meaning, and how the motion is rebuilt
// from them.
std::string readme(const Model& m) {
  const char* axes = "XYZ";
  // The model keeps the capture's units ("as in file"); the hip height tells which they are.
  const double mpu = guess_metres_per_unit(m.hip_height);
  const std::string u = mpu == 1 ? "metres" : mpu == 0.1 ? "decimetres" : mpu == 0.01 ? "centimetres"
                      : mpu == 0.001 ? "millimetres" : mpu == 0.0254 ? "inches"
                      : mpu > 0 ? "units of " + num(mpu) + " m" : "the capture's units (unknown)";
  std::string r =
      "Synergy Studio model exported by synergy export-csv (" + std::string(SYNERGY_VERSION) + ").\n"
      "Lengths are in " + u + ", judged from the skeleton's hip height of " + num(m.hip_height) +
      " (the capture's\nunits, kept as they were); angles in radians unless a column says _deg, times in seconds;\nthe up axis is " +
      std::string(1, axes[m.up_axis]) +
      " (right-handed).\n\n"
      "The model (paper eq. 1): signal i of style s over one gait cycle, phase t in [0, 1),\n"
      "  x_i(t) = m_i + sum_j w_ij s_j(t - tau_ij)   (t - tau_ij taken modulo 1)\n"
      "with the sources s_j (sources.csv), delays tau_ij (delays.csv), and the style's weights w_ij\n"
      "(weights.csv) and means m_i (means.csv). A style's cycle lasts 1 / frequency_hz seconds.\n"
      "A rotation signal triple (joint.rx, .ry, .rz) is a rotation vector v (axis times angle):\n"
      "the joint's rotation is q = q_ref exp(v), q_ref its reference rotation (signals.csv). For\n"
      "the pelvis, q is its world orientation relative to the heading (the walking direction about\n"
      "the up axis, turned half a turn for a style with travel_deg 180); for every other joint the\n"
      "local rotation against its parent. The pelvis_height signal times the style's hip_height\n"
      "is the pelvis's height above the floor. The pelvis moves over the floor at `speed`\n"
      "in the heading's direction turned by travel_deg, turning turn_deg_per_cycle a cycle.\n\n"
      "sources.csv   sample, phase (sample / samples, in cycles), source_1..source_J (unit RMS)\n"
      "delays.csv    signal, delay_1..delay_J: tau_ij in cycles\n"
      "weights.csv   style, signal, weight_1..weight_J: w_ij (radians per unit source; the\n"
      "              pelvis_height signal: hip heights per unit source)\n"
      "means.csv     style, signal, mean: m_i (radians; pelvis_height: hip heights)\n"
      "styles.csv    style, frequency_hz (gait cycles per second), vaf (of the model on this style),\n"
      "              turn_deg_per_cycle (positive: left), files (the clips it was learnt from,\n"
      "              ';'-separated), speed (" + u + " per second), hip_height (" + u + "),\n"
      "              travel_deg (direction of travel relative to the heading: 0 forwards, 180 backwards)\n"
      "skeleton.csv  joint, parent (empty for the root), offset_x/y/z (the joint's rest translation from\n"
      "              its parent, " + u + ", world axes), end_site_x/y/z (the bone's end beyond a leaf\n"
      "              joint, empty where there is none); parents come before their children\n"
      "signals.csv   signal, kind (rotation or pelvis_height), joint, axis (0 rx, 1 ry, 2 rz of the\n"
      "              rotation vector), reference_w/x/y/z (q_ref, a unit quaternion; empty for the height)\n";
  return r;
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
  std::string styles = "style,frequency_hz,vaf,turn_deg_per_cycle,files,speed,hip_height,travel_deg\n";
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
              num(st.turn_deg_per_cycle) + "," + csv_field(files) + "," + num(st.speed) + "," + num(st.hip_height) + "," +
              num(st.travel_deg) + "\n";
  }
  write_file_atomic((dir / "weights.csv").string(), w);
  write_file_atomic((dir / "means.csv").string(), mean);
  write_file_atomic((dir / "styles.csv").string(), styles);
  // The skeleton and the signals' joints and reference rotations: what turns signals into a pose.
  const auto& joints = m.skeleton.joints;
  std::string sk = "joint,parent,offset_x,offset_y,offset_z,end_site_x,end_site_y,end_site_z\n";
  for (const Joint& j : joints) {
    sk += csv_field(j.name) + "," + csv_field(j.parent >= 0 ? joints[static_cast<size_t>(j.parent)].name : "");
    for (int k = 0; k < 3; ++k) sk += "," + num(j.offset(k));
    for (int k = 0; k < 3; ++k) sk += "," + (j.end_site ? num((*j.end_site)(k)) : std::string());
    sk += "\n";
  }
  write_file_atomic((dir / "skeleton.csv").string(), sk);
  std::string sig = "signal,kind,joint,axis,reference_w,reference_x,reference_y,reference_z\n";
  for (int i = 0; i < I; ++i) {
    const bool rotation = i < 3 * static_cast<int>(m.joints.size());
    const int joint = rotation ? m.joints[static_cast<size_t>(i / 3)] : m.pelvis;
    sig += csv_field(m.signal_names[static_cast<size_t>(i)]) + "," + (rotation ? "rotation" : "pelvis_height") + "," +
           csv_field(joints[static_cast<size_t>(joint)].name) + "," + (rotation ? std::to_string(i % 3) : std::string());
    if (rotation) {
      const Eigen::Quaterniond& q = m.reference_rotations[static_cast<size_t>(i / 3)];
      sig += "," + num(q.w()) + "," + num(q.x()) + "," + num(q.y()) + "," + num(q.z());
    } else {
      sig += ",,,,";
    }
    sig += "\n";
  }
  write_file_atomic((dir / "signals.csv").string(), sig);
  write_file_atomic((dir / "README.txt").string(), readme(m));
  std::printf("wrote sources.csv, delays.csv, weights.csv, means.csv, styles.csv, skeleton.csv, signals.csv, README.txt "
              "to %s\n",
              dir.string().c_str());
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
               "  styles.csv    style, frequency_hz, vaf, turn_deg_per_cycle, files, speed, hip_height, travel_deg\n"
               "  skeleton.csv  joint, parent, offset_x..z, end_site_x..z (the model's units)\n"
               "  signals.csv   signal, kind, joint, axis, reference_w..z (q = q_ref exp(v))\n"
               "  README.txt    every column's unit and meaning, and how to rebuild the motion from the files",
      .run = run_export_csv,
      .operand_completion = {Complete::json, Complete::directory}};
  return c;
}

}  // namespace synergy::cli
