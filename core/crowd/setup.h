// Building a crowd's state from a scenario (crowd_state.h): the styles it blends, every avatar at
// its start, and the couplings.
#pragma once

#include <string>
#include <vector>

#include "crowd/crowd_state.h"
#include "crowd/options.h"
#include "crowd/scenario.h"
#include "drive/phase_map.h"
#include "model/model.h"
#include "synthesis/propagation.h"

namespace synergy {

// What the styles of a crowd are made from.
struct StyleSource {
  const Model& model;
  const FootContacts& feet;  // foot_contacts(model), for eq. 14's automatic beta
  const std::vector<PhaseMaps>& maps;
  const Scenario& scenario;  // its beta settings
  DriveParameters drive;
};

// The index of style `name` in `table`, adding its mix, period and eq. 14 beta on first use
// (beta: straight_beta against the table's curved walks once both are there, or the scenario's
// fixed beta); -1 if the model has no such style.
int add_style(StyleTable& table, const StyleSource& source, const std::string& name);

// A crowd at the start of `scenario`: its styles (the curved walks first), every avatar at its
// start position, heading (the file's, else toward its first goal) and oscillator phase (the
// file's, else drawn from the scenario's seed), and the couplings. Throws ScenarioError naming
// the scenario's file and field for a style the model does not have.
CrowdState make_crowd_state(const StyleSource& source, const SimulationOptions& options);

}  // namespace synergy
