// Recording a simulation for export: one BVH per avatar (its scaled skeleton, the local joint
// rotations and root translation of every recorded frame) or one glTF file of the whole crowd,
// and a CSV of the root paths.
#pragma once

#include <Eigen/Geometry>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "crowd/gltf.h"
#include "crowd/simulation.h"

namespace synergy {

// How the BVH files are written (docs/export.md).
struct BvhExport {
  double model_units_per_m = 100;  // the model's (Simulation::units_per_m(), units_per_metre)
  double file_units_per_m = 1;     // 1: metres, 100: centimetres
};

// The standard BVH of a clip posed by the model's skeleton (standard_bvh_clip, mocap/bvh.h):
// the T-pose straightened from the model's reference rotations, lengths in the file's units,
// the floor's x along the file's X and its y along -Z (Y up). Throws std::invalid_argument as
// standard_bvh_clip.
Clip export_bvh_clip(const Model& model, const Clip& clip, const BvhExport& how = {});

// The glTF figure of a walk of `model` (a clip in the model's form, skeleton scaled by
// `body_scale`): its standard BVH clip in metres (export_bvh_clip) and its mannequin, the body
// proportioned from the model's hip height times `body_scale`.
GltfFigure gltf_figure(const Model& model, const Clip& clip, double model_units_per_m, double body_scale,
                       const std::string& name, const Rgb& colour);

class CrowdRecorder {
 public:
  // Records `fps` frames a second, frame 0 at the first record()'s time (call it once before
  // the first step, for the start state). A frame between two steps is interpolated from them:
  // rotations by slerp, positions, emotion and turn linearly, the heading the shorter way.
  // Throws std::invalid_argument if fps is not positive or recording `frames` frames of this
  // crowd would need more than `max_bytes`.
  CrowdRecorder(const Simulation& sim, double fps, long long frames, long long max_bytes = 2ll << 30);

  // Call after each step (and once before the first, for the start frame).
  void record(const Simulation& sim);

  int frames() const { return frames_; }
  double fps() const { return fps_; }
  // The recorded animation of avatar a as a clip in the model's form (skeleton scaled by its
  // size, frame time 1 / fps).
  Clip clip(const Simulation& sim, int a) const;
  // The same as written to avatar_<a>.bvh (export_bvh_clip).
  Clip bvh_clip(const Simulation& sim, int a, const BvhExport& how = {}) const;
  // avatar_<index>.bvh for every avatar and paths.csv (time_s, avatar, x_m, y_m, heading_rad,
  // emotion, turn) in `dir` (created if needed), each file written atomically. Throws
  // std::runtime_error naming the file on I/O failure.
  void write(const Simulation& sim, const std::string& dir, const BvhExport& how = {}) const;
  // crowd.glb (or .gltf with `binary` false): every avatar as a figure "avatar_<index>" in the
  // colour of its styles mixed by its emotion at the start (style_colour), metres; and
  // paths.csv, in `dir` (created if needed), each written atomically. Throws as write().
  void write_gltf(const Simulation& sim, const std::string& dir, bool binary = true) const;
  // The figures write_gltf writes: avatar a's, and all.
  GltfFigure gltf_figure(const Simulation& sim, int a) const;
  std::vector<GltfFigure> gltf_figures(const Simulation& sim) const;

 private:
  void write_paths(const std::string& dir) const;
  struct Step {  // one avatar's recorded state at one step
    Eigen::Vector3d root;
    Eigen::Vector2d floor_m;
    double heading_rad, emotion, turn;
  };
  void capture(const Simulation& sim, std::vector<Eigen::Quaterniond>& rotations, std::vector<Step>& steps) const;
  void emit(double w);

  double fps_, steps_per_frame_;
  long long calls_ = 0;
  int frames_ = 0, joints_ = 0, avatars_ = 0;
  double start_s_ = 0;
  std::vector<Eigen::Quaterniond> rotations_;  // frame, avatar, joint
  std::vector<Eigen::Vector3d> roots_;         // frame, avatar (unscaled local translation)
  std::vector<Eigen::Quaterniond> before_r_, now_r_;  // the last two steps (avatar, joint)
  std::vector<Step> before_, now_;
  std::vector<double> first_emotion_;  // each avatar's emotion at the first record()
  std::string csv_;
};

// A scenario's animation from its start to a file (the studio's File > Export animation…).
struct AnimationExport {
  std::string path;         // .bvh (one avatar), .glb or .gltf (one avatar or all)
  int avatar = -1;          // -1: every avatar (glTF only)
  double fps = 30;
  double duration_s = 10;   // simulated seconds
  std::optional<double> alpha;  // the coupling within each avatar (eq. 8), else the scenario's
};
struct AnimationResult {
  int frames = 0;
  bool cancelled = false;   // progress() said stop: nothing written
};
// Runs `scenario` (its own Simulation, from the start) for how.duration_s, recording at how.fps,
// and writes the file atomically: BVH in metres (export_bvh_clip), glTF as write_gltf.
// `progress(step, steps)` is called every few steps; false cancels. Throws std::invalid_argument
// naming the file for a bad path, format, avatar, rate or duration, std::runtime_error naming it
// if it cannot be written.
AnimationResult export_animation(const Model& model, const Scenario& scenario, const std::vector<PhaseMaps>& maps,
                                 const AnimationExport& how,
                                 const std::function<bool(long long, long long)>& progress = {});

}  // namespace synergy
