#include "synthesis/propagation.h"

#include <cmath>
#include <numbers>
#include <vector>

#include "mocap/rotation.h"
#include "mocap/signals.h"
#include "synthesis/synthesis.h"

namespace synergy {

namespace {

double wrap(double a) { return std::remainder(a, 2 * std::numbers::pi); }

// Marks `root` and the joints below it (parents precede children: one pass).
void mark_below(const Skeleton& s, int root, char* below) {
  for (size_t j = 0; j < s.joints.size(); ++j) {
    const int p = s.joints[j].parent;
    below[j] = static_cast<int>(j) == root || (p >= 0 && below[static_cast<size_t>(p)]);
  }
}

// The foot joint, the joints below it, and their End Sites, as points in their joints' frames.
std::vector<ContactPoint> foot_points(const Skeleton& s, int foot) {
  std::vector<ContactPoint> points;
  std::vector<char> below(s.joints.size(), 0);
  for (size_t j = 0; j < s.joints.size(); ++j) {
    const int p = s.joints[j].parent;
    below[j] = static_cast<int>(j) == foot || (p >= 0 && below[static_cast<size_t>(p)]);
    if (!below[j]) continue;
    points.push_back({static_cast<int>(j), Eigen::Vector3d::Zero()});
    if (const auto& site = s.joints[j].end_site; site && site->squaredNorm() > 1e-12)
      points.push_back({static_cast<int>(j), *site});
  }
  return points;
}

Eigen::Vector3d world(const Pose& pose, const ContactPoint& c) {
  return pose.positions[static_cast<size_t>(c.joint)] +
         rotate(pose.orientations[static_cast<size_t>(c.joint)], c.local);
}

// `v` turned by `a` in floor coordinates (heading order: first axis toward the second).
Eigen::Vector2d rotated(const Eigen::Vector2d& v, double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

// Heading of the foot: from its heel to its toe, on the floor.
double foot_heading(const FootContacts& fc, const Pose& pose, int side, int up) {
  const auto& pts = fc.points[static_cast<size_t>(side)];
  return heading_of(world(pose, pts[static_cast<size_t>(fc.toe[static_cast<size_t>(side)])]) - world(pose, pts[0]), up);
}

// turn * q for a rotation `turn` about the world axis `up` (turn.vec() has only its up
// component): the Hamilton product without its zero terms, which leaves every sum the same.
template <int Up>
[[gnu::always_inline]] inline Eigen::Quaterniond turned_about(double c, double s,
                                                              const Eigen::Quaterniond& q) {
  constexpr int a = (Up + 1) % 3, b = (Up + 2) % 3;
  const double* v = q.coeffs().data();  // x, y, z, w
  Eigen::Quaterniond r;
  double* o = r.coeffs().data();
  o[3] = c * v[3] - s * v[Up];
  o[Up] = c * v[Up] + s * v[3];
  o[a] = c * v[a] - s * v[b];
  o[b] = c * v[b] + s * v[a];
  return r;
}

[[gnu::always_inline]] inline Eigen::Quaterniond turned(const Eigen::Quaterniond& turn, int up,
                                                        const Eigen::Quaterniond& q) {
  const double c = turn.w(), s = turn.coeffs()[up];
  return up == 0   ? turned_about<0>(c, s, q)
         : up == 1 ? turned_about<1>(c, s, q)
                   : turned_about<2>(c, s, q);
}

constexpr double kSoftReach = 0.01;  // of the leg's length: where its reach is softened

// Moves foot `side` by `shift` (world), keeping its world orientation: two-bone IK on its leg.
// The knee's angle comes from the law of cosines for the new hip-to-ankle distance (clamped to
// what the leg can reach), then the hip swings the leg onto the target. `bend` is the knee's
// bending axis for a straight leg (its forward-bent sense). The joints below the foot follow
// it; the hip, knee and foot rotations are written to the clip. Returns how far the foot rose
// (where the leg could not reach).
double shift_foot(const Skeleton& sk, const FootContacts& fc, int side, const Eigen::Vector3d& shift,
                  const Eigen::Vector3d& bend, int up, Clip& clip, int frame, Pose& pose) {
  const size_t f = static_cast<size_t>(side);
  const int foot = fc.foot[f], knee = fc.knee[f], hip = fc.hip[f];
  const Eigen::Vector3d H = pose.positions[static_cast<size_t>(hip)];
  const Eigen::Vector3d K = pose.positions[static_cast<size_t>(knee)];
  const Eigen::Vector3d A = pose.positions[static_cast<size_t>(foot)];
  const Eigen::Vector3d u = H - K, v = A - K;
  const double l1 = u.norm(), l2 = v.norm();
  Eigen::Vector3d target = A + shift - H;
  const double reach = target.norm();
  if (reach < 1e-12 || l1 < 1e-12 || l2 < 1e-12) return 0;
  // Near full extension the knee's angle changes ever faster with the distance; there the
  // distance is softened (the foot gives a little instead of the knee snapping), relative to
  // the leg as posed so that no offset changes nothing.
  const double full = l1 + l2, soft = kSoftReach * full, start = full - soft;
  auto soften = [&](double x) { return x <= start ? x : start + soft * (1 - std::exp(-(x - start) / soft)); };
  const double d0 = (A - H).norm();
  const double d = std::clamp(d0 + soften(reach) - soften(d0), std::abs(l1 - l2) + 1e-9 * full, (1 - 1e-9) * full);
  target *= d / reach;
  // The knee's angle theta0 (between thigh and shank, seen from the knee) in its forward-
  // bending sense: beyond 180 degrees for a knee bent backward; theta, the angle the law of
  // cosines gives for d. Its axis is the leg's own where the knee is bent, turning to `bend`
  // as the leg straightens. The knee turns by theta - theta0, from cosines and sines only.
  Eigen::Vector3d n = u.cross(v) / (l1 * l2);
  const double c0 = u.dot(v) / (l1 * l2);
  double s0 = n.norm();
  if (n.dot(bend) < 0) {
    n = -n;
    s0 = -s0;
  }
  constexpr double kStraight = 0.1;  // sine of the knee's bend below which `bend` takes over
  if (const double sn = n.norm(); sn < kStraight) n += (kStraight - sn) / kStraight * bend;
  n.normalize();
  const double c = std::clamp((l1 * l1 + l2 * l2 - d * d) / (2 * l1 * l2), -1.0, 1.0), s = std::sqrt(1 - c * c);
  const double cos_turn = std::clamp(c * c0 + s * s0, -1.0, 1.0), sin_turn = s * c0 - c * s0;
  // Rotating the shank about n by a positive angle opens the knee (moves it away from the thigh).
  const double half_sin = std::copysign(std::sqrt((1 - cos_turn) / 2), sin_turn);
  const Eigen::Quaterniond knee_turn(std::sqrt((1 + cos_turn) / 2), half_sin * n.x(), half_sin * n.y(), half_sin * n.z());
  const Eigen::Vector3d ankle = K + rotate(knee_turn, v);
  const Eigen::Quaterniond swing = Eigen::Quaterniond::FromTwoVectors(ankle - H, target);
  const int parent = sk.joints[static_cast<size_t>(hip)].parent;
  const Eigen::Quaterniond foot_world = pose.orientations[static_cast<size_t>(foot)];
  Eigen::Quaterniond& thigh = pose.orientations[static_cast<size_t>(hip)];
  Eigen::Quaterniond& shank = pose.orientations[static_cast<size_t>(knee)];
  thigh = swing * thigh;
  shank = swing * knee_turn * shank;
  pose.positions[static_cast<size_t>(knee)] = H + rotate(swing, K - H);
  const Eigen::Vector3d moved = H + target - A;
  for (int j : fc.below_foot[f]) pose.positions[static_cast<size_t>(j)] += moved;
  clip.rotation(frame, hip) = (parent >= 0 ? pose.orientations[static_cast<size_t>(parent)].conjugate() * thigh : thigh).normalized();
  clip.rotation(frame, knee) = (thigh.conjugate() * shank).normalized();
  clip.rotation(frame, foot) = (shank.conjugate() * foot_world).normalized();
  return moved(up);
}

}  // namespace

Eigen::Vector3d contact_position(const FootContacts& fc, const Pose& pose, int side, int k) {
  return world(pose, fc.points[static_cast<size_t>(side)][static_cast<size_t>(k)]);
}

FootContacts foot_contacts(const Model& m) {
  FootContacts fc;
  fc.foot = {m.feet.left, m.feet.right};
  const int up = m.up_axis;
  // The pose of every sample of the neutral style's cycle (eq. 1).
  std::vector<Pose> poses;
  if (const int s = neutral_style(m); s >= 0 && m.sample_count() > 0) {
    const Eigen::MatrixXd cycle = model_cycle(m, s);
    Clip clip;
    clip.skeleton = m.skeleton;
    clip.up_axis = up;
    clip.resize(1);
    poses.resize(static_cast<size_t>(cycle.rows()));
    for (Eigen::Index k = 0; k < cycle.rows(); ++k) {
      pose_frame(m, cycle.row(k).transpose(), {0, 0}, 0, clip, 0);
      forward_kinematics(clip, 0, poses[static_cast<size_t>(k)]);
    }
  }
  for (int side = 0; side < 2; ++side) {
    const int foot = fc.foot[static_cast<size_t>(side)];
    std::vector<ContactPoint> pts = foot_points(m.skeleton, foot);
    ContactPoint heel{foot, Eigen::Vector3d::Zero()};
    const Pose* flat = nullptr;
    for (const Pose& p : poses)
      if (!flat || p.positions[static_cast<size_t>(foot)](up) < flat->positions[static_cast<size_t>(foot)](up)) flat = &p;
    if (flat) {
      const double ankle = flat->positions[static_cast<size_t>(foot)](up);
      double lowest = ankle;
      for (const auto& c : pts) lowest = std::min(lowest, world(*flat, c)(up));
      Eigen::Vector3d drop = Eigen::Vector3d::Zero();
      drop(up) = lowest - ankle;
      heel.local = flat->orientations[static_cast<size_t>(foot)].conjugate() * drop;
    }
    if (heel.local.squaredNorm() > 1e-12) pts.insert(pts.begin(), heel);
    // The toe: the point furthest from the heel on the floor, on the flat foot (or in the
    // skeleton's rest frame without styles).
    Pose rest;
    const Pose* ref = flat;
    if (!ref) {
      Clip clip;
      clip.skeleton = m.skeleton;
      clip.up_axis = up;
      clip.resize(1);
      forward_kinematics(clip, 0, rest);
      ref = &rest;
    }
    int toe = 0;
    double far = -1;
    for (size_t k = 0; k < pts.size(); ++k) {
      const double d = (ground_of(world(*ref, pts[k]), up) - ground_of(world(*ref, pts[0]), up)).norm();
      if (d > far) {
        far = d;
        toe = static_cast<int>(k);
      }
    }
    fc.points[static_cast<size_t>(side)] = std::move(pts);
    fc.toe[static_cast<size_t>(side)] = toe;
    // The leg: the foot's parent is the knee, the knee's the hip, below the pelvis.
    const auto& joints = m.skeleton.joints;
    const int knee = foot >= 0 ? joints[static_cast<size_t>(foot)].parent : -1;
    const int hip = knee >= 0 ? joints[static_cast<size_t>(knee)].parent : -1;
    if (hip >= 0 && hip != m.pelvis && knee != m.pelvis) {
      fc.knee[static_cast<size_t>(side)] = knee;
      fc.hip[static_cast<size_t>(side)] = hip;
    }
    std::vector<char> below(joints.size(), 0);
    mark_below(m.skeleton, foot, below.data());
    for (size_t j = 0; j < joints.size(); ++j)
      if (below[j]) fc.below_foot[static_cast<size_t>(side)].push_back(static_cast<int>(j));
  }
  // In hip heights: a foot locks from 4 % above the floor (3.6 cm for a 90 cm hip), lets go
  // when it rises above 2 % (1.8 cm) lifting off, and is never put more than 10 % away.
  fc.lock_height = 0.04 * m.hip_height;
  fc.release_height = 0.02 * m.hip_height;
  fc.max_offset = 0.1 * m.hip_height;
  fc.lock = fc.lock_height > 0 && fc.hip[0] >= 0 && fc.hip[1] >= 0;
  fc.figure.assign(m.skeleton.joints.size(), 0);
  mark_below(m.skeleton, m.pelvis, fc.figure.data());
  return fc;
}

void propagate_frame(const Model& m, const FootContacts& fc, const Eigen::VectorXd& x, PropagationState& s,
                     Clip& clip, int frame, Pose& pose) {
  pose_frame(m, x, s.ground, s.heading_rad, clip, frame);
  forward_kinematics(clip, frame, pose);
  propagate_posed(m, fc, s, clip, frame, pose);
}

void propagate_posed(const Model& m, const FootContacts& fc, PropagationState& s, Clip& clip,
                     int frame, Pose& pose) {
  const int up = m.up_axis, a0 = (up + 1) % 3, a1 = (up + 2) % 3;
  const int n = clip.joint_count();
  // Posed once at the current floor position and heading. The corrections below move only the
  // pelvis (its floor position, heading and height); they are applied to the pose as the rigid
  // motion they are, instead of posing and running the kinematics again (same result to
  // rounding). The joints above the pelvis are at rest (pose_frame), so its parent's frame has
  // no rotation.
  const Skeleton& sk = m.skeleton;
  // The figure: the pelvis and the joints below it (foot_contacts marks them once).
  std::vector<char> own_mask;
  const char* below = fc.figure.data();
  if (fc.figure.size() != static_cast<size_t>(n)) {
    own_mask.resize(static_cast<size_t>(n));
    mark_below(sk, m.pelvis, own_mask.data());
    below = own_mask.data();
  }
  const int held = s.side;  // the foot held by this frame's correction
  const Eigen::Vector2d ground_before = s.ground;
  if (s.side >= 0) {
    // Hold the contact of the frame before: turn about the vertical through that point so the
    // stance foot keeps its heading, and move the point back to its anchor; applied to the
    // pelvis's floor position and heading.
    const double hold = wrap(s.anchor_yaw - foot_heading(fc, pose, s.side, up));
    const Eigen::Vector3d held_at = contact_position(fc, pose, s.side, s.point);
    const Eigen::Vector2d point = ground_of(held_at, up);
    if (s.pivot_rad != 0) {
      // A pivot turns the figure about the ball of the foot (its toe point) while that is on the
      // floor, as a walker pivots, else about the held point (a heel strike): the held point's
      // anchor moves by the pivot about that centre, and the foot's heading turns with it.
      const int toe = fc.toe[static_cast<size_t>(s.side)];
      const Eigen::Vector3d toe_at = contact_position(fc, pose, s.side, toe);
      if (toe != s.point && toe_at(up) - held_at(up) < fc.release_height) {
        const Eigen::Vector2d d = ground_of(toe_at, up) - point;  // centre from the held point
        s.anchor += rotated(d, hold) - rotated(d, hold + s.pivot_rad);
      }
      s.anchor_yaw += s.pivot_rad;
    }
    const double dyaw = hold + s.pivot_rad;
    const Eigen::Vector2d pelvis = s.ground;
    s.ground = s.anchor + rotated(pelvis - point, dyaw);
    const double c = std::cos(dyaw), sn = std::sin(dyaw);  // the same rotation, for the pose below
    s.heading_rad += dyaw;
    // The pelvis's local transform as pose_frame writes it for the new ground and heading...
    Eigen::Quaterniond& qp = clip.rotation(frame, m.pelvis);
    Eigen::Vector3d& tp = clip.translation(frame, m.pelvis);
    const Eigen::Quaterniond turn = rotation_about(up, dyaw);
    const Eigen::Vector3d pelvis_world = pose.positions[static_cast<size_t>(m.pelvis)];
    Eigen::Vector3d moved = pelvis_world;
    moved(a0) += s.ground.x() - tp(a0);
    moved(a1) += s.ground.y() - tp(a1);
    qp = turned(turn, up, qp);
    tp(a0) = s.ground.x();
    tp(a1) = s.ground.y();
    // ...and the same motion of the world pose: about the vertical through the pelvis, then
    // to its new floor position.
    for (int j = 0; j < n; ++j) {
      if (!below[j]) continue;
      Eigen::Vector3d& p = pose.positions[static_cast<size_t>(j)];
      const double d0 = p(a0) - pelvis_world(a0), d1 = p(a1) - pelvis_world(a1);
      p(a0) = moved(a0) + c * d0 - sn * d1;
      p(a1) = moved(a1) + sn * d0 + c * d1;
      pose.orientations[static_cast<size_t>(j)] =
          turned(turn, up, pose.orientations[static_cast<size_t>(j)]);
    }
  }
  // The new contact: the lowest point of the feet that are not swinging forward. The contact
  // points' world positions, once for both uses below.
  const size_t n0 = fc.points[0].size(), n_points = n0 + fc.points[1].size();
  constexpr size_t kStackPoints = 64;
  std::array<Eigen::Vector3d, kStackPoints> stack_points;
  std::vector<Eigen::Vector3d> heap_points;
  Eigen::Vector3d* at = stack_points.data();
  if (n_points > kStackPoints) {
    heap_points.resize(n_points);
    at = heap_points.data();
  }
  for (size_t k = 0; k < n_points; ++k)
    at[k] = world(pose, k < n0 ? fc.points[0][k] : fc.points[1][k - n0]);
  auto point_at = [&](int f, size_t k) -> const Eigen::Vector3d& { return at[f == 0 ? k : n0 + k]; };
  std::array<double, 2> forward{};
  std::array<bool, 2> planted{};
  const Eigen::Vector2d ahead(std::cos(s.heading_rad), std::sin(s.heading_rad));
  // The direction of travel: `ahead` turned by the gait's travel (exactly `ahead` for (1, 0)).
  const Eigen::Vector2d along(ahead.x() * s.travel.x() - ahead.y() * s.travel.y(),
                              ahead.y() * s.travel.x() + ahead.x() * s.travel.y());
  for (int f = 0; f < 2; ++f) {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (size_t k = 0; k < fc.points[static_cast<size_t>(f)].size(); ++k) centre += point_at(f, k);
    centre /= std::max<double>(1, static_cast<double>(fc.points[static_cast<size_t>(f)].size()));
    forward[static_cast<size_t>(f)] = (ground_of(centre, up) - s.ground).dot(along);
    // Not moving forward (NaN on the first frame compares false: every foot may stand).
    planted[static_cast<size_t>(f)] = !(forward[static_cast<size_t>(f)] > s.forward[static_cast<size_t>(f)]);
  }
  s.forward = forward;
  const bool any_planted = planted[0] || planted[1];
  int side = 0, point = 0;
  double low_foot = 1e300, low_candidate = 1e300;
  std::array<double, 2> low_of{1e300, 1e300};  // each foot's lowest point
  std::array<int, 2> lowest{0, 0};
  for (int f = 0; f < 2; ++f)
    for (size_t k = 0; k < fc.points[static_cast<size_t>(f)].size(); ++k) {
      const double h = point_at(f, k)(up);
      low_foot = std::min(low_foot, h);
      if (h < low_of[static_cast<size_t>(f)]) {
        low_of[static_cast<size_t>(f)] = h;
        lowest[static_cast<size_t>(f)] = static_cast<int>(k);
      }
      if ((planted[static_cast<size_t>(f)] || !any_planted) && h < low_candidate) {
        low_candidate = h;
        side = f;
        point = static_cast<int>(k);
      }
    }
  if (side != s.side) {
    s.side = side;
    s.stance = fc.foot[static_cast<size_t>(side)];
    s.anchor_yaw = foot_heading(fc, pose, side, up);
    s.point = -1;
  }
  if (point != s.point) {
    s.point = point;
    s.anchor = ground_of(point_at(side, static_cast<size_t>(point)), up);
  }
  // Foot locking: each foot's offset cancels the share w of its lowest point's motion since
  // the frame before (the same point followed) and fades by the share 1 - w. w moves toward
  // 1 while the foot is locked and toward 0 while it is not, at a limited rate.
  if (fc.lock) {
    const double pelvis_step = (s.ground - ground_before).norm();
    const double dt = clip.frame_time_s;
    const double fade = dt > 0 && fc.fade_s > 0 ? std::min(1.0, dt / fc.fade_s) : 1;
    const double ramp = dt > 0 && fc.ramp_s > 0 ? dt / fc.ramp_s : 1;
    for (int f = 0; f < 2; ++f) {
      const size_t i = static_cast<size_t>(f);
      Eigen::Vector2d step = Eigen::Vector2d::Zero();
      if (s.track_point[i] >= 0) step = ground_of(point_at(f, static_cast<size_t>(s.track_point[i])), up) - s.track_at[i];
      const double lift = low_of[i] - low_foot;
      bool& locked = s.locked[i];
      if (f == held)
        locked = true;
      else if (locked)  // until it swings, rises, or is lifting off
        locked = planted[i] && lift <= fc.lock_height && !(lift > fc.release_height && lift > s.last_lift[i]);
      else  // touching down
        locked = planted[i] && lift <= fc.lock_height && step.norm() <= fc.lock_fast * pelvis_step;
      double& w = s.lock_weight[i];
      w = locked ? std::min(1.0, w + ramp) : std::max(0.0, w - ramp);
      Eigen::Vector2d o = s.foot_offset[i] * (1 - (1 - w) * fade) - w * step;
      if (const double len = o.norm(); len > fc.max_offset) o *= fc.max_offset / len;
      s.foot_offset[i] = o;
      s.last_lift[i] = lift;
      s.track_point[i] = lowest[i];
      s.track_at[i] = ground_of(point_at(f, static_cast<size_t>(lowest[i])), up);
    }
  }
  double low = low_foot;
  if (fc.lock) {
    // The legs' IK, before the height is set (a leg that cannot reach lifts its foot). A
    // straight knee bends forward: about heading x up.
    Eigen::Vector3d forward3 = Eigen::Vector3d::Zero(), up3 = Eigen::Vector3d::Zero();
    forward3(a0) = ahead.x();
    forward3(a1) = ahead.y();
    up3(up) = 1;
    const Eigen::Vector3d bend = forward3.cross(up3);
    const double tiny = 1e-9 * m.hip_height;
    for (int f = 0; f < 2; ++f) {
      const Eigen::Vector2d& o = s.foot_offset[static_cast<size_t>(f)];
      if (o.squaredNorm() <= tiny * tiny) continue;
      Eigen::Vector3d shift = Eigen::Vector3d::Zero();
      shift(a0) = o.x();
      shift(a1) = o.y();
      low_of[static_cast<size_t>(f)] += shift_foot(sk, fc, f, shift, bend, up, clip, frame, pose);
    }
    low = std::min(low_of[0], low_of[1]);
  }
  // Lowest point (joints, End Sites and heels) on the floor (height 0). Only the figure, the
  // pelvis and below, counts: joints above it stay at rest where the skeleton puts them (a
  // BVH ROOT at the origin above the hips would otherwise hold a figure up in the air).
  for (int j = 0; j < n; ++j) {
    if (!below[j]) continue;
    low = std::min(low, pose.positions[static_cast<size_t>(j)](up));
    if (const auto& site = sk.joints[static_cast<size_t>(j)].end_site)
      low = std::min(low, (pose.positions[static_cast<size_t>(j)] +
                           rotate(pose.orientations[static_cast<size_t>(j)], *site))(up));
  }
  clip.translation(frame, m.pelvis)(up) -= low;
  for (int j = 0; j < n; ++j)
    if (below[j]) pose.positions[static_cast<size_t>(j)](up) -= low;
}

namespace {

// Heading change per cycle of a cycle of joint signals walked for `cycles` after one to settle.
double walk_turn_rad(const Model& m, const FootContacts& fc, const Eigen::MatrixXd& cycle, int cycles) {
  Clip clip;
  clip.skeleton = m.skeleton;
  clip.up_axis = m.up_axis;
  clip.resize(1);
  PropagationState ps;
  Pose pose;
  Eigen::VectorXd x(cycle.cols());
  double start = 0;
  for (int c = 0; c <= cycles; ++c)
    for (Eigen::Index k = 0; k < cycle.rows(); ++k) {
      if (c == 1 && k == 0) start = ps.heading_rad;
      x = cycle.row(k).transpose();
      propagate_frame(m, fc, x, ps, clip, 0, pose);
    }
  return (ps.heading_rad - start) / cycles;
}

}  // namespace

double cycle_turn_rad(const Model& m, const FootContacts& fc, const Eigen::MatrixXd& cycle, int cycles) {
  return walk_turn_rad(m, fc, cycle, cycles);
}

double straight_beta(const Model& m, const FootContacts& fc, const Eigen::MatrixXd& e, const Eigen::MatrixXd& l,
                     const Eigen::MatrixXd& r) {
  // The balanced mix's cycle is linear in beta: C(beta) = C0 + beta C1 (eq. 14).
  const Eigen::MatrixXd c0 = 0.75 * e + 0.125 * (l + r), c1 = 0.125 * (l - r);
  auto turn = [&](double beta) { return walk_turn_rad(m, fc, c0 + beta * c1, 2); };
  double lo = -1, hi = 1, t_lo = turn(lo), t_hi = turn(hi);
  if (t_lo >= 0) return -1;
  if (t_hi <= 0) return 1;
  // Regula falsi (Illinois): the turn is nearly linear in beta, so a few steps suffice.
  double beta = 0;
  int side = 0;
  constexpr double kTolerance = 0.05 * std::numbers::pi / 180;  // 0.05 deg per cycle
  for (int it = 0; it < 8; ++it) {
    beta = (lo * t_hi - hi * t_lo) / (t_hi - t_lo);
    const double t = turn(beta);
    if (std::abs(t) < kTolerance) break;
    if (t < 0) {
      lo = beta;
      t_lo = t;
      if (side == -1) t_hi /= 2;
      side = -1;
    } else {
      hi = beta;
      t_hi = t;
      if (side == 1) t_lo /= 2;
      side = 1;
    }
  }
  return beta;
}

}  // namespace synergy
