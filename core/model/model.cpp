#include "model/model.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "mocap/analysis.h"
#include "util/file_io.h"
#include "util/json_fields.h"

namespace synergy {

using ordered = nlohmann::ordered_json;

int Model::find_style(const std::string& name) const {
  for (size_t i = 0; i < styles.size(); ++i)
    if (styles[i].name == name) return static_cast<int>(i);
  return -1;
}

int Model::find_role(StyleRole role) const {
  for (size_t i = 0; i < styles.size(); ++i)
    if (styles[i].role == role) return static_cast<int>(i);
  return -1;
}

const char* role_name(StyleRole role) {
  switch (role) {
    case StyleRole::turn_left: return "turn-left";
    case StyleRole::turn_right: return "turn-right";
    case StyleRole::straight: break;
  }
  return "straight";
}

bool role_from_name(const std::string& name, StyleRole& role) {
  for (StyleRole r : {StyleRole::straight, StyleRole::turn_left, StyleRole::turn_right})
    if (name == role_name(r)) {
      role = r;
      return true;
    }
  return false;
}

StyleRole default_role(const std::string& n) {
  const auto is = [&](const std::string& p) { return n == p || n.rfind(p + "-", 0) == 0; };
  if (is("turn-left")) return StyleRole::turn_left;
  if (is("turn-right")) return StyleRole::turn_right;
  return StyleRole::straight;
}

namespace {

const char* kFormat = "synergy-model";

ordered vec(const Eigen::Vector3d& v) { return ordered::array({v.x(), v.y(), v.z()}); }
ordered vec(const Eigen::VectorXd& v) { return ordered(std::vector<double>(v.data(), v.data() + v.size())); }
ordered rows(const Eigen::MatrixXd& m) {  // array of rows
  ordered a = ordered::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) a.push_back(vec(Eigen::VectorXd(m.row(r).transpose())));
  return a;
}

// Vectors and matrices (arrays of rows) of numbers in lo .. hi.
Eigen::VectorXd read_vector(const JsonField& f, size_t n, double lo, double hi) {
  const std::vector<double> v = f.numbers(n, lo, hi);
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(n));
}
Eigen::MatrixXd read_matrix(const JsonField& f, size_t r, size_t c, double lo, double hi) {
  f.size(r, "rows");
  Eigen::MatrixXd m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c));
  for (size_t i = 0; i < r; ++i) m.row(static_cast<Eigen::Index>(i)) = read_vector(f.at(i), c, lo, hi).transpose();
  return m;
}

ordered skeleton_json(const Model& m) {
  ordered joints = ordered::array();
  for (const Joint& j : m.skeleton.joints) {
    ordered channels = ordered::array();
    for (Channel c : j.channels) channels.push_back(channel_name(c));
    joints.push_back({{"name", j.name}, {"parent", j.parent}, {"offset", vec(j.offset)},
                      {"channels", channels},
                      {"end_site", j.end_site ? vec(*j.end_site) : ordered(nullptr)}});
  }
  const auto name = [&](int j) { return j >= 0 ? ordered(m.skeleton.joints[static_cast<size_t>(j)].name) : ordered(nullptr); };
  return {{"units", m.units}, {"up_axis", m.up_axis}, {"frame_time_s", m.frame_time_s},
          {"hip_height", m.hip_height}, {"pelvis", name(m.pelvis)},
          {"feet", {{"left", name(m.feet.left)}, {"right", name(m.feet.right)}}}, {"joints", joints}};
}

int joint_index(const Skeleton& sk, const JsonField& f) {
  const int j = sk.find(f.string());
  if (j < 0) f.reject("the name of a joint of the skeleton");
  return j;
}

void read_skeleton(const JsonField& s, Model& m) {
  m.units = s["units"].string();
  m.up_axis = static_cast<int>(s["up_axis"].integer(0, 2));
  m.frame_time_s = s["frame_time_s"].number(1e-6, 60);
  m.hip_height = s["hip_height"].number(1e-9, 1e9);
  const JsonField joints = s["joints"];
  const size_t n = joints.size();
  if (n == 0 || n > 4096) joints.fail("1 to 4096 joints", std::to_string(n));
  for (size_t i = 0; i < n; ++i) {
    const JsonField j = joints.at(i);
    Joint joint;
    joint.name = j["name"].nonempty_string();
    if (const int k = m.skeleton.find(joint.name); k >= 0)
      j["name"].fail("a name no other joint has", j["name"].found() + ", the name of joints[" + std::to_string(k) + "]");
    // The first joint is the root (-1), every other one's parent comes before it.
    joint.parent = static_cast<int>(i == 0 ? j["parent"].integer(-1, -1, "the root's parent index")
                                           : j["parent"].integer(0, static_cast<long long>(i) - 1,
                                                                 "the index of an earlier joint"));
    joint.offset = read_vector(j["offset"], 3, -1e9, 1e9);
    const JsonField ch = j["channels"];
    for (size_t c = 0; c < ch.size(); ++c) {
      const std::string cn = ch.at(c).choice({"Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation"});
      for (Channel k : {Channel::Xposition, Channel::Yposition, Channel::Zposition, Channel::Xrotation,
                        Channel::Yrotation, Channel::Zrotation})
        if (cn == channel_name(k)) joint.channels.push_back(k);
    }
    m.skeleton.joints.push_back(joint);
  }
  // End sites: null or [x, y, z].
  for (size_t i = 0; i < n; ++i) {
    const JsonField e = joints.at(i)["end_site"];
    if (!e.is_null()) m.skeleton.joints[i].end_site = read_vector(e, 3, -1e9, 1e9);
  }
  m.pelvis = joint_index(m.skeleton, s["pelvis"]);
  m.feet.left = joint_index(m.skeleton, s["feet"]["left"]);
  m.feet.right = joint_index(m.skeleton, s["feet"]["right"]);
}


// Objects indented, arrays of numbers (vectors, matrix rows) on one line each.
void pretty(const ordered& j, int indent, std::string& out) {
  const std::string pad(static_cast<size_t>(indent) * 2, ' ');
  const bool leaf_array = j.is_array() && std::all_of(j.begin(), j.end(), [](const ordered& e) {
    return e.is_primitive();
  });
  if (j.is_object() && !j.empty()) {
    out += "{\n";
    size_t k = 0;
    for (auto it = j.begin(); it != j.end(); ++it, ++k) {
      out += pad + "  " + ordered(it.key()).dump() + ": ";
      pretty(it.value(), indent + 1, out);
      out += k + 1 < j.size() ? ",\n" : "\n";
    }
    out += pad + "}";
  } else if (j.is_array() && !j.empty() && !leaf_array) {
    out += "[\n";
    for (size_t k = 0; k < j.size(); ++k) {
      out += pad + "  ";
      pretty(j[k], indent + 1, out);
      out += k + 1 < j.size() ? ",\n" : "\n";
    }
    out += pad + "]";
  } else {
    out += j.dump();
  }
}

}  // namespace

std::string model_to_json(const Model& m) {
  ordered signals = ordered::array();
  for (size_t k = 0; k < m.joints.size(); ++k)
    for (int a = 0; a < 3; ++a)
      signals.push_back({{"name", m.signal_names[3 * k + a]}, {"kind", "rotation"},
                         {"joint", m.skeleton.joints[static_cast<size_t>(m.joints[k])].name}, {"axis", a}});
  signals.push_back({{"name", m.signal_names.back()}, {"kind", "pelvis_height"}});
  ordered refs = ordered::array();
  for (const auto& q : m.reference_rotations) refs.push_back(ordered::array({q.w(), q.x(), q.y(), q.z()}));
  ordered styles = ordered::array();
  for (const StyleModel& s : m.styles) {
    ordered style = {{"name", s.name}, {"role", role_name(s.role)}, {"files", s.files}, {"frequency_hz", s.frequency_hz},
                     {"speed", s.speed}, {"turn_deg_per_cycle", s.turn_deg_per_cycle}};
    if (s.travel_deg != 0) style["travel_deg"] = s.travel_deg;  // absent: forwards
    style["hip_height"] = s.hip_height;
    style["vaf"] = s.vaf;
    style["means"] = vec(s.means);
    style["weights"] = rows(s.weights);
    styles.push_back(std::move(style));
  }
  ordered inputs = ordered::array();
  for (const auto& f : m.inputs) inputs.push_back({{"name", f.name}, {"sha256", f.sha256}});
  const LearnParameters& p = m.parameters;
  const ordered doc = {
      {"format", kFormat},
      {"version", Model::kFormatVersion},
      {"skeleton", skeleton_json(m)},
      {"signals", signals},
      {"reference_rotations", refs},
      {"samples", m.sample_count()},
      {"sources", rows(m.sources.transpose())},
      {"delays", rows(m.delays)},
      {"styles", styles},
      {"vaf", {{"model", m.vaf}, {"anechoic", m.vaf_table.anechoic}, {"pca", m.vaf_table.pca},
               {"ica", m.vaf_table.ica}, {"fourier", m.vaf_table.fourier}}},
      {"provenance",
       {{"software", "Synergy Studio"}, {"software_version", m.software_version}, {"inputs", inputs},
        {"iterations", m.iterations},
        {"parameters",
         {{"sources", p.sources}, {"samples", p.samples}, {"delay_window", p.delay_window},
          {"seed", p.seed}, {"restarts", p.restarts}, {"max_iterations", p.max_iterations},
          {"tolerance", p.tolerance}, {"per_cycle", p.per_cycle},
          {"balance_styles", p.balance_styles}, {"harmonic_energy", p.harmonic_energy}}}}}};
  ordered full = doc;
  if (!m.data_attribution.empty()) full["provenance"]["data_attribution"] = m.data_attribution;
  if (!m.source_harmonics.empty()) {  // absent: the sources were not limited
    full["vaf"]["unlimited"] = m.vaf_unlimited;
    full["source_harmonics"] = m.source_harmonics;
  }
  std::string out;
  pretty(full, 0, out);
  return out + "\n";
}

Model model_from_json(const std::string& text, const std::string& file) {
  const JsonDocument doc(text, file, throw_field_error<ModelError>);
  const JsonField root = doc.root();
  read_format_version(root, kFormat, Model::kFormatVersion);
  Model m;
  read_skeleton(root["skeleton"], m);

  const JsonField sig = root["signals"];
  const size_t I = sig.size();
  if (I < 2) sig.fail("at least 2 signals (a rotating joint's and the pelvis height)", std::to_string(I));
  for (size_t i = 0; i < I; ++i) {
    const JsonField s = sig.at(i);
    m.signal_names.push_back(s["name"].string());
    if (i + 1 == I) {
      const JsonField kind = s["kind"];
      if (!kind.is_string() || kind.string() != "pelvis_height")
        kind.reject("\"pelvis_height\" (the last signal is the pelvis height)");
    } else {
      s["kind"].choice({"rotation"});
      const JsonField joint = s["joint"];
      const int j = joint_index(m.skeleton, joint);
      const long long axis = s["axis"].integer(0, 2);
      if (axis != static_cast<long long>(i % 3))
        s["axis"].fail(std::to_string(i % 3) + " (rotation signals come in x, y, z triples)", std::to_string(axis));
      if (axis == 0) m.joints.push_back(j);
      else if (m.joints.back() != j)
        joint.fail(m.skeleton.joints[static_cast<size_t>(m.joints.back())].name +
                       " (the joint of signals[" + std::to_string(i - i % 3) + "]: a joint's three signals are consecutive)",
                   joint.found());
    }
  }
  if ((I - 1) % 3 != 0) sig.fail("3 signals per rotating joint plus the pelvis height", std::to_string(I));
  const JsonField refs = root["reference_rotations"];
  refs.size(m.joints.size(), "rotations (one per rotating joint)");
  for (size_t k = 0; k < m.joints.size(); ++k) {
    const Eigen::VectorXd q = read_vector(refs.at(k), 4, -1.0001, 1.0001);
    if (std::abs(q.norm() - 1) > 1e-3) refs.at(k).fail("a unit quaternion [w, x, y, z]", "one of length " + number_text(q.norm()));
    m.reference_rotations.emplace_back(q(0), q(1), q(2), q(3));
    m.reference_rotations.back().normalize();
  }
  const size_t N = static_cast<size_t>(root["samples"].integer(8, 100000));
  const JsonField src = root["sources"];
  const size_t J = src.size();
  if (J < 1 || J > 64) src.fail("1 to 64 sources", std::to_string(J));
  m.sources = read_matrix(src, J, N, -1e6, 1e6).transpose();
  m.delays = read_matrix(root["delays"], I, J, -0.5 - 1e-9, 0.5 + 1e-9);
  const JsonField styles = root["styles"];
  const size_t S = styles.size();
  if (S < 1) styles.fail("at least one style", "none");
  for (size_t s = 0; s < S; ++s) {
    const JsonField f = styles.at(s);
    StyleModel st;
    st.name = f["name"].nonempty_string();
    if (const int k = m.find_style(st.name); k >= 0)
      f["name"].fail("a name no other style has", f["name"].found() + ", the name of styles[" + std::to_string(k) + "]");
    st.role = default_role(st.name);
    if (const JsonField r = f["role"]; r.present())
      role_from_name(r.choice({"straight", "turn-left", "turn-right"}), st.role);
    const JsonField files = f["files"];
    for (size_t i = 0; i < files.size(); ++i) st.files.push_back(files.at(i).string());
    st.frequency_hz = f["frequency_hz"].number(0.05, 20);
    st.speed = f["speed"].number(0, 1e9);
    st.turn_deg_per_cycle = f["turn_deg_per_cycle"].number(-360, 360);
    st.travel_deg = f["travel_deg"].number_or(0, -180, 180);
    st.hip_height = f["hip_height"].number(0, 1e9);
    st.vaf = f["vaf"].number(-1e9, 1);
    st.means = read_vector(f["means"], I, -1e6, 1e6);
    st.weights = read_matrix(f["weights"], I, J, -1e6, 1e6);
    m.styles.push_back(std::move(st));
  }
  const JsonField vaf = root["vaf"];
  m.vaf = vaf["model"].number(-1e9, 1);
  for (auto [key, out] : {std::pair{"anechoic", &m.vaf_table.anechoic}, std::pair{"pca", &m.vaf_table.pca},
                          std::pair{"ica", &m.vaf_table.ica}, std::pair{"fourier", &m.vaf_table.fourier}}) {
    const JsonField a = vaf[key];
    for (size_t i = 0; i < a.size(); ++i) out->push_back(a.at(i).number(-1e9, 1));
  }
  if (const JsonField h = root["source_harmonics"]; h.present()) {
    h.size(J, J == 1 ? "source" : "sources");
    for (size_t j = 0; j < J; ++j) m.source_harmonics.push_back(static_cast<int>(h.at(j).integer(1, (N - 1) / 2)));
    m.vaf_unlimited = vaf["unlimited"].number(-1e9, 1);
  }
  const JsonField prov = root["provenance"];
  m.software_version = prov["software_version"].string();
  if (const JsonField credit = prov["data_attribution"]; credit.present()) m.data_attribution = credit.string();
  m.iterations = static_cast<int>(prov["iterations"].integer(0, 100000000));
  const JsonField inputs = prov["inputs"];
  for (size_t i = 0; i < inputs.size(); ++i)
    m.inputs.push_back({inputs.at(i)["name"].string(), inputs.at(i)["sha256"].string()});
  const JsonField p = prov["parameters"];
  m.parameters.sources = static_cast<int>(p["sources"].integer(1, 64));
  m.parameters.samples = static_cast<int>(p["samples"].integer(8, 100000));
  m.parameters.delay_window = p["delay_window"].number(0, 0.5);
  m.parameters.seed = static_cast<unsigned>(p["seed"].integer(0, 4294967295LL));
  m.parameters.restarts = static_cast<int>(p["restarts"].integer(1, 1000));
  m.parameters.max_iterations = static_cast<int>(p["max_iterations"].integer(1, 100000000));
  m.parameters.tolerance = p["tolerance"].number(0, 1);
  m.parameters.per_cycle = p["per_cycle"].boolean();
  // Added after format version 1's first files, which fitted the pooled residual.
  m.parameters.balance_styles = p["balance_styles"].boolean_or(false);
  m.parameters.harmonic_energy = p["harmonic_energy"].number_or(0, 0, 1);  // absent: not limited
  if (m.parameters.sources != static_cast<int>(J))
    p["sources"].fail(std::to_string(J) + " (the number of sources)", std::to_string(m.parameters.sources));
  return m;
}

void save_model(const Model& model, const std::string& path) {
  write_file_atomic(path, model_to_json(model));
}

Model load_model(const std::string& path) {
  return model_from_json(read_text_file(path, 1ull << 30), path);
}

int neutral_style(const Model& model) {
  if (model.styles.empty()) return -1;
  for (const char* name : {"neutral", "normal"})
    if (model.find_style(name) >= 0) return model.find_style(name);
  return 0;
}

double units_per_metre(const Model& model) {
  const double m = guess_metres_per_unit(model.hip_height);
  if (m <= 0) {
    char b[200];
    std::snprintf(b, sizeof b,
                  "the model's hip height %g fits no length unit (0.6-1.3 m in m, dm, cm, mm or inches); "
                  "its figures cannot be placed in metres",
                  model.hip_height);
    throw std::invalid_argument(b);
  }
  return 1 / m;
}

}  // namespace synergy
