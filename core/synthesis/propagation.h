// Moving a synthesized figure over the floor by keeping its stance foot fixed (paper 4.1).
//
// Every frame the figure is posed at the current floor position and heading. The contact is
// the lowest of the feet's contact points (a heel point below the ankle, the ankle, the toes
// and their End Sites: FootContacts) among the feet that are not swinging, i.e. whose centre
// does not move forward relative to the pelvis (a planted foot moves backward relative to it
// at the walking speed); when both swing, among both. Height alone is not enough: in a
// shuffling gait the swinging foot passes lower than the planted one's heel or toe.
// "Forward" is the direction of travel of the gait being walked (PropagationState::travel: a
// backward walk's planted foot moves forward relative to the pelvis, its swinging foot back).
// Each frame first holds the contact of the frame before:
// the pelvis gets the horizontal translation that puts that point back where it touched the
// floor and, while the same foot stays the stance foot, the rotation about the vertical axis
// that keeps the foot (heel to toe) turned as it was when it touched down. Then the lowest
// point becomes the contact (anchored where it is); a switch from heel to toe, or from one foot
// to the other, therefore loses no motion. So the legs, not a painted rotation, move and turn
// the figure; the one exception is a pivot (PropagationState::pivot_rad), a yaw added to the
// held foot's heading, which turns the figure about the ball of that foot (its toe point) while
// the toe is on the floor (within release_height of the held point), else about the held point. The height is set so the lowest point of the figure touches the floor.
//
// That holds one foot. The other slides in double support wherever the synthesized legs do
// not keep the captured distance between the feet. So each foot also gets an offset from
// where the pelvis's motion puts it, applied by two-bone IK on its leg (the knee's angle from
// the law of cosines, bending forward; the hip's swing; the foot's world orientation kept;
// the hip, knee and foot rotations written back to the clip). Every frame the offset cancels
// a weight w of the motion of the foot's lowest point: w = 1 for the held foot; for the other
// w ramps to 1 once the foot touches down (not swinging, near the floor, slow: FootContacts'
// lock rule) and back to 0 once it swings, rises or lifts off, and the offset fades while
// w < 1. So a foot that touches down is caught, stays put through double support, keeps its
// offset while it is held (nothing jumps when the held foot changes), and lets the offset go
// as it lifts off. The pelvis's motion is not changed by any of this.
#pragma once

#include <Eigen/Core>
#include <array>
#include <limits>
#include <vector>

#include "mocap/clip.h"
#include "mocap/kinematics.h"
#include "model/model.h"

namespace synergy {

// A point of a foot that can touch the floor, fixed in the frame of `joint`.
struct ContactPoint {
  int joint = -1;
  Eigen::Vector3d local{0, 0, 0};  // in the joint's frame (units)
};

// The contact points of both feet (index 0 left, 1 right), in skeleton order with the heel
// first. `toe[side]` is the point furthest in front of the heel on a flat foot: heel to toe
// gives the foot's heading.
struct FootContacts {
  std::array<int, 2> foot{-1, -1};  // the model's foot joints
  std::array<std::vector<ContactPoint>, 2> points;
  std::array<int, 2> toe{0, 0};
  // Foot locking (see propagate_frame): the leg of each foot, the foot's joint and the joints
  // below it. A foot that is not swinging locks when its lowest point is within `lock_height`
  // (units) of the feet's lowest and moves at most `lock_fast` times the pelvis's speed. It
  // stays locked until it swings, rises above `lock_height`, or rises above `release_height`
  // going up (lifting off). The lock's weight follows in `ramp_s`; an unlocked foot's offset
  // fades with the time constant `fade_s` and is never longer than `max_offset` (units).
  // `lock` false, or a leg that is not hip-knee-foot below the pelvis, turns locking off.
  bool lock = true;
  std::array<int, 2> knee{-1, -1}, hip{-1, -1};
  std::array<std::vector<int>, 2> below_foot;
  double lock_height = 0, release_height = 0, max_offset = 0;
  double lock_fast = 0.5;
  double ramp_s = 0.025;
  double fade_s = 0.2;
  // The figure: 1 for the model's pelvis and the joints below it, 0 for the rest.
  std::vector<char> figure;
};

// The feet of `model` as contact points. Capture skeletons put the ankle well above the floor
// and have no heel joint, so a heel is added: the ankle dropped vertically to the height of the
// foot's lowest other point, in the pose of the neutral style's cycle where the ankle is lowest
// (the flat foot of mid-stance). Without styles, or when no point lies below the ankle, the
// ankle is the heel.
FootContacts foot_contacts(const Model& model);

// World position of contact point `k` of foot `side` in `pose`.
Eigen::Vector3d contact_position(const FootContacts& contacts, const Pose& pose, int side, int k);

struct PropagationState {
  Eigen::Vector2d ground{0, 0};  // pelvis position on the floor (the two non-up axes)
  double heading_rad = 0;
  // The direction of travel relative to the heading of the gait being walked (StyleMix::travel),
  // set by the caller before each frame: the swing test looks along it (only its direction
  // counts; at exactly zero no foot counts as swinging).
  Eigen::Vector2d travel{1, 0};
  // Yaw added to the held stance foot this frame (radians, positive left), set by the caller
  // before each frame: the figure turns about the ball of the foot, or the held point in a heel
  // strike (pivot turning, crowd/synthesize.h). 0: the legs alone turn the figure.
  double pivot_rad = 0;
  int stance = -1;               // joint index of the stance foot; -1 before the first frame
  int side = -1;                 // 0 left, 1 right foot (FootContacts index)
  int point = -1;                // the contact point of that foot being held
  Eigen::Vector2d anchor{0, 0};  // where that point is held
  double anchor_yaw = 0;         // how the stance foot is turned (heel to toe heading)
  // Each foot's centre relative to the pelvis, along the direction of travel, in the frame before (units);
  // NaN before the first frame.
  std::array<double, 2> forward{std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  // Foot locking, per foot: where the legs' IK puts the foot relative to where the pelvis's
  // motion puts it (floor coordinates, units); the foot's lowest point in the frame before
  // (-1 before the first frame), where the pelvis's motion had put it and its height above
  // the feet's lowest; whether the foot is locked, and the lock's weight.
  std::array<Eigen::Vector2d, 2> foot_offset{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  std::array<int, 2> track_point{-1, -1};
  std::array<Eigen::Vector2d, 2> track_at{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  std::array<double, 2> last_lift{0, 0};
  std::array<bool, 2> locked{false, false};
  std::array<double, 2> lock_weight{0, 0};
};

// Poses frame `frame` of `clip` from `signals` and advances the state. `pose` receives the
// final world pose. The clip's skeleton is the model's; `contacts` are foot_contacts(model).
void propagate_frame(const Model& model, const FootContacts& contacts, const Eigen::VectorXd& signals,
                     PropagationState& state, Clip& clip, int frame, Pose& pose);

// propagate_frame's step after posing: the frame has been posed from the signals at the state's
// floor position and heading (pose_frame and forward_kinematics into `pose`, or pose_frames for
// a group of avatars at once: synthesis/pose_batch.h). The crowd runtimes pose in groups.
void propagate_posed(const Model& model, const FootContacts& contacts, PropagationState& state,
                     Clip& clip, int frame, Pose& pose);

// Heading change per cycle (radians, positive = left) of a cycle of joint signals (samples x
// signals, e.g. model_cycle or maps_cycle) walked for `cycles` cycles after one to settle.
double cycle_turn_rad(const Model& model, const FootContacts& contacts, const Eigen::MatrixXd& cycle, int cycles = 3);

// Eq. 14's beta for a straight style: the beta in [-1, 1] for which the balanced mix of the
// cycles `straight`, `left` and `right` (3/4 straight + (1 + beta)/8 left + (1 - beta)/8
// right, the cycles of balanced_mix) walks straight (cycle_turn_rad zero). The turn grows
// with beta (more of the left walk); -1 or 1 when the mix turns the same way at both ends.
// Each style's own drift is so cancelled where the paper set beta by hand.
double straight_beta(const Model& model, const FootContacts& contacts, const Eigen::MatrixXd& straight,
                     const Eigen::MatrixXd& left, const Eigen::MatrixXd& right);

}  // namespace synergy
