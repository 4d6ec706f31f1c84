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

// Marks the pelvis and the joints below it (parents precede children: one pass).
void mark_below(const Skeleton& s, int pelvis, char* below) {
  for (size_t j = 0; j < s.joints.size(); ++j) {
    const int p = s.joints[j].parent;
    below[j] = static_cast<int>(j) == pelvis || (p >= 0 && below[static_cast<size_t>(p)]);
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
  return pose.positions[static_cast<size_t>(c.joint)] + pose.orientations[static_cast<size_t>(c.joint)] * c.local;
}

// Heading of the foot: from its heel to its toe, on the floor.
double foot_heading(const FootContacts& fc, const Pose& pose, int side, int up) {
  const auto& pts = fc.points[static_cast<size_t>(side)];
  return heading_of(world(pose, pts[static_cast<size_t>(fc.toe[static_cast<size_t>(side)])]) - world(pose, pts[0]), up);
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
  }
  return fc;
}

void propagate_frame(const Model& m, const FootContacts& fc, const Eigen::VectorXd& x, PropagationState& s,
                     Clip& clip, int frame, Pose& pose) {
  const int up = m.up_axis, a0 = (up + 1) % 3, a1 = (up + 2) % 3;
  const int n = clip.joint_count();
  // Pose once at the current floor position and heading. The corrections below move only the
  // pelvis (its floor position, heading and height); they are applied to the pose as the rigid
  // motion they are, instead of posing and running the kinematics again (same result to
  // rounding). The joints above the pelvis are at rest (pose_frame), so its parent's frame has
  // no rotation.
  pose_frame(m, x, s.ground, s.heading_rad, clip, frame);
  forward_kinematics(clip, frame, pose);
  const Skeleton& sk = m.skeleton;
  constexpr int kStack = 256;
  char stack_mask[kStack];
  std::vector<char> heap_mask;
  char* below = stack_mask;
  if (n > kStack) {
    heap_mask.resize(static_cast<size_t>(n));
    below = heap_mask.data();
  }
  mark_below(sk, m.pelvis, below);
  if (s.side >= 0) {
    // Hold the contact of the frame before: turn about the vertical through that point so the
    // stance foot keeps its heading, and move the point back to its anchor; applied to the
    // pelvis's floor position and heading.
    const double dyaw = wrap(s.anchor_yaw - foot_heading(fc, pose, s.side, up));
    const Eigen::Vector2d point = ground_of(contact_position(fc, pose, s.side, s.point), up);
    const Eigen::Vector2d pelvis = s.ground;
    // Rotation by dyaw in floor coordinates (heading order: first axis toward the second).
    const double c = std::cos(dyaw), sn = std::sin(dyaw);
    auto rot = [&](const Eigen::Vector2d& v) { return Eigen::Vector2d(c * v.x() - sn * v.y(), sn * v.x() + c * v.y()); };
    s.ground = s.anchor + rot(pelvis - point);
    s.heading_rad += dyaw;
    // The pelvis's local transform as pose_frame writes it for the new ground and heading...
    Eigen::Quaterniond& qp = clip.rotation(frame, m.pelvis);
    Eigen::Vector3d& tp = clip.translation(frame, m.pelvis);
    const Eigen::Quaterniond turn = rotation_about(up, dyaw);
    const Eigen::Vector3d pelvis_world = pose.positions[static_cast<size_t>(m.pelvis)];
    Eigen::Vector3d moved = pelvis_world;
    moved(a0) += s.ground.x() - tp(a0);
    moved(a1) += s.ground.y() - tp(a1);
    qp = turn * qp;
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
      pose.orientations[static_cast<size_t>(j)] = turn * pose.orientations[static_cast<size_t>(j)];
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
    at[k] = k < n0 ? contact_position(fc, pose, 0, static_cast<int>(k)) : contact_position(fc, pose, 1, static_cast<int>(k - n0));
  auto point_at = [&](int f, size_t k) -> const Eigen::Vector3d& { return at[f == 0 ? k : n0 + k]; };
  std::array<double, 2> forward{};
  std::array<bool, 2> planted{};
  const Eigen::Vector2d ahead(std::cos(s.heading_rad), std::sin(s.heading_rad));
  for (int f = 0; f < 2; ++f) {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (size_t k = 0; k < fc.points[static_cast<size_t>(f)].size(); ++k) centre += point_at(f, k);
    centre /= std::max<double>(1, static_cast<double>(fc.points[static_cast<size_t>(f)].size()));
    forward[static_cast<size_t>(f)] = (ground_of(centre, up) - s.ground).dot(ahead);
    // Not moving forward (NaN on the first frame compares false: every foot may stand).
    planted[static_cast<size_t>(f)] = !(forward[static_cast<size_t>(f)] > s.forward[static_cast<size_t>(f)]);
  }
  s.forward = forward;
  const bool any_planted = planted[0] || planted[1];
  int side = 0, point = 0;
  double low_foot = 1e300, low_candidate = 1e300;
  for (int f = 0; f < 2; ++f)
    for (size_t k = 0; k < fc.points[static_cast<size_t>(f)].size(); ++k) {
      const double h = point_at(f, k)(up);
      low_foot = std::min(low_foot, h);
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
  // Lowest point (joints, End Sites and heels) on the floor (height 0).
  double low = low_foot;
  for (int j = 0; j < n; ++j) {
    low = std::min(low, pose.positions[static_cast<size_t>(j)](up));
    if (const auto& site = sk.joints[static_cast<size_t>(j)].end_site)
      low = std::min(low, (pose.positions[static_cast<size_t>(j)] + pose.orientations[static_cast<size_t>(j)] * (*site))(up));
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
