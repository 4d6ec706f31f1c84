#include "crowd/export.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "crowd/navigation.h"
#include "mocap/bvh.h"
#include "util/file_io.h"

namespace synergy {

Clip export_bvh_clip(const Model& model, const Clip& clip, const BvhExport& how) {
  StandardBvhOptions o;
  o.scale = how.file_units_per_m / how.model_units_per_m;
  o.units = how.file_units_per_m == 1 ? "m" : how.file_units_per_m == 100 ? "cm" : "";
  // The runtime's floor is the two axes after the up axis, (up + 1, up + 2) % 3 (propagation.h):
  // floor x goes to X, floor y to -Z, up to Y (a right-handed turn).
  const int up = std::clamp(model.up_axis, 0, 2);
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  m.col((up + 1) % 3) = Eigen::Vector3d::UnitX();
  m.col((up + 2) % 3) = -Eigen::Vector3d::UnitZ();
  m.col(up) = Eigen::Vector3d::UnitY();
  o.world = Eigen::Quaterniond(m);
  o.standing.assign(model.skeleton.joints.size(), Eigen::Quaterniond::Identity());
  for (size_t i = 0; i < model.joints.size() && i < model.reference_rotations.size(); ++i)
    o.standing[static_cast<size_t>(model.joints[i])] = model.reference_rotations[i];
  return standard_bvh_clip(clip, o);
}

GltfFigure gltf_figure(const Model& model, const Clip& clip, double model_units_per_m, double body_scale,
                       const std::string& name, const Rgb& colour) {
  GltfFigure f;
  f.name = name;
  f.colour = colour;
  f.clip = export_bvh_clip(model, clip, BvhExport{model_units_per_m, 1});
  auto joint_name = [&](int j) {
    return j >= 0 && static_cast<size_t>(j) < model.skeleton.joints.size() ? model.skeleton.joints[static_cast<size_t>(j)].name : std::string();
  };
  f.limbs = gltf_limbs(f.clip, joint_name(model.feet.left), joint_name(model.feet.right),
                       model.hip_height * body_scale / model_units_per_m);
  return f;
}

CrowdRecorder::CrowdRecorder(const Simulation& sim, double fps, long long frames, long long max_bytes)
    : fps_(fps), steps_per_frame_(1 / (fps * sim.dt_s())), joints_(sim.frames().joint_count()), avatars_(sim.size()) {
  if (!(fps > 0) || !std::isfinite(steps_per_frame_))
    throw std::invalid_argument("recording at " + std::to_string(fps) + " frames a second: expected a positive rate");
  const long long per_frame = static_cast<long long>(sim.size()) *
                              (joints_ * static_cast<long long>(sizeof(Eigen::Quaterniond)) + 24 + 80);
  if (frames * per_frame > max_bytes)
    throw std::invalid_argument("recording " + std::to_string(frames) + " frames of " + std::to_string(sim.size()) +
                                " avatars needs " + std::to_string(frames * per_frame >> 20) + " MB, more than " +
                                std::to_string(max_bytes >> 20) + " MB; use fewer avatars or a shorter duration");
  rotations_.reserve(static_cast<size_t>(frames * sim.size() * joints_));
  roots_.reserve(static_cast<size_t>(frames * sim.size()));
  csv_ = "time_s,avatar,x_m,y_m,heading_rad,emotion,turn\n";
}

void CrowdRecorder::capture(const Simulation& sim, std::vector<Eigen::Quaterniond>& rotations,
                            std::vector<Step>& steps) const {
  const Clip& f = sim.frames();
  const int pelvis = sim.model().pelvis;
  rotations.resize(static_cast<size_t>(avatars_ * joints_));
  steps.resize(static_cast<size_t>(avatars_));
  for (int a = 0; a < avatars_; ++a) {
    for (int j = 0; j < joints_; ++j) rotations[static_cast<size_t>(a * joints_ + j)] = f.rotation(a, j);
    steps[static_cast<size_t>(a)] = {f.translation(a, pelvis), sim.root_m(a), sim.heading_rad(a), sim.emotion(a),
                                     sim.turn(a)};
  }
}

// One frame at fraction w of the way from the step before to the last.
void CrowdRecorder::emit(double w) {
  char line[160];
  const double time = start_s_ + frames_ / fps_;
  for (int a = 0; a < avatars_; ++a) {
    const size_t i = static_cast<size_t>(a);
    for (int j = 0; j < joints_; ++j) {
      const size_t k = i * static_cast<size_t>(joints_) + static_cast<size_t>(j);
      rotations_.push_back(w == 0 ? before_r_[k] : w == 1 ? now_r_[k] : before_r_[k].slerp(w, now_r_[k]));
    }
    const Step& b = before_[i];
    const Step& n = now_[i];
    const auto mix = [w](double x, double y) { return w == 0 ? x : w == 1 ? y : x + w * (y - x); };
    roots_.push_back(w == 0 ? b.root : w == 1 ? n.root : Eigen::Vector3d(b.root + w * (n.root - b.root)));
    const Eigen::Vector2d p = w == 0 ? b.floor_m : w == 1 ? n.floor_m : Eigen::Vector2d(b.floor_m + w * (n.floor_m - b.floor_m));
    const double turned = wrap_angle(n.heading_rad - b.heading_rad);  // the shorter way round
    const double heading = w == 0 ? b.heading_rad : w == 1 ? n.heading_rad : b.heading_rad + w * turned;
    std::snprintf(line, sizeof line, "%.4f,%d,%.4f,%.4f,%.5f,%.4f,%.4f\n", time, a, p.x(), p.y(), heading,
                  mix(b.emotion, n.emotion), mix(b.turn, n.turn));
    csv_ += line;
  }
  ++frames_;
}

void CrowdRecorder::record(const Simulation& sim) {
  std::swap(before_r_, now_r_);
  std::swap(before_, now_);
  capture(sim, now_r_, now_);
  if (calls_++ == 0) {
    start_s_ = sim.time_s();
    first_emotion_.resize(now_.size());
    for (size_t a = 0; a < now_.size(); ++a) first_emotion_[a] = now_[a].emotion;
    before_r_ = now_r_;
    before_ = now_;
    emit(1);
    return;
  }
  // Frame k lies k * steps_per_frame_ steps after the first call; this call is step calls_ - 1.
  const double step = static_cast<double>(calls_ - 1);
  for (;;) {
    const double at = frames_ * steps_per_frame_;
    const double nearest = std::round(at);
    const double u = std::abs(at - nearest) < 1e-6 ? nearest : at;  // a whole step is exact
    if (u > step) break;
    emit(1 - (step - u));
  }
}

Clip CrowdRecorder::clip(const Simulation& sim, int a) const {
  Clip c;
  c.source = "avatar_" + std::to_string(a) + ".bvh";
  c.skeleton = sim.frames().skeleton;
  c.up_axis = sim.frames().up_axis;
  c.frame_time_s = 1 / fps_;
  const double k = sim.scale(a);
  for (Joint& j : c.skeleton.joints) {
    j.offset *= k;
    if (j.end_site) *j.end_site *= k;
  }
  c.resize(frames_);
  const size_t n = static_cast<size_t>(sim.size());
  for (int f = 0; f < frames_; ++f) {
    const size_t base = (static_cast<size_t>(f) * n + static_cast<size_t>(a));
    for (int j = 0; j < joints_; ++j) c.rotation(f, j) = rotations_[base * static_cast<size_t>(joints_) + static_cast<size_t>(j)];
    c.translation(f, sim.model().pelvis) = roots_[base] * k;
  }
  return c;
}

Clip CrowdRecorder::bvh_clip(const Simulation& sim, int a, const BvhExport& how) const {
  return export_bvh_clip(sim.model(), clip(sim, a), how);
}

namespace {
void make_directory(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir + ": cannot create the directory (" + ec.message() + ")");
}
}  // namespace

void CrowdRecorder::write_paths(const std::string& dir) const {
  write_file_atomic((std::filesystem::path(dir) / "paths.csv").string(), csv_);
}

void CrowdRecorder::write(const Simulation& sim, const std::string& dir, const BvhExport& how) const {
  make_directory(dir);
  for (int a = 0; a < sim.size(); ++a)
    write_bvh(bvh_clip(sim, a, how), (std::filesystem::path(dir) / ("avatar_" + std::to_string(a) + ".bvh")).string());
  write_paths(dir);
}

GltfFigure CrowdRecorder::gltf_figure(const Simulation& sim, int a) const {
  const double mu = first_emotion_.empty() ? sim.emotion(a) : first_emotion_[static_cast<size_t>(a)];
  return synergy::gltf_figure(sim.model(), clip(sim, a), sim.units_per_m(), sim.scale(a), "avatar_" + std::to_string(a),
                              mix_colour(style_colour(sim.style_from(a)), style_colour(sim.style_to(a)), mu));
}

std::vector<GltfFigure> CrowdRecorder::gltf_figures(const Simulation& sim) const {
  std::vector<GltfFigure> figures;
  figures.reserve(static_cast<size_t>(sim.size()));
  for (int a = 0; a < sim.size(); ++a) figures.push_back(gltf_figure(sim, a));
  return figures;
}

void CrowdRecorder::write_gltf(const Simulation& sim, const std::string& dir, bool binary) const {
  make_directory(dir);
  synergy::write_gltf(gltf_figures(sim), (std::filesystem::path(dir) / (binary ? "crowd.glb" : "crowd.gltf")).string(),
                      sim.model().data_attribution);
  write_paths(dir);
}

AnimationResult export_animation(const Model& model, const Scenario& scenario, const std::vector<PhaseMaps>& maps,
                                 const AnimationExport& how,
                                 const std::function<bool(long long, long long)>& progress) {
  const bool gltf = is_gltf_path(how.path);
  std::string ext = how.path.size() > 4 ? how.path.substr(how.path.size() - 4) : std::string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const bool bvh = ext == ".bvh";
  if (!gltf && !bvh) throw std::invalid_argument(how.path + ": expected a file name ending in .bvh, .glb or .gltf");
  if (how.avatar < -1) throw std::invalid_argument(how.path + ": no avatar " + std::to_string(how.avatar));
  if (bvh && how.avatar < 0)
    throw std::invalid_argument(how.path + ": a BVH file holds one figure: choose an avatar, or write .glb for the crowd");
  if (!(how.fps > 0) || !(how.duration_s > 0) || !std::isfinite(how.fps) || !std::isfinite(how.duration_s))
    throw std::invalid_argument(how.path + ": expected a positive frame rate and duration");
  Scenario run = scenario;
  run.duration_s = how.duration_s;
  Simulation sim(model, run, maps, SimulationOptions{});
  if (how.alpha) sim.set_alpha(*how.alpha);
  if (how.avatar >= sim.size())
    throw std::invalid_argument(how.path + ": no avatar " + std::to_string(how.avatar) + ": the scenario has " +
                                std::to_string(sim.size()));
  const long long steps = std::llround(how.duration_s / sim.dt_s());
  CrowdRecorder rec(sim, how.fps, std::llround(how.duration_s * how.fps) + 2);
  rec.record(sim);
  AnimationResult result;
  for (long long k = 0; k < steps; ++k) {
    if (progress && k % 32 == 0 && !progress(k, steps)) {
      result.cancelled = true;
      return result;
    }
    sim.step(1);
    rec.record(sim);
  }
  result.frames = rec.frames();
  if (bvh) {
    write_bvh(rec.bvh_clip(sim, how.avatar, BvhExport{sim.units_per_m(), 1}), how.path);
  } else if (how.avatar >= 0) {
    write_gltf({rec.gltf_figure(sim, how.avatar)}, how.path, model.data_attribution);
  } else {
    write_gltf(rec.gltf_figures(sim), how.path, model.data_attribution);
  }
  return result;
}

}  // namespace synergy
