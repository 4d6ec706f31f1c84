#include "resources.h"

#include "util/resources.h"

namespace synergy::cli {

std::string resource_dir() {
  static const std::string dir = find_resource_dir(executable_dir(), SYNERGY_BUILD_TREE_RESOURCES);
  return dir;
}

std::string default_model_path() { return resource_dir() + "/models/default.synergy.json"; }

std::string scenario_path(const std::string& file_name) { return resource_dir() + "/scenarios/" + file_name; }

Model load_crowd_model(const std::string& path) {
  Model m = load_model(path);
  if (m.source_count() != 3)
    throw ModelError(path, "sources",
                     "expected 3 sources (the crowd runtime drives three oscillators), found " +
                         std::to_string(m.source_count()));
  try {
    units_per_metre(m);
  } catch (const std::invalid_argument& e) {
    throw ModelError(path, "skeleton.hip_height", e.what());
  }
  return m;
}

}  // namespace synergy::cli
