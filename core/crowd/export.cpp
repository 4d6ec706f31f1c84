#include "crowd/export.h"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "mocap/bvh.h"
#include "util/file_io.h"

namespace synergy {

CrowdRecorder::CrowdRecorder(const Simulation& sim, int every, long long frames, long long max_bytes)
    : every_(std::max(1, every)), joints_(sim.frames().joint_count()) {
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

void CrowdRecorder::record(const Simulation& sim) {
  if (calls_++ % every_ != 0) return;
  const Clip& f = sim.frames();
  const int pelvis = sim.model().pelvis;
  char line[160];
  for (int a = 0; a < sim.size(); ++a) {
    for (int j = 0; j < joints_; ++j) rotations_.push_back(f.rotation(a, j));
    roots_.push_back(f.translation(a, pelvis));
    const Eigen::Vector2d p = sim.root_m(a);
    std::snprintf(line, sizeof line, "%.4f,%d,%.4f,%.4f,%.5f,%.4f,%.4f\n", sim.time_s(), a, p.x(), p.y(),
                  sim.heading_rad(a), sim.emotion(a), sim.turn(a));
    csv_ += line;
  }
  ++frames_;
}

Clip CrowdRecorder::clip(const Simulation& sim, int a) const {
  Clip c;
  c.source = "avatar_" + std::to_string(a) + ".bvh";
  c.skeleton = sim.frames().skeleton;
  c.up_axis = sim.frames().up_axis;
  c.frame_time_s = sim.dt_s() * every_;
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

void CrowdRecorder::write(const Simulation& sim, const std::string& dir) const {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir + ": cannot create the directory (" + ec.message() + ")");
  for (int a = 0; a < sim.size(); ++a)
    write_bvh(clip(sim, a), (std::filesystem::path(dir) / ("avatar_" + std::to_string(a) + ".bvh")).string());
  write_file_atomic((std::filesystem::path(dir) / "paths.csv").string(), csv_);
}

}  // namespace synergy
