// What the inspection panels show: a learned model and (once trained) its phase-space maps.
// Shared pointers to const data, so a model learned in the background can replace the current
// one while panels still hold the old one.
#pragma once

#include <memory>
#include <vector>

#include "drive/phase_map.h"
#include "model/model.h"

namespace synergy {

struct ModelData {
  std::shared_ptr<const Model> model;
  std::shared_ptr<const std::vector<PhaseMaps>> maps;  // one per source; may be null
};

}  // namespace synergy
