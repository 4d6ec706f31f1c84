#include "util/resources.h"

#include <cstdlib>
#include <filesystem>

namespace synergy {

namespace {
bool holds_default_model(const std::filesystem::path& dir) {
  std::error_code ec;
  return !dir.empty() && std::filesystem::is_regular_file(dir / "models" / "default.synergy.json", ec);
}
}  // namespace

std::string find_resource_dir(const std::string& exe_dir, const std::string& build_tree_dir) {
  if (const char* env = std::getenv("SYNERGY_RESOURCES_DIR"); env && *env && holds_default_model(env)) return env;
  if (!exe_dir.empty()) {
    const std::filesystem::path installed = std::filesystem::path(exe_dir) / ".." / "share" / "synergy-studio";
    if (holds_default_model(installed)) return std::filesystem::weakly_canonical(installed).string();
  }
  return build_tree_dir;
}

std::string executable_dir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

}  // namespace synergy
