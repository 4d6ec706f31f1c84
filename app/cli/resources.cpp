#include "resources.h"

#include "util/resources.h"

namespace synergy::cli {

std::string resource_dir() {
  static const std::string dir = find_resource_dir(executable_dir(), SYNERGY_BUILD_TREE_RESOURCES);
  return dir;
}

std::string default_model_path() { return resource_dir() + "/models/default.synergy.json"; }

std::string scenario_path(const std::string& file_name) { return resource_dir() + "/scenarios/" + file_name; }

}  // namespace synergy::cli
