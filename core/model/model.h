// The learned model and its file format, *.synergy.json (see docs/model-format.md).
//
// Everything downstream reads this: the skeleton, the signal list, the shared sources and
// delays, and per style its weights, mean joint angles, gait frequency and name (paper eq. 1, 7).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "mocap/clip.h"
#include "mocap/feet.h"
#include "util/error.h"

namespace synergy {

// A model file could not be read: a FieldError (util/error.h). what() is "file: field: expected
// E, found F", e.g. "walk.synergy.json: styles[3].weights: expected 64 rows, found 63".
class ModelError : public FieldError {
 public:
  using FieldError::FieldError;
};

// What a style is for in a crowd (docs/model-format.md): a straight walk, or a curved walk that
// the crowd morphs toward to turn left or right (eq. 14). The user says which in `synergy learn
// --role` or the studio's Data tab; a file without the field takes default_role of the name.
enum class StyleRole { straight, turn_left, turn_right };

// "straight", "turn-left", "turn-right".
const char* role_name(StyleRole role);
// The role of that name; false for another name.
bool role_from_name(const std::string& name, StyleRole& role);
// The role a style's name suggests: "turn-left" and "turn-left-..." (the labels learning gives
// curved walks, mocap/style_label.h) turn left, the same for right, every other name straight.
StyleRole default_role(const std::string& style_name);

struct StyleModel {
  std::string name;
  StyleRole role = StyleRole::straight;
  std::vector<std::string> files;  // clip file names it was learned from
  double frequency_hz = 0;         // gait cycles per second
  double speed = 0;                // walking speed of the capture, skeleton units per second
  double turn_deg_per_cycle = 0;   // heading change per cycle (positive: left turn, Y up)
  double hip_height = 0;           // of the captured actor, units
  // Direction of travel relative to the heading the synthesis walks (mocap/signals.h): 0 for
  // walking forwards, 180 backwards.
  double travel_deg = 0;
  Eigen::VectorXd means;           // I: mean of every signal over the cycle (m_i^s)
  Eigen::MatrixXd weights;         // I x J (w_ij^s)
  double vaf = 0;                  // the model's VAF on this style alone
};

struct VafTable {  // VAF for 1..K components; index 0 = one component
  std::vector<double> anechoic, pca, ica, fourier;
};

struct InputFile {
  std::string name;    // file name (no directories)
  std::string sha256;  // of the file's bytes
};

struct LearnParameters {
  int sources = 3;
  int samples = 100;
  double delay_window = 0.5;  // cycles
  unsigned seed = 1;
  int restarts = 6;
  int max_iterations = 150;
  double tolerance = 1e-7;
  bool per_cycle = false;  // sources and delays fitted to every cycle rather than the averages
  // Every trial of the fit counts equally: each is scaled to the same total variance before
  // the demixing, which then minimises the sum of the trials' unexplained fractions (1 - their
  // VAF) instead of the pooled residual, where styles of large movements outweigh the small.
  bool balance_styles = false;
  // Each source limited to the fewest harmonics that hold this share of its variance
  // (harmonics_holding, synergy/anechoic.h), the weights then fitted again; 0: not limited (a
  // model file without the field was learnt so).
  double harmonic_energy = 0.9999;

  bool operator==(const LearnParameters&) const = default;
};

struct Model {
  static constexpr int kFormatVersion = 1;

  // Skeleton of the first clip: hierarchy, offsets (units), channels for BVH export.
  Skeleton skeleton;
  std::string units;
  int up_axis = 1;
  double frame_time_s = 0;  // of the capture (for export at the captured rate)
  int pelvis = -1;
  Feet feet;
  double hip_height = 0;  // of the skeleton, units

  // Signals: 3 per rotating joint (rotation vector against the reference rotation, radians),
  // then the pelvis height divided by the hip height.
  std::vector<int> joints;
  std::vector<std::string> signal_names;
  std::vector<Eigen::Quaterniond> reference_rotations;  // per rotating joint

  Eigen::MatrixXd sources;  // N samples x J, unit RMS
  Eigen::MatrixXd delays;   // I x J, fractions of a cycle
  std::vector<StyleModel> styles;

  double vaf = 0;  // anechoic model on all styles' averaged cycles
  // With LearnParameters::harmonic_energy: the harmonics each source kept, and the VAF before
  // the limit (vaf is after it). Empty, 0: not limited.
  std::vector<int> source_harmonics;
  double vaf_unlimited = 0;
  int iterations = 0;
  VafTable vaf_table;
  LearnParameters parameters;
  std::vector<InputFile> inputs;
  std::string software_version;
  // The credit and licence of the motion data the model was learned from, to be carried with
  // what is made from it (provenance.data_attribution; exports write it, e.g. glTF's
  // asset.copyright). Empty: none stated (learn leaves it so; learn --onto keeps the model's).
  std::string data_attribution;

  int signal_count() const { return static_cast<int>(signal_names.size()); }
  int source_count() const { return static_cast<int>(sources.cols()); }
  int sample_count() const { return static_cast<int>(sources.rows()); }
  int find_style(const std::string& name) const;  // -1 if absent
  int find_role(StyleRole role) const;             // the first style with it, -1 if none
};

// Index of the neutral style ("neutral", or Bandai's "normal"), else 0; -1 without styles. The
// reference of difference views and of the phase-space maps' training oscillator.
int neutral_style(const Model& model);

// The model's length units per metre, from the skeleton's hip height (guess_metres_per_unit):
// 100 for a model in centimetres (the bundled one), 1 in metres (CMU's ASF/AMC). Everything
// that places a model's figures in a metric world (crowds, exports) scales by it. Throws
// std::invalid_argument when the hip height fits no unit.
double units_per_metre(const Model& model);

std::string model_to_json(const Model& model);
// Parses and validates (format, version, types, sizes, ranges). `file` names it in errors.
// Throws ModelError.
Model model_from_json(const std::string& text, const std::string& file);

// Atomic save (temporary file, fsync, rename). Throws std::runtime_error on I/O failure, leaving
// any previous file intact.
void save_model(const Model& model, const std::string& path);
// Throws ModelError (or MocapError when the file cannot be read at all).
Model load_model(const std::string& path);

}  // namespace synergy
