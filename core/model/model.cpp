#include "model/model.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "util/file_io.h"

namespace synergy {

using nlohmann::json;
using ordered = nlohmann::ordered_json;

ModelError::ModelError(const std::string& file, const std::string& field, const std::string& reason)
    : std::runtime_error(file + ": " + (field.empty() ? "" : field + ": ") + reason) {}

int Model::find_style(const std::string& name) const {
  for (size_t i = 0; i < styles.size(); ++i)
    if (styles[i].name == name) return static_cast<int>(i);
  return -1;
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

// Walks a JSON document with a path for messages.
class Field {
 public:
  Field(const json& j, std::string path, const std::string& file) : j_(j), path_(std::move(path)), file_(file) {}

  [[noreturn]] void fail(const std::string& reason) const { throw ModelError(file_, path_, reason); }

  Field operator[](const char* key) const {
    if (!j_.is_object()) fail("expected an object");
    auto it = j_.find(key);
    const std::string p = path_.empty() ? key : path_ + "." + key;
    if (it == j_.end()) throw ModelError(file_, p, "missing");
    return Field(*it, p, file_);
  }
  bool is_null() const { return j_.is_null(); }
  bool has(const char* key) const { return j_.is_object() && j_.contains(key); }
  Field at(size_t i) const { return Field(j_[i], path_ + "[" + std::to_string(i) + "]", file_); }
  size_t size(size_t expected = SIZE_MAX, const char* what = "entries") const {
    if (!j_.is_array()) fail("expected an array");
    if (expected != SIZE_MAX && j_.size() != expected)
      fail("expected " + std::to_string(expected) + " " + what + ", found " + std::to_string(j_.size()));
    return j_.size();
  }
  double number(double lo = -1e300, double hi = 1e300) const {
    if (!j_.is_number()) fail("expected a number");
    const double v = j_.get<double>();
    if (!std::isfinite(v) || v < lo || v > hi)
      fail("value " + std::to_string(v) + " outside " + std::to_string(lo) + ".." + std::to_string(hi));
    return v;
  }
  long long integer(long long lo, long long hi) const {
    if (!j_.is_number_integer()) fail("expected an integer");
    const long long v = j_.get<long long>();
    if (v < lo || v > hi) fail("value " + std::to_string(v) + " outside " + std::to_string(lo) + ".." + std::to_string(hi));
    return v;
  }
  std::string string() const {
    if (!j_.is_string()) fail("expected a string");
    return j_.get<std::string>();
  }
  bool boolean() const {
    if (!j_.is_boolean()) fail("expected true or false");
    return j_.get<bool>();
  }
  Eigen::VectorXd vector(size_t n, double lo = -1e300, double hi = 1e300) const {
    size(n, "values");
    Eigen::VectorXd v(static_cast<Eigen::Index>(n));
    for (size_t i = 0; i < n; ++i) v(static_cast<Eigen::Index>(i)) = at(i).number(lo, hi);
    return v;
  }
  Eigen::MatrixXd matrix(size_t r, size_t c, double lo = -1e300, double hi = 1e300) const {
    size(r, "rows");
    Eigen::MatrixXd m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c));
    for (size_t i = 0; i < r; ++i) m.row(static_cast<Eigen::Index>(i)) = at(i).vector(c, lo, hi).transpose();
    return m;
  }
  const std::string& path() const { return path_; }

 private:
  const json& j_;
  std::string path_;
  const std::string& file_;
};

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

int joint_index(const Skeleton& sk, const Field& f) {
  const std::string n = f.string();
  const int j = sk.find(n);
  if (j < 0) f.fail("no joint named '" + n + "' in the skeleton");
  return j;
}

void read_skeleton(const Field& s, Model& m) {
  m.units = s["units"].string();
  m.up_axis = static_cast<int>(s["up_axis"].integer(0, 2));
  m.frame_time_s = s["frame_time_s"].number(1e-6, 60);
  m.hip_height = s["hip_height"].number(1e-9, 1e9);
  const Field joints = s["joints"];
  const size_t n = joints.size();
  if (n == 0 || n > 4096) joints.fail("expected 1 to 4096 joints");
  for (size_t i = 0; i < n; ++i) {
    const Field j = joints.at(i);
    Joint joint;
    joint.name = j["name"].string();
    if (joint.name.empty()) j["name"].fail("empty joint name");
    if (m.skeleton.find(joint.name) >= 0) j["name"].fail("duplicate joint name '" + joint.name + "'");
    joint.parent = static_cast<int>(j["parent"].integer(i == 0 ? -1 : 0, static_cast<long long>(i) - 1));
    if (i == 0 && joint.parent != -1) j["parent"].fail("the first joint must be the root (-1)");
    joint.offset = j["offset"].vector(3, -1e9, 1e9);
    const Field ch = j["channels"];
    for (size_t c = 0; c < ch.size(); ++c) {
      const std::string cn = ch.at(c).string();
      bool found = false;
      for (Channel k : {Channel::Xposition, Channel::Yposition, Channel::Zposition, Channel::Xrotation,
                        Channel::Yrotation, Channel::Zrotation})
        if (cn == channel_name(k)) {
          joint.channels.push_back(k);
          found = true;
        }
      if (!found) ch.at(c).fail("unknown channel '" + cn + "'");
    }
    m.skeleton.joints.push_back(joint);
  }
  // End sites: null or [x, y, z].
  for (size_t i = 0; i < n; ++i) {
    const Field e = joints.at(i)["end_site"];
    if (!e.is_null()) m.skeleton.joints[i].end_site = e.vector(3, -1e9, 1e9);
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
  for (const StyleModel& s : m.styles)
    styles.push_back({{"name", s.name}, {"files", s.files}, {"frequency_hz", s.frequency_hz},
                      {"speed", s.speed}, {"turn_deg_per_cycle", s.turn_deg_per_cycle},
                      {"hip_height", s.hip_height}, {"vaf", s.vaf}, {"means", vec(s.means)},
                      {"weights", rows(s.weights)}});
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
          {"balance_styles", p.balance_styles}}}}}};
  std::string out;
  pretty(doc, 0, out);
  return out + "\n";
}

Model model_from_json(const std::string& text, const std::string& file) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {  // parse errors, and numbers too large for a double (406)
    throw ModelError(file, "", std::string("not valid JSON (") + e.what() + ")");
  }
  const Field root(doc, "", file);
  if (!doc.is_object()) root.fail("expected a JSON object");
  if (root["format"].string() != kFormat) root["format"].fail("not a Synergy Studio model (expected \"synergy-model\")");
  const long long version = root["version"].integer(1, 1000000);
  if (version > Model::kFormatVersion)
    root["version"].fail("version " + std::to_string(version) + " is newer than this program reads (" +
                         std::to_string(Model::kFormatVersion) + "); update Synergy Studio");
  Model m;
  read_skeleton(root["skeleton"], m);

  const Field sig = root["signals"];
  const size_t I = sig.size();
  if (I < 2) sig.fail("expected at least one rotating joint and the pelvis height");
  for (size_t i = 0; i < I; ++i) {
    const Field s = sig.at(i);
    m.signal_names.push_back(s["name"].string());
    const std::string kind = s["kind"].string();
    if (i + 1 == I) {
      if (kind != "pelvis_height") s["kind"].fail("the last signal must be the pelvis height");
    } else {
      if (kind != "rotation") s["kind"].fail("expected \"rotation\"");
      const int j = joint_index(m.skeleton, s["joint"]);
      const long long axis = s["axis"].integer(0, 2);
      if (axis != static_cast<long long>(i % 3)) s["axis"].fail("rotation signals come in x, y, z triples");
      if (axis == 0) m.joints.push_back(j);
      else if (m.joints.back() != j) s["joint"].fail("a joint's three signals must be consecutive");
    }
  }
  if ((I - 1) % 3 != 0) sig.fail("expected 3 signals per rotating joint plus the pelvis height");
  const Field refs = root["reference_rotations"];
  refs.size(m.joints.size(), "rotations (one per rotating joint)");
  for (size_t k = 0; k < m.joints.size(); ++k) {
    const Eigen::VectorXd q = refs.at(k).vector(4, -1.0001, 1.0001);
    if (std::abs(q.norm() - 1) > 1e-3) refs.at(k).fail("not a unit quaternion");
    m.reference_rotations.emplace_back(q(0), q(1), q(2), q(3));
    m.reference_rotations.back().normalize();
  }
  const size_t N = static_cast<size_t>(root["samples"].integer(8, 100000));
  const Field src = root["sources"];
  const size_t J = src.size();
  if (J < 1 || J > 64) src.fail("expected 1 to 64 sources");
  m.sources = src.matrix(J, N, -1e6, 1e6).transpose();
  m.delays = root["delays"].matrix(I, J, -0.5 - 1e-9, 0.5 + 1e-9);
  const Field styles = root["styles"];
  const size_t S = styles.size();
  if (S < 1) styles.fail("expected at least one style");
  for (size_t s = 0; s < S; ++s) {
    const Field f = styles.at(s);
    StyleModel st;
    st.name = f["name"].string();
    if (st.name.empty()) f["name"].fail("empty style name");
    if (m.find_style(st.name) >= 0) f["name"].fail("duplicate style name '" + st.name + "'");
    const Field files = f["files"];
    for (size_t i = 0; i < files.size(); ++i) st.files.push_back(files.at(i).string());
    st.frequency_hz = f["frequency_hz"].number(0.05, 20);
    st.speed = f["speed"].number(0, 1e9);
    st.turn_deg_per_cycle = f["turn_deg_per_cycle"].number(-360, 360);
    st.hip_height = f["hip_height"].number(0, 1e9);
    st.vaf = f["vaf"].number(-1e9, 1);
    st.means = f["means"].vector(I, -1e6, 1e6);
    st.weights = f["weights"].matrix(I, J, -1e6, 1e6);
    m.styles.push_back(std::move(st));
  }
  const Field vaf = root["vaf"];
  m.vaf = vaf["model"].number(-1e9, 1);
  for (auto [key, out] : {std::pair{"anechoic", &m.vaf_table.anechoic}, std::pair{"pca", &m.vaf_table.pca},
                          std::pair{"ica", &m.vaf_table.ica}, std::pair{"fourier", &m.vaf_table.fourier}}) {
    const Field a = vaf[key];
    for (size_t i = 0; i < a.size(); ++i) out->push_back(a.at(i).number(-1e9, 1));
  }
  const Field prov = root["provenance"];
  m.software_version = prov["software_version"].string();
  m.iterations = static_cast<int>(prov["iterations"].integer(0, 100000000));
  const Field inputs = prov["inputs"];
  for (size_t i = 0; i < inputs.size(); ++i)
    m.inputs.push_back({inputs.at(i)["name"].string(), inputs.at(i)["sha256"].string()});
  const Field p = prov["parameters"];
  m.parameters.sources = static_cast<int>(p["sources"].integer(1, 64));
  m.parameters.samples = static_cast<int>(p["samples"].integer(8, 100000));
  m.parameters.delay_window = p["delay_window"].number(0, 0.5);
  m.parameters.seed = static_cast<unsigned>(p["seed"].integer(0, 4294967295LL));
  m.parameters.restarts = static_cast<int>(p["restarts"].integer(1, 1000));
  m.parameters.max_iterations = static_cast<int>(p["max_iterations"].integer(1, 100000000));
  m.parameters.tolerance = p["tolerance"].number(0, 1);
  m.parameters.per_cycle = p["per_cycle"].boolean();
  // Added after format version 1's first files, which fitted the pooled residual.
  if (p.has("balance_styles")) m.parameters.balance_styles = p["balance_styles"].boolean();
  if (m.parameters.sources != static_cast<int>(J)) p["sources"].fail("does not match the number of sources");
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

}  // namespace synergy
