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

namespace {

// The mannequin's proportions are those of a 0.9 m hip height; `k` scales them to the model's.
constexpr double kMannequinHipM = 0.9;

struct BodyBuilder {
  const std::vector<Eigen::Vector3f>& rest;  // displayed joints in a standing pose, metres, Y up
  std::vector<std::vector<int>> children;
  float k;
  MannequinBody body;

  float length(int a, int b) const { return (rest[static_cast<size_t>(b)] - rest[static_cast<size_t>(a)]).norm(); }
  void add(int a, int b, float ra, float rb) { body.limbs.push_back({a, b, ra, rb, 0, 0}); }
  // Highest point of the subtree at j.
  float top(int j) const {
    float y = rest[static_cast<size_t>(j)].y();
    for (int c : children[static_cast<size_t>(j)]) y = std::max(y, top(c));
    return y;
  }
  bool holds(int j, int joint) const {
    if (j == joint) return true;
    for (int c : children[static_cast<size_t>(j)])
      if (holds(c, joint)) return true;
    return false;
  }
  // Every bone below parent->j, each sized by `size(parent, j, depth)` (depth 0 for the bone into j).
  template <class Size>
  void chain(int parent, int j, int depth, const Size& size) {
    size(parent, j, depth);
    for (int c : children[static_cast<size_t>(j)]) chain(j, c, depth + 1, size);
  }
  // `pelvis_limb`: a limb across the hips will hold the hip joints' offsets.
  void leg(int pelvis, int hip, bool pelvis_limb) {
    int long_bones = 0;
    chain(pelvis, hip, 0, [&](int a, int b, int) {
      const float l = length(a, b);
      if (l < 0.15f * k) {  // the hip joint's offset (inside the pelvis's limb), the foot and toes
        if (long_bones > 0) add(a, b, 0.042f * k, 0.036f * k);
        else if (!pelvis_limb) add(a, b, 0.09f * k, 0.09f * k);
        return;
      }
      const float ratio = long_bones++ == 0 ? 0.19f : 0.13f;  // thigh, then shin
      const float ra = ratio * l;
      add(a, b, ra, (long_bones == 1 ? 0.72f : 0.75f) * ra);
    });
  }
  void arm(int chest, int shoulder) {
    int long_bones = 0;
    chain(chest, shoulder, 0, [&](int a, int b, int depth) {
      const float l = length(a, b);
      if (depth == 0) add(a, b, 0.06f * k, 0.05f * k);  // across the shoulder
      else if (l < 0.12f * k) add(a, b, 0.05f * k, 0.05f * k);
      else {
        const float ra = std::clamp((long_bones++ == 0 ? 0.2f : 0.16f) * l, 0.025f * k, 0.06f * k);
        add(a, b, ra, 0.78f * ra);
      }
      // A hand past a long bone's leaf (the wrist); short leaf bones (fingers) are their own.
      if (children[static_cast<size_t>(b)].empty() && l >= 0.12f * k) body.limbs.push_back({a, b, 0.04f * k, 0.033f * k, 0.025f * k, 0.085f * k});
    });
  }
  void neck(int chest, int first) {
    chain(chest, first, 0, [&](int a, int b, int depth) {
      if (depth == 0) add(a, b, 0.125f * k, 0.06f * k);  // the upper chest narrowing to the neck
      else add(a, b, 0.05f * k, 0.05f * k);
      if (children[static_cast<size_t>(b)].empty())  // the head, above the neck's last joint
        body.limbs.push_back({a, b, 0.095f * k, 0.095f * k, 0.05f * k, 0.1f * k});
    });
  }
};

}  // namespace

MannequinBody mannequin_body(const Model& model, const DisplaySkeleton& skeleton, double units_per_m,
                             const Pose& standing) {
  const size_t n = skeleton.joints.size();
  std::vector<Eigen::Vector3f> rest(n, Eigen::Vector3f::Zero());
  for (size_t j = 0; j < n; ++j) {
    const size_t m = static_cast<size_t>(skeleton.joints[j]);
    if (m < standing.positions.size())
      rest[j] = (to_display(standing.positions[m], model.up_axis) / units_per_m).cast<float>();
  }
  const double hip_m = model.hip_height / units_per_m;
  BodyBuilder b{rest, std::vector<std::vector<int>>(n), static_cast<float>(hip_m > 0 ? hip_m / kMannequinHipM : 1), {}};
  b.body.height_m = hip_m > 0 ? 1.9 * hip_m : 1.7;
  for (size_t j = 1; j < n; ++j) b.children[static_cast<size_t>(skeleton.parents[j])].push_back(static_cast<int>(j));
  if (n == 0) return b.body;

  // Display index of a model joint (-1 if not displayed).
  auto shown = [&](int joint) {
    for (size_t j = 0; j < n; ++j)
      if (skeleton.joints[j] == joint) return static_cast<int>(j);
    return -1;
  };
  const int feet[2] = {shown(model.feet.left), shown(model.feet.right)};
  std::vector<int> legs;
  int spine = -1;
  for (int c : b.children[0]) {
    if ((feet[0] >= 0 && b.holds(c, feet[0])) || (feet[1] >= 0 && b.holds(c, feet[1]))) legs.push_back(c);
    else if (spine < 0 || b.top(c) > b.top(spine)) spine = c;
  }
  // The trunk: from the pelvis up its single-child chain to the joint the arms and neck leave.
  int chest = -1;
  if (spine >= 0 && b.top(spine) > rest[0].y() + 0.15f * b.k) {
    int a = 0, j = spine;
    while (true) {
      b.add(a, j, 0.115f * b.k, 0.125f * b.k);
      if (b.children[static_cast<size_t>(j)].size() != 1) break;
      a = j;
      j = b.children[static_cast<size_t>(j)][0];
    }
    if (b.children[static_cast<size_t>(j)].size() >= 2) chest = j;
  }
  if (chest < 0 || legs.empty()) {  // not a humanoid this can read: a capsule per bone
    b.body.limbs.clear();
    for (size_t j = 1; j < n; ++j) {
      const float r = std::clamp(0.15f * b.length(skeleton.parents[j], static_cast<int>(j)), 0.02f * b.k, 0.1f * b.k);
      b.add(skeleton.parents[j], static_cast<int>(j), r, r);
    }
    return b.body;
  }
  int head = -1;  // the branch reaching highest: the neck and head
  for (int c : b.children[static_cast<size_t>(chest)])
    if (head < 0 || b.top(c) > b.top(head)) head = c;
  b.neck(chest, head);
  for (int c : b.children[static_cast<size_t>(chest)])
    if (c != head) b.arm(chest, c);
  for (int hip : legs) b.leg(0, hip, legs.size() >= 2);
  if (legs.size() >= 2) b.add(legs[0], legs[1], 0.1f * b.k, 0.1f * b.k);  // the pelvis across the hips
  return b.body;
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
