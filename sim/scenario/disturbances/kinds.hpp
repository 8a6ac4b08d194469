#pragma once
/// Internal to sim/scenario: what the files of the disturbance types (one per file in this
/// folder, gathered by the generated `DisturbanceKinds()`) share.

#include "sim/scenario/disturbance_kind.hpp"

namespace twistbench::disturbances {

// Each type's file defines its `const DisturbanceKind& <Type>Kind()` here; the table of them,
// DisturbanceKinds(), is generated from the file names (sim/CMakeLists.txt).

/// While `spec` is in its window at t_s, calls `fault(DriveFaults&)` on each wheel it selects
/// (the actuator types' physics hooks).
template <typename Fault>
void FaultSelectedWheels(const DisturbanceSpec& spec, double t_s, DisturbancePhysics& physics,
                         Fault fault) {
  if (!spec.InWindow(t_s)) return;
  for (int wheel : {0, 1}) {
    if (Selects(spec.wheel, wheel)) fault(physics.Faults(wheel));
  }
}

}  // namespace twistbench::disturbances
