// Foot skate of a recorded crowd: every avatar's recorded walk (CrowdRecorder, the frames
// `synergy simulate --out` writes) measured with the rule captures and synthesized walks are
// measured with (mocap/foot_contact.h: stance from the foot's own state, skate the horizontal
// speed of the held point), at the recording's frame rate.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "crowd/export.h"
#include "crowd/simulation.h"

namespace synergy {

struct CrowdSkate {
  std::vector<std::optional<double>> cm_s;  // per avatar; empty where it cannot be measured
  std::vector<std::string> reason;          // per avatar, why it is empty
  int measured = 0;                         // avatars with a figure
  std::optional<double> worst_cm_s, mean_cm_s;
  int worst_avatar = -1;
};

// Throws std::invalid_argument when the recorder holds fewer than two frames.
CrowdSkate crowd_foot_skate(const CrowdRecorder& recorder, const Simulation& sim);

}  // namespace synergy
