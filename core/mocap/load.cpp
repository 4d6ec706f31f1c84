#include "mocap/load.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <vector>

#include "mocap/asf_amc.h"
#include "mocap/bvh.h"
#include "mocap/error.h"

namespace synergy {

namespace {
std::string lower_extension(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}
}  // namespace

std::string asf_for_amc(const std::string& amc_path) {
  namespace fs = std::filesystem;
  const fs::path amc(amc_path);
  for (const char* ext : {".asf", ".ASF"}) {
    fs::path same = amc;
    same.replace_extension(ext);
    if (fs::is_regular_file(same)) return same.string();
  }
  const fs::path dir = amc.has_parent_path() ? amc.parent_path() : fs::path(".");
  std::vector<std::string> found;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file() && lower_extension(e.path()) == ".asf") found.push_back(e.path().string());
  if (found.size() == 1) return found[0];
  throw MocapError(amc_path, 0,
                   found.empty() ? "no skeleton (.asf) file beside this motion file"
                                 : "several .asf files beside this motion file and none with its "
                                   "name; rename the matching skeleton to " +
                                       amc.stem().string() + ".asf");
}

Clip load_clip(const std::string& path, const LoadOptions& options) {
  std::error_code ec;  // a directory is said to be one, whatever its name ends with
  if (std::filesystem::is_directory(path, ec)) throw MocapError(path, 0, "is a directory, not a file");
  const std::string ext = lower_extension(path);
  if (ext == ".bvh") return read_bvh(path);
  if (ext == ".amc") return read_asf_amc(asf_for_amc(path), path, options.amc_frame_rate_hz);
  if (ext == ".asf")
    throw MocapError(path, 0, "a skeleton without motion; give the .amc file (its .asf is found beside it)");
  throw MocapError(path, 0, "unknown file type '" + ext + "' (expected .bvh or .amc)");
}

}  // namespace synergy
