// libFuzzer target for the model loader (*.synergy.json): any input must either give a model that
// is consistent with itself and survives a save/load round trip, or raise ModelError. Anything
// else (a crash, a sanitizer report, another exception, an inconsistent model) is a finding.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "model/model.h"

namespace {
// What downstream code (synthesis, propagation, export) relies on without checking again.
bool consistent(const synergy::Model& m) {
  const int joints = static_cast<int>(m.skeleton.joints.size());
  const auto in_range = [&](int j) { return j >= 0 && j < joints; };
  if (!in_range(m.pelvis) || !in_range(m.feet.left) || !in_range(m.feet.right)) return false;
  for (int j = 0; j < joints; ++j)
    if (m.skeleton.joints[static_cast<size_t>(j)].parent >= j) return false;
  const int I = m.signal_count(), J = m.source_count();
  if (I != 3 * static_cast<int>(m.joints.size()) + 1) return false;
  if (m.reference_rotations.size() != m.joints.size()) return false;
  if (m.delays.rows() != I || m.delays.cols() != J || m.sample_count() < 8) return false;
  for (int j : m.joints)
    if (!in_range(j)) return false;
  for (const synergy::StyleModel& s : m.styles)
    if (s.means.size() != I || s.weights.rows() != I || s.weights.cols() != J || !(s.frequency_hz > 0)) return false;
  return !m.styles.empty();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  synergy::Model m;
  try {
    m = synergy::model_from_json(text, "fuzz.synergy.json");
  } catch (const synergy::ModelError&) {
    return 0;
  }
  if (!consistent(m)) std::abort();
  // A loaded model must save and load back to the same shape. (style_mix is left out: solving
  // for omega0 integrates the limit cycle hundreds of times, far too slow per input.)
  const synergy::Model again = synergy::model_from_json(synergy::model_to_json(m), "again.synergy.json");
  if (again.signal_count() != m.signal_count() || again.source_count() != m.source_count() ||
      again.styles.size() != m.styles.size() || again.skeleton.joints.size() != m.skeleton.joints.size())
    std::abort();
  return 0;
}
