// libFuzzer target for the ASF/AMC reader. An input is an ASF skeleton, optionally followed by a
// line "#AMC" and the motion for it: the skeleton must parse or raise MocapError, and when it
// parses the motion must give a consistent clip (one value per joint and frame) or MocapError.
// Anything else (a crash, a sanitizer report, another exception) is a finding.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "mocap/asf_amc.h"
#include "mocap/bvh.h"
#include "mocap/error.h"

namespace {
constexpr std::string_view kSeparator = "\n#AMC\n";
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const size_t cut = text.find(kSeparator);
  const std::string_view asf = text.substr(0, cut);
  const std::string_view amc = cut == std::string_view::npos ? std::string_view() : text.substr(cut + kSeparator.size());
  synergy::AsfAmcLimits limits;
  limits.max_frames = 100000;  // keep single inputs fast
  synergy::AsfSkeleton skel;
  try {
    skel = synergy::parse_asf(asf, "fuzz.asf", limits);
    const synergy::Skeleton sk = synergy::skeleton_from_asf(skel);
    if (sk.joints.size() != skel.bones.size() + 1) std::abort();
  } catch (const synergy::MocapError&) {
    return 0;
  }
  if (cut == std::string_view::npos) return 0;
  try {
    const synergy::Clip clip = synergy::parse_amc(amc, "fuzz.amc", skel, synergy::kAmcDefaultFrameRate, limits);
    const size_t cells = static_cast<size_t>(clip.frame_count()) * clip.joint_count();
    if (clip.rotations.size() != cells || clip.translations.size() != cells) std::abort();
    // A clip read from ASF/AMC must be writable as BVH and read back with the same shape.
    const synergy::Clip again = synergy::parse_bvh(synergy::format_bvh(clip), "again.bvh");
    if (again.frame_count() != clip.frame_count() || again.joint_count() != clip.joint_count()) std::abort();
  } catch (const synergy::MocapError&) {
  }
  return 0;
}
