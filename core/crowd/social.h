// Stage 3 of a crowd step: how the avatars act on each other beyond steering (paper sections
// 3.3, 3.4, 5).
//   - Emotion: mu = g(d) from the nearest other avatar (emotion_of_distance), latched if the
//     scenario's rule says so, or a forced value; mu follows it through a low-pass of
//     emotion_time_constant_cycles gait cycles.
//   - Follower: its eigenfrequency scale from the distance to the leader (follower_control
//     around follower_feedforward, navigation.h).
//   - Oc1 coupling: eq. 8's velocity coupling between the lowest-frequency oscillators of the
//     avatars of a group, toward the group's mean Oc1 velocity (symmetric) or the leader's, and
//     the phase term: omega0 scaled by 1 + phase_gain R sin(psi - theta_i) (scenario.h Coupling).
#pragma once

#include <vector>

#include "crowd/crowd_state.h"
#include "crowd/navigation.h"
#include "crowd/scenario.h"

namespace synergy {

// Every coupling's target for this step (CouplingState: the leader's Oc1 velocity and phase, or
// the group's mean velocity and mean field; NaN while off or before its start), and when the
// coupling became active. Runs once per step, before social().
void couple_groups(CrowdState& s);

struct SocialParams {
  const std::vector<EmotionRule>& emotions;
  const FollowerParams& follower;
  double emotion_time_constant_cycles = 1;
};

// Emotion, follower and Oc1 coupling force of the avatars in [begin, end). Reads the step's
// positions and velocities, what the avatars sensed, and couple_groups' targets.
void social(CrowdState& s, const SocialParams& p, int begin, int end);

}  // namespace synergy
