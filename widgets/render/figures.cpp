#include "render/figures.h"

#include <algorithm>
#include <cmath>
#include <functional>

namespace synergy {

DisplaySkeleton display_skeleton(const Model& model) {
  const auto& joints = model.skeleton.joints;
  const int pelvis = model.pelvis >= 0 ? model.pelvis : 0;
  std::vector<int> index(joints.size(), -1);
  DisplaySkeleton out;
  for (size_t j = 0; j < joints.size(); ++j) {
    const int parent = joints[j].parent;
    const bool in_tree = static_cast<int>(j) == pelvis || (parent >= 0 && index[static_cast<size_t>(parent)] >= 0);
    if (!in_tree) continue;
    index[j] = static_cast<int>(out.joints.size());
    out.joints.push_back(static_cast<int>(j));
    out.parents.push_back(static_cast<int>(j) == pelvis ? -1 : index[static_cast<size_t>(parent)]);
  }
  return out;
}

Rgb style_colour(const std::string& name) {
  struct Entry { const char* name; Rgb rgb; };
  static const Entry kTable[] = {
      {"happy", {250, 170, 20}},  {"sad", {40, 90, 200}},      {"angry", {210, 30, 30}},
      {"neutral", {40, 150, 150}}, {"normal", {40, 150, 150}}, {"proud", {150, 60, 170}},
      {"tired", {90, 130, 110}},  {"old", {140, 110, 80}},      {"not-confident", {80, 160, 200}},
      {"active", {230, 100, 30}}, {"childish", {240, 120, 170}}, {"feminine", {220, 80, 140}},
      {"masculinity", {60, 60, 140}}, {"musical", {40, 170, 120}}, {"giant", {110, 80, 40}},
      {"chimpira", {170, 40, 80}}, {"turn-left", {100, 100, 100}}, {"turn-right", {100, 100, 100}}};
  for (const Entry& e : kTable)
    if (name == e.name) return e.rgb;
  const std::size_t h = std::hash<std::string>{}(name);
  return {static_cast<std::uint8_t>(60 + h % 160), static_cast<std::uint8_t>(60 + (h / 160) % 160),
          static_cast<std::uint8_t>(60 + (h / 25600) % 160)};
}

Rgb avatar_colour(const Simulation& sim, int avatar) {
  const Rgb a = style_colour(sim.style_from(avatar)), b = style_colour(sim.style_to(avatar));
  const double mu = std::clamp(sim.emotion(avatar), 0.0, 1.0);
  Rgb out;
  for (size_t k = 0; k < 3; ++k) out[k] = static_cast<std::uint8_t>(std::lround((1 - mu) * a[k] + mu * b[k]));
  return out;
}

Eigen::Vector3d to_display(const Eigen::Vector3d& p, int up) {
  if (up == 2) return {p.x(), p.z(), -p.y()};
  if (up == 0) return {p.y(), p.x(), -p.z()};
  return p;
}

Eigen::Vector2d floor_to_scene(const Eigen::Vector2d& floor, int up) {
  Eigen::Vector3d p(0, 0, 0);
  p((up + 1) % 3) = floor.x();
  p((up + 2) % 3) = floor.y();
  const Eigen::Vector3d d = to_display(p, up);
  return {d.x(), d.z()};
}

void fill_figures(const Simulation& sim, const Model& model, const DisplaySkeleton& skeleton,
                  double units_per_m, std::vector<Eigen::Vector3f>& positions, std::vector<Rgb>& colours) {
  const size_t n = static_cast<size_t>(sim.size()), joints = skeleton.joints.size();
  positions.resize(n * joints);
  colours.resize(n);
  const float s = static_cast<float>(1.0 / units_per_m);
  const int up = model.up_axis;
  for (size_t a = 0; a < n; ++a) {
    const Pose& pose = sim.pose(static_cast<int>(a));
    for (size_t j = 0; j < joints; ++j) {
      const Eigen::Vector3d& p = pose.positions[static_cast<size_t>(skeleton.joints[j])];
      Eigen::Vector3f q = to_display(p, up).cast<float>() * s;
      // Never hand the renderer a non-finite point (the runtime recovers; the drawing must not break).
      if (!q.allFinite()) q.setZero();
      positions[a * joints + j] = q;
    }
    colours[a] = avatar_colour(sim, static_cast<int>(a));
  }
}

void setup_scene(CrowdScene& scene, const Simulation& sim, const DisplaySkeleton& skeleton) {
  scene.setSkeleton(skeleton.parents, sim.size());
  const int up = sim.model().up_axis;
  std::vector<Eigen::Vector2d> goals;
  Eigen::Vector2d lo(-3, -3), hi(3, 3);
  auto grow = [&](const Eigen::Vector2d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (int a = 0; a < sim.size(); ++a) {
    grow(floor_to_scene(sim.root_m(a), up));
    for (const Eigen::Vector2d& g : sim.goals(a)) {
      goals.push_back(floor_to_scene(g, up));
      grow(goals.back());
    }
  }
  std::vector<SceneCircle> circles;
  for (const Obstacle& o : sim.obstacles()) {
    circles.push_back({floor_to_scene(o.center_m, up), o.radius_m});
    grow(circles.back().centre);
  }
  scene.setGoals(goals);
  scene.setObstacles(circles);
  const Eigen::Vector2d centre = 0.5 * (lo + hi);
  const double half = std::ceil(0.5 * (hi - lo).maxCoeff() + 3);
  scene.setFloor(centre, half, std::max(1.0, std::round(half / 40)));
  // The camera looks at where the crowd starts.
  Eigen::Vector2d mean(0, 0);
  for (int a = 0; a < sim.size(); ++a) mean += floor_to_scene(sim.root_m(a), up);
  if (sim.size() > 0) mean /= sim.size();
  double radius = 3;
  for (int a = 0; a < sim.size(); ++a) radius = std::max(radius, (floor_to_scene(sim.root_m(a), up) - mean).norm() + 1.5);
  scene.setHome(mean, radius);
  scene.resetCamera();
}

}  // namespace synergy
