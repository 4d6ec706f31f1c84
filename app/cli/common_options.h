// Options that several commands and benchmarks share, written once.
#pragma once

#include "args.h"
#include "crowd/navigation.h"

namespace synergy::cli {

// --model MODEL; the commands read it as args.value("--model", default_model_path()).
inline Option model_option() {
  return text("--model", "MODEL", "Synergy model file").default_is("the bundled one").completes(Complete::json);
}

// --threads T, 1..256; read as args.integer("--threads", the cores).
inline Option threads_option() {
  return integer("--threads", "T", 1, 256, "Worker threads").default_is("the machine's cores");
}

// --sensing-hz HZ: NavigationParams::sensing_hz.
inline Option sensing_hz_option() {
  return number("--sensing-hz", "HZ", 0, 1e6, NavigationParams{}.sensing_hz,
                "How often each avatar senses the others (neighbour search, avoidance, predicted collisions, speed "
                "rule, the emotion's nearest distance, the velocity planner), staggered over the crowd; 0: every "
                "step. The metrics count contacts at every step whatever this rate");
}

// --avatars N of a generated scenario (with_avatar_count), 1..1,000,000.
inline Option scenario_avatars_option() {
  return integer("--avatars", "N", 1, 1000000, "Avatar count of a generated scenario: circle-swap, plaza")
      .default_is("the scenario's");
}

// --duration S, simulated seconds from 0.01 to `max`.
inline Option duration_option(double max) {
  return number("--duration", "S", 0.01, max, "Simulated seconds").default_is("the scenario's duration_s");
}

// --fps HZ of an exported animation: any rate, the frames between steps interpolated.
inline Option export_fps_option() {
  return number("--fps", "HZ", 1, 1000, 30,
                "Frame rate of the exported animation; frames between simulation steps are interpolated (slerp for "
                "rotations), frame 0 is the start");
}

// --units m|cm of exported BVH; read with bvh_file_units_per_m(args).
inline Option bvh_units_option() {
  return text("--units", "UNIT", "m", "Length unit of the exported BVH: m (metres) or cm (centimetres)")
      .completes(Complete::words, "m cm");
}

// File length units per metre of --units (1 or 100). Throws UsageError for another unit.
inline double bvh_file_units_per_m(const Args& args) {
  const std::string u = args.value("--units");
  if (u == "m") return 1;
  if (u == "cm") return 100;
  throw UsageError("--units: expected m or cm, found \"" + u + "\"");
}

}  // namespace synergy::cli
