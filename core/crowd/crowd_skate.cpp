#include "crowd/crowd_skate.h"

#include <stdexcept>

#include "mocap/analysis.h"

namespace synergy {

CrowdSkate crowd_foot_skate(const CrowdRecorder& recorder, const Simulation& sim) {
  if (recorder.frames() < 2)
    throw std::invalid_argument("crowd foot skate: expected a recording of at least 2 frames, found " +
                                std::to_string(recorder.frames()));
  CrowdSkate out;
  out.cm_s.resize(static_cast<size_t>(sim.size()));
  out.reason.resize(static_cast<size_t>(sim.size()));
  double sum = 0;
  for (int a = 0; a < sim.size(); ++a) {
    const size_t i = static_cast<size_t>(a);
    try {
      const FootSkate s = analyse_clip(recorder.clip(sim, a)).foot_skate;
      out.cm_s[i] = s.skate_cm_s;
      out.reason[i] = s.reason;
    } catch (const std::exception& e) {  // a recording too short for the analysis
      out.reason[i] = e.what();
    }
    if (!out.cm_s[i]) continue;
    ++out.measured;
    sum += *out.cm_s[i];
    if (!out.worst_cm_s || *out.cm_s[i] > *out.worst_cm_s) {
      out.worst_cm_s = out.cm_s[i];
      out.worst_avatar = a;
    }
  }
  if (out.measured > 0) out.mean_cm_s = sum / out.measured;
  return out;
}

}  // namespace synergy
