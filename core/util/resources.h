// Where the bundled resources (models/, scenarios/) are: the same rule for the CLI and the GUI.
#pragma once

#include <string>

namespace synergy {

// The first directory holding models/default.synergy.json among: $SYNERGY_RESOURCES_DIR;
// <exe_dir>/../share/synergy-studio (an installed program); `build_tree_dir` (the source tree's
// resources/, compiled in for programs run from the build tree). Returns `build_tree_dir` when
// none holds it, so the caller's "file not found" names a real place.
std::string find_resource_dir(const std::string& exe_dir, const std::string& build_tree_dir);

// The directory of the running executable (from /proc/self/exe), "" if unknown.
std::string executable_dir();

}  // namespace synergy
