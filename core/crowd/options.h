// The settings of a crowd simulation that do not change while it runs (a scenario's own
// settings override some of them: Simulation's constructor).
#pragma once

#include "crowd/navigation.h"
#include "synthesis/synthesis.h"

namespace synergy {

struct SimulationOptions {
  double alpha = 0.5;        // coupling of an avatar's own three oscillators (eq. 8)
  DriveParameters drive;
  // Model length units per metre; 0: the model's own (units_per_metre(model): 100 for the
  // bundled model in cm, 1 for a model in metres). Simulation::units_per_m() says which.
  double units_per_m = 0;
  NavigationParams navigation;
  FollowerParams follower;
  double emotion_time_constant_cycles = 1;  // mu follows g(d) through this low-pass
  double collision_m = 0.5;                 // roots closer than this: a collision
  double close_m = 0.45;                    // and closer than this: a close event (metrics)
  double wall_contact_m = 0.25;             // a root closer than this to a wall: a wall contact
  double contact_search_m = 2.5;            // the metrics' closest distance is searched this far
  double sync_threshold_rad = 0.1;          // Oc1 phase spread below this: synchronised
  // Off: the avatars only walk (synthesis and propagation); nobody senses, steers, couples or
  // changes emotion, and goals are ignored. What `synergy bench runtime` measures.
  bool interaction = true;
  bool lock_feet = true;  // the legs' IK keeps feet on the floor from sliding (FootContacts::lock)
};

}  // namespace synergy
