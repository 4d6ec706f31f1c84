// libFuzzer target for the scenario loader: any input must either give a scenario or raise
// ScenarioError (a showcase loads without avatars: they are made from the model). A small
// scenario that loads is then run for a few steps with the bundled model (an unknown style may
// still raise ScenarioError there): every root must stay finite. Anything else (a crash, a
// sanitizer report, another exception, a non-finite root) is a finding.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "crowd/simulation.h"
#include "model/model.h"
#include "synthesis/synthesis.h"

namespace {
struct Fixture {
  synergy::Model model = synergy::load_model(SYNERGY_RESOURCES_DIR "/models/default.synergy.json");
  std::vector<synergy::PhaseMaps> maps =
      synergy::train_maps(model, synergy::style_mix(model, synergy::neutral_style(model)));
};
const Fixture& fixture() {
  static const Fixture f;  // trained once: minutes of work would otherwise go into every input
  return f;
}
}  // namespace

// Trains the maps before the first input, so that -timeout does not count it.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  fixture();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  synergy::Scenario s;
  try {
    s = synergy::scenario_from_json(text, "fuzz.json");
  } catch (const synergy::ScenarioError&) {
    return 0;
  }
  // Only a showcase has no avatars before it meets the model (scenario.h showcase_avatars).
  const bool showcase = s.generator && s.generator->type == "showcase";
  if ((s.avatars.empty() && !showcase) || !(s.dt_s > 0) || !(s.duration_s > 0)) std::abort();
  if (s.avatars.size() > 16) return 0;  // keep single inputs fast
  const Fixture& f = fixture();
  try {
    synergy::Simulation sim(f.model, s, f.maps);
    for (int k = 0; k < 24; ++k) sim.step(1);
    for (int a = 0; a < sim.size(); ++a)
      if (!sim.root_m(a).allFinite() || !std::isfinite(sim.oscillators(a)[0].y)) std::abort();
  } catch (const synergy::ScenarioError&) {
  }
  return 0;
}
