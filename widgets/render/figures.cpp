#include "render/figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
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

Rgb avatar_colour(const Simulation& sim, int avatar) {
  return mix_colour(style_colour(sim.style_from(avatar)), style_colour(sim.style_to(avatar)), sim.emotion(avatar));
}

std::string video_caption(const Simulation& sim, int avatar) {
  char line[256];
  std::snprintf(line, sizeof line, "%s   t = %.1f s", sim.scenario().name.c_str(), sim.time_s());
  std::string out = line;
  if (avatar >= 0 && avatar < sim.size()) {
    std::snprintf(line, sizeof line, "   avatar %d: %s to %s, mu %.2f", avatar, sim.style_from(avatar).c_str(),
                  sim.style_to(avatar).c_str(), sim.emotion(avatar));
    out += line;
  }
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

MannequinBody mannequin_body(const Model& model, const DisplaySkeleton& skeleton, double units_per_m,
                             const Pose& standing) {
  const size_t n = skeleton.joints.size();
  std::vector<Eigen::Vector3f> rest(n, Eigen::Vector3f::Zero());
  for (size_t j = 0; j < n; ++j) {
    const size_t m = static_cast<size_t>(skeleton.joints[j]);
    if (m < standing.positions.size())
      rest[j] = (to_display(standing.positions[m], model.up_axis) / units_per_m).cast<float>();
  }
  // Display index of a model joint (-1 if not displayed).
  auto shown = [&](int joint) {
    for (size_t j = 0; j < n; ++j)
      if (skeleton.joints[j] == joint) return static_cast<int>(j);
    return -1;
  };
  return mannequin_limbs(rest, skeleton.parents, shown(model.feet.left), shown(model.feet.right),
                         model.hip_height / units_per_m);
}

void fill_contacts(const Simulation& sim, const DisplaySkeleton& skeleton, std::vector<int>& stance,
                   std::vector<float>& scales) {
  const size_t n = static_cast<size_t>(sim.size());
  stance.assign(n, -1);
  scales.assign(n, 1.0f);
  const auto& propagation = sim.state().propagation;
  for (size_t a = 0; a < n; ++a) {
    scales[a] = static_cast<float>(sim.scale(static_cast<int>(a)));
    if (!(scales[a] > 0) || !std::isfinite(scales[a])) scales[a] = 1;
    if (a >= propagation.size() || propagation[a].stance < 0) continue;
    for (size_t j = 0; j < skeleton.joints.size(); ++j)
      if (skeleton.joints[j] == propagation[a].stance) stance[a] = static_cast<int>(j);
  }
}

void setup_scene(CrowdScene& scene, const Simulation& sim, const DisplaySkeleton& skeleton, double units_per_m) {
  scene.setSkeleton(skeleton.parents, sim.size());
  if (sim.size() > 0) {
    const MannequinBody body = mannequin_body(sim.model(), skeleton, units_per_m, sim.pose(0));
    scene.setBody(body.limbs, body.height_m);
  }
  const int up = sim.model().up_axis;
  std::vector<Eigen::Vector2d> goals;
  Eigen::Vector2d lo(-3, -3), hi(3, 3);
  auto grow = [&](const Eigen::Vector2d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (int a = 0; a < sim.size(); ++a) {
    grow(floor_to_scene(sim.root_m(a), up));
    // A looping lap (the showcase's) is a route, not goals to mark: only the floor covers it.
    const bool lap = sim.state().goals.loop[static_cast<size_t>(a)] != 0;
    for (const Eigen::Vector2d& g : sim.goals(a)) {
      const Eigen::Vector2d p = floor_to_scene(g, up);
      grow(p);
      if (!lap) goals.push_back(p);
    }
  }
  std::vector<SceneCircle> circles;
  for (const Obstacle& o : sim.obstacles()) {
    circles.push_back({floor_to_scene(o.center_m, up), o.radius_m});
    grow(circles.back().centre);
  }
  std::vector<SceneSegment> walls;
  for (const Wall& w : sim.scenario().walls) {
    walls.push_back({floor_to_scene(w.from_m, up), floor_to_scene(w.to_m, up)});
    grow(walls.back().from);
    grow(walls.back().to);
  }
  scene.setGoals(goals);
  scene.setObstacles(circles);
  scene.setWalls(walls);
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
