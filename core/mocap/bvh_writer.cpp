// BVH writer: hierarchy with each joint's channels, then one row per frame.
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "mocap/bvh.h"
#include "mocap/feet.h"
#include "mocap/kinematics.h"
#include "mocap/rotation.h"
#include "util/file_io.h"

namespace synergy {

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

void append_number(std::string& out, double v) {
  if (v == 0) v = 0;  // no "-0"
  char buf[32];
  auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 9);
  out.append(buf, ec == std::errc() ? p : buf);
}

void append_vector(std::string& out, const Eigen::Vector3d& v) {
  for (int i = 0; i < 3; ++i) {
    out += ' ';
    append_number(out, v(i));
  }
}

void write_joint(std::string& out, const Skeleton& sk, int j, int depth) {
  const Joint& joint = sk.joints[static_cast<size_t>(j)];
  const std::string indent(static_cast<size_t>(depth) * 2, ' ');
  out += indent + (joint.parent < 0 ? "ROOT " : "JOINT ") + joint.name + "\n";
  out += indent + "{\n";
  out += indent + "  OFFSET";
  append_vector(out, joint.offset);
  out += "\n";
  if (!joint.channels.empty()) {
    out += indent + "  CHANNELS " + std::to_string(joint.channels.size());
    for (Channel c : joint.channels) out += std::string(" ") + channel_name(c);
    out += "\n";
  }
  for (int child : sk.children(j)) write_joint(out, sk, child, depth + 1);
  if (joint.end_site) {
    out += indent + "  End Site\n" + indent + "  {\n" + indent + "    OFFSET";
    append_vector(out, *joint.end_site);
    out += "\n" + indent + "  }\n";
  }
  out += indent + "}\n";
}

// The joint's rotation axes in channel order, completed to three distinct axes.
struct RotationOrder {
  int axes[3] = {0, 1, 2};
  int count = 0;
};

RotationOrder rotation_order(const Joint& joint) {
  RotationOrder o;
  bool used[3] = {false, false, false};
  for (Channel c : joint.channels)
    if (is_rotation(c)) {
      o.axes[o.count++] = channel_axis(c);
      used[channel_axis(c)] = true;
    }
  int n = o.count;
  for (int a = 0; a < 3; ++a)
    if (!used[a]) o.axes[n++] = a;
  return o;
}

// Joints in the order a BVH file lists them (depth first), which is also the order of values.
void depth_first(const Skeleton& sk, int j, std::vector<int>& order) {
  order.push_back(j);
  for (int child : sk.children(j)) depth_first(sk, child, order);
}

}  // namespace

// --- the standard form ---------------------------------------------------------------------
//
// With G_j a joint's world rotation and P_j its position in the clip, o_j its OFFSET and W the
// world rotation, the file's joint frames are G'_j = W G_j A_j for one constant rotation A_j per
// joint. Then P'_j - P'_p = W G_p o_j = G'_p (A_p^-1 o_j): the file's OFFSET of joint j is
// A_p^-1 o_j, its local rotation A_p^-1 R_j A_j (the root's W G_root A_root), and every frame's
// world positions are unchanged. In the rest pose (every local rotation the identity) every
// G'_j is the identity, so bone j points along A_p^-1 o_j: A_p^-1 = S_p Y W Gs_p, with Gs the
// standing pose's world rotations, Y the yaw that faces the standing figure along +Z and S_p
// the shortest rotation that straightens joint p's main bone to its T-pose direction.

namespace {

enum class Limb { spine, leg, arm, other };

struct Rest {
  std::vector<Eigen::Quaterniond> a_inv;  // A_j^-1 per joint
  std::vector<Eigen::Vector3d> offset;    // the file's OFFSET per joint (scaled)
  std::vector<std::optional<Eigen::Vector3d>> end_site;
};

double subtree_extreme(const std::vector<std::vector<int>>& kids,
                       const std::vector<Eigen::Vector3d>& p, int j, bool highest) {
  double v = p[static_cast<size_t>(j)].y();
  for (int c : kids[static_cast<size_t>(j)]) {
    const double w = subtree_extreme(kids, p, c, highest);
    v = highest ? std::max(v, w) : std::min(v, w);
  }
  return v;
}

int subtree_size(const std::vector<std::vector<int>>& kids, int j) {
  int n = 1;
  for (int c : kids[static_cast<size_t>(j)]) n += subtree_size(kids, c);
  return n;
}

int lowest_joint(const std::vector<std::vector<int>>& kids, const std::vector<Eigen::Vector3d>& p,
                 int j) {
  int best = j;
  for (int c : kids[static_cast<size_t>(j)]) {
    const int l = lowest_joint(kids, p, c);
    if (p[static_cast<size_t>(l)].y() < p[static_cast<size_t>(best)].y()) best = l;
  }
  return best;
}

void mark(const std::vector<std::vector<int>>& kids, int j, Limb limb, double side,
          std::vector<Limb>& limbs, std::vector<double>& sides) {
  limbs[static_cast<size_t>(j)] = limb;
  sides[static_cast<size_t>(j)] = side;
  for (int c : kids[static_cast<size_t>(j)]) mark(kids, c, limb, side, limbs, sides);
}

Eigen::Quaterniond turn_onto(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  if (from.norm() < 1e-12) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond::FromTwoVectors(from, to).normalized();
}

Rest t_pose_rest(const Clip& clip, const StandardBvhOptions& o, const Eigen::Quaterniond& world,
                 int root) {
  const Skeleton& sk = clip.skeleton;
  const size_t n = sk.joints.size();
  std::vector<std::vector<int>> kids(n);
  for (size_t j = 0; j < n; ++j)
    if (sk.joints[j].parent >= 0)
      kids[static_cast<size_t>(sk.joints[j].parent)].push_back(static_cast<int>(j));

  // The standing pose, in the file's axes.
  std::vector<Eigen::Quaterniond> g(n);
  std::vector<Eigen::Vector3d> p(n);
  for (size_t j = 0; j < n; ++j) {
    const Eigen::Quaterniond q =
        o.standing.empty() ? clip.rotation(0, static_cast<int>(j)) : o.standing[j];
    const int parent = sk.joints[j].parent;
    if (parent < 0) {
      g[j] = world * q;
      p[j] = Eigen::Vector3d::Zero();
    } else {
      p[j] = p[static_cast<size_t>(parent)] + g[static_cast<size_t>(parent)] * sk.joints[j].offset;
      g[j] = g[static_cast<size_t>(parent)] * q;
    }
  }

  // The spine: from the root, always on to the child whose subtree reaches highest.
  std::vector<int> spine{root};
  while (!kids[static_cast<size_t>(spine.back())].empty()) {
    const auto& k = kids[static_cast<size_t>(spine.back())];
    spine.push_back(*std::max_element(k.begin(), k.end(), [&](int a, int b) {
      return subtree_extreme(kids, p, a, true) < subtree_extreme(kids, p, b, true);
    }));
  }
  // Facing: the standing feet point forward (the horizontal direction from the lowest joint's
  // parent to it, in every leg, summed); turn that onto +Z.
  Eigen::Vector3d forward(0, 0, 0);
  for (int c : kids[static_cast<size_t>(root)]) {
    if (c == spine[1 % spine.size()] && spine.size() > 1) continue;
    const int l = lowest_joint(kids, p, c);
    if (l == c) continue;
    const Eigen::Vector3d v = p[static_cast<size_t>(l)] -
                              p[static_cast<size_t>(sk.joints[static_cast<size_t>(l)].parent)];
    forward += Eigen::Vector3d(v.x(), 0, v.z());
  }
  Eigen::Quaterniond yaw = Eigen::Quaterniond::Identity();
  if (forward.norm() > 1e-9) {
    const double angle = std::atan2(forward.x(), forward.z());  // heading of `forward` from +Z
    yaw = Eigen::Quaterniond(Eigen::AngleAxisd(-angle, Eigen::Vector3d::UnitY()));
  }
  for (size_t j = 0; j < n; ++j) {
    g[j] = yaw * g[j];
    p[j] = yaw * p[j];
  }

  // Limbs: the spine's joints; under the root, the other subtrees are legs; under the spine's
  // other joints, arms (left along +X: a figure facing +Z with Y up has its left there).
  std::vector<Limb> limbs(n, Limb::other);
  std::vector<double> sides(n, 0);
  for (size_t i = 1; i < spine.size(); ++i)
    for (int c : kids[static_cast<size_t>(spine[i - 1])])
      if (c != spine[i]) {
        // The side of the whole limb (its first joint may be a dummy on the spine itself).
        std::vector<int> limb{c};
        for (size_t k = 0; k < limb.size(); ++k)
          for (int g : kids[static_cast<size_t>(limb[k])]) limb.push_back(g);
        double dx = 0;
        for (int j : limb)
          dx += p[static_cast<size_t>(j)].x() - p[static_cast<size_t>(spine[i - 1])].x();
        mark(kids, c, i == 1 ? Limb::leg : Limb::arm, dx >= 0 ? 1.0 : -1.0, limbs, sides);
      }
  for (int j : spine) limbs[static_cast<size_t>(j)] = Limb::spine;
  // A leg is straightened from the hip down to the ankle: the joints above its foot (the
  // skeleton's foot joint, find_feet; else the parent of the leg's lowest joint, the toe), so
  // hip to knee and knee to ankle; the foot and toes stand as they are. Joints that sit on the
  // root (CMU's "_dum" hip joints) keep their bone: it runs sideways to the hip.
  std::array<int, 2> feet{-1, -1};
  try {
    const Feet f = find_feet(sk);
    feet = {f.left, f.right};
  } catch (const std::exception&) {
    // no foot by name: the lowest-joint rule below
  }
  const auto in_subtree = [&](int top, int j) {
    for (; j >= 0; j = sk.joints[static_cast<size_t>(j)].parent)
      if (j == top) return true;
    return false;
  };
  std::vector<char> straight(n, 0);
  for (int c : kids[static_cast<size_t>(root)]) {
    if (limbs[static_cast<size_t>(c)] != Limb::leg) continue;
    int foot = sk.joints[static_cast<size_t>(lowest_joint(kids, p, c))].parent;
    for (int f : feet)
      if (f >= 0 && in_subtree(c, f)) foot = f;
    if (foot < 0 || foot == root) continue;
    const double leg = (p[static_cast<size_t>(foot)] - p[static_cast<size_t>(root)]).norm();
    for (int j = sk.joints[static_cast<size_t>(foot)].parent; j >= 0 && j != root;
         j = sk.joints[static_cast<size_t>(j)].parent)
      if ((p[static_cast<size_t>(j)] - p[static_cast<size_t>(root)]).norm() > 0.01 * leg) straight[static_cast<size_t>(j)] = 1;
  }

  // Each joint's straightening S_p, from its main bone (on the spine: the next spine joint;
  // else the child with the largest subtree).
  std::vector<Eigen::Quaterniond> s(n, Eigen::Quaterniond::Identity());
  for (size_t j = 0; j < n; ++j) {
    const auto& k = kids[j];
    if (k.empty()) {
      if (sk.joints[j].parent >= 0) s[j] = s[static_cast<size_t>(sk.joints[j].parent)];
      continue;
    }
    int main = *std::max_element(k.begin(), k.end(), [&](int a, int b) {
      return subtree_size(kids, a) < subtree_size(kids, b);
    });
    const auto on_spine = std::find(spine.begin(), spine.end(), static_cast<int>(j));
    if (on_spine != spine.end() && on_spine + 1 != spine.end()) main = *(on_spine + 1);
    const Eigen::Vector3d bone = g[j] * sk.joints[static_cast<size_t>(main)].offset;
    switch (limbs[j]) {
      case Limb::spine:
        s[j] = turn_onto(bone, Eigen::Vector3d::UnitY());
        break;
      case Limb::arm:
        s[j] = turn_onto(bone, Eigen::Vector3d(sides[j], 0, 0));
        break;
      case Limb::leg:
        if (straight[j]) s[j] = turn_onto(bone, -Eigen::Vector3d::UnitY());
        break;
      case Limb::other:
        break;
    }
  }

  Rest rest;
  rest.a_inv.resize(n);
  rest.offset.assign(n, Eigen::Vector3d::Zero());
  rest.end_site.resize(n);
  std::vector<Eigen::Vector3d> at(n, Eigen::Vector3d::Zero());  // rest positions
  for (size_t j = 0; j < n; ++j) {
    rest.a_inv[j] = (s[j] * g[j]).normalized();
    const int parent = sk.joints[j].parent;
    if (parent >= 0 && static_cast<int>(j) != root) {
      rest.offset[j] = o.scale * (rest.a_inv[static_cast<size_t>(parent)] * sk.joints[j].offset);
      at[j] = at[static_cast<size_t>(parent)] + rest.offset[j];
    }
  }
  // End Sites: the clip's own when it has one, else the bone continued.
  double floor = 0;
  for (size_t j = 0; j < n; ++j)
    if (static_cast<int>(j) == root || sk.joints[j].parent >= 0) floor = std::min(floor, at[j].y());
  const double height = (at[static_cast<size_t>(root)].y() - floor) / 0.53;
  for (size_t j = 0; j < n; ++j) {
    if (!sk.joints[j].end_site) continue;
    const Eigen::Vector3d& e = *sk.joints[j].end_site;
    if (e.norm() > 1e-9) {
      rest.end_site[j] = o.scale * (rest.a_inv[j] * e);
      continue;
    }
    Eigen::Vector3d dir =
        rest.offset[j].norm() > 1e-12 ? rest.offset[j].normalized() : Eigen::Vector3d::UnitY();
    double length = 0.5 * rest.offset[j].norm();
    switch (limbs[j]) {
      case Limb::spine:
        dir = Eigen::Vector3d::UnitY();
        length = std::clamp(height - (at[j].y() - floor), 0.05 * height, 0.25 * height);
        break;
      case Limb::arm:
        length = 0.108 * height;
        break;
      case Limb::leg:  // the toe tip ahead along the floor, not into it
        dir = Eigen::Vector3d(dir.x(), 0, dir.z());
        dir = dir.norm() > 1e-9 ? dir.normalized() : Eigen::Vector3d::UnitZ();
        length = 0.04 * height;
        break;
      case Limb::other:
        break;
    }
    rest.end_site[j] = dir * length;
  }
  // Rounding dust of the rotations (1e-17 of a 0.1 bone) is written as 0.
  const auto clean = [](Eigen::Vector3d& v) {
    for (int i = 0; i < 3; ++i)
      if (std::abs(v(i)) < 1e-9 * v.norm()) v(i) = 0;
  };
  for (size_t j = 0; j < n; ++j) {
    clean(rest.offset[j]);
    if (rest.end_site[j]) clean(*rest.end_site[j]);
  }
  return rest;
}

}  // namespace

Clip standard_bvh_clip(const Clip& clip, const StandardBvhOptions& o) {
  const Skeleton& sk = clip.skeleton;
  const int n = clip.joint_count();
  if (n == 0 || clip.frame_count() == 0)
    throw std::invalid_argument(clip.source + ": nothing to write (" + std::to_string(n) +
                                " joints, " + std::to_string(clip.frame_count()) + " frames)");
  if (!o.standing.empty() && static_cast<int>(o.standing.size()) != n)
    throw std::invalid_argument(clip.source + ": the standing pose has " +
                                std::to_string(o.standing.size()) + " rotations for " +
                                std::to_string(n) + " joints");
  int child_count = 0, child = -1;
  for (int j = 1; j < n; ++j)
    if (sk.joints[static_cast<size_t>(j)].parent == 0) ++child_count, child = j;
  const bool drop = n > 1 && child_count == 1 && !sk.joints[0].end_site;
  const int root = drop ? child : 0;
  for (int f = 0; f < clip.frame_count(); ++f)
    for (int j = 0; j < n; ++j) {
      if (j == root || (drop && j == 0)) continue;
      const Eigen::Vector3d& offset = sk.joints[static_cast<size_t>(j)].offset;
      // 1e-4: captures write the OFFSET again in the position channels, to their last digits.
      if ((clip.translation(f, j) - offset).norm() > 1e-4 * (1 + offset.norm()))
        throw std::invalid_argument(clip.source + ": joint " +
                                    sk.joints[static_cast<size_t>(j)].name +
                                    " translates in frame " + std::to_string(f) +
                                    "; the standard form moves the root only");
    }
  Eigen::Vector3d up = Eigen::Vector3d::Zero();
  up(std::clamp(clip.up_axis, 0, 2)) = 1;
  const Eigen::Quaterniond world =
      o.world ? o.world->normalized() : turn_onto(up, Eigen::Vector3d::UnitY());
  const Rest rest = t_pose_rest(clip, o, world, root);

  Clip out;
  out.source = clip.source;
  out.frame_time_s = clip.frame_time_s;
  out.up_axis = 1;
  out.units = o.units;
  std::vector<int> index(static_cast<size_t>(n), -1);
  for (int j = 0; j < n; ++j) {
    if (drop && j == 0) continue;
    const Joint& in = sk.joints[static_cast<size_t>(j)];
    Joint joint;
    joint.name = in.name;
    index[static_cast<size_t>(j)] = static_cast<int>(out.skeleton.joints.size());
    if (j == root) {
      joint.channels = {Channel::Xposition, Channel::Yposition, Channel::Zposition,
                        Channel::Zrotation, Channel::Xrotation, Channel::Yrotation};
    } else {
      joint.parent = index[static_cast<size_t>(in.parent)];
      joint.offset = rest.offset[static_cast<size_t>(j)];
      joint.channels = {Channel::Zrotation, Channel::Xrotation, Channel::Yrotation};
    }
    joint.end_site = rest.end_site[static_cast<size_t>(j)];
    out.skeleton.joints.push_back(std::move(joint));
  }
  out.resize(clip.frame_count());
  Pose pose;
  for (int f = 0; f < clip.frame_count(); ++f) {
    forward_kinematics(clip, f, pose);
    for (int j = 0; j < n; ++j) {
      const int k = index[static_cast<size_t>(j)];
      if (k < 0) continue;
      const Eigen::Quaterniond a = rest.a_inv[static_cast<size_t>(j)].conjugate();
      if (j == root) {
        out.rotation(f, k) = (world * pose.orientations[static_cast<size_t>(j)] * a).normalized();
        out.translation(f, k) = o.scale * (world * pose.positions[static_cast<size_t>(j)]);
      } else {
        const int parent = sk.joints[static_cast<size_t>(j)].parent;
        out.rotation(f, k) =
            (rest.a_inv[static_cast<size_t>(parent)] * clip.rotation(f, j) * a).normalized();
      }
    }
  }
  return out;
}

std::string format_bvh(const Clip& clip) {
  const Skeleton& sk = clip.skeleton;
  std::string out;
  out.reserve(static_cast<size_t>(clip.frame_count()) * sk.channel_count() * 10 + 4096);
  out += "HIERARCHY\n";
  if (!sk.joints.empty()) write_joint(out, sk, 0, 0);
  out += "MOTION\nFrames: " + std::to_string(clip.frame_count()) + "\nFrame Time: ";
  append_number(out, clip.frame_time_s);
  out += "\n";

  std::vector<RotationOrder> orders;
  for (const Joint& j : sk.joints) orders.push_back(rotation_order(j));
  std::vector<int> order;
  if (!sk.joints.empty()) depth_first(sk, 0, order);
  std::vector<Eigen::Vector3d> previous(sk.joints.size());
  for (int f = 0; f < clip.frame_count(); ++f) {
    bool first_value = true;
    for (int j : order) {
      const Joint& joint = sk.joints[static_cast<size_t>(j)];
      if (joint.channels.empty()) continue;
      const RotationOrder& o = orders[static_cast<size_t>(j)];
      Eigen::Vector3d angles(0, 0, 0);
      if (o.count > 0) {
        angles = quat_to_euler(clip.rotation(f, j), o.axes, f > 0 ? &previous[j] : nullptr);
        previous[j] = angles;
      }
      int r = 0;
      const Eigen::Vector3d& t = clip.translation(f, j);
      for (Channel c : joint.channels) {
        if (!first_value) out += ' ';
        first_value = false;
        append_number(out, is_rotation(c) ? angles(r++) * kRadToDeg : t(channel_axis(c)));
      }
    }
    out += '\n';
  }
  return out;
}

void write_bvh(const Clip& clip, const std::string& path) {
  write_file_atomic(path, format_bvh(clip));
}

}  // namespace synergy
