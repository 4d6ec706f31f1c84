// Where the CLI finds its bundled resources: the rule of util/resources.h (the same as the GUI's),
// so an installed `synergy` finds <prefix>/share/synergy-studio from any prefix and one run from
// the build tree finds the source tree's resources/.
#pragma once

#include <string>

#include "model/model.h"

namespace synergy::cli {

// The resource directory (models/, scenarios/): $SYNERGY_RESOURCES_DIR, else
// <exe_dir>/../share/synergy-studio, else the source tree's resources/.
std::string resource_dir();

// The bundled default model (resource_dir()/models/default.synergy.json). Loading it fails with
// the loader's "cannot open" error naming this path when it is missing.
std::string default_model_path();

// A bundled scenario by file name, e.g. scenario_path("plaza.json").
std::string scenario_path(const std::string& file_name);

// load_model for the crowd runtime (simulate, render), which drives exactly three oscillators:
// a model with another number of sources fails here with ModelError
// "PATH: sources: expected 3 sources (the crowd runtime drives three oscillators), found N".
Model load_crowd_model(const std::string& path);

}  // namespace synergy::cli
