#pragma once
// The Simbody elements the Simbody backend adds to its system: the lattice's forces as two
// Force::Custom elements of the GeneralForceSubsystem (membrane and bending; kidney and tumour
// contact), and the Motion that prescribes a grasped node's path. Compiled with the Simbody
// object (C++17, no NDEBUG: see backends/CMakeLists.txt).
#include <Simbody.h>

#include "simbody/sheet_forces.h"

namespace rb {

// Which of SheetForces' groups a LatticeForce applies.
enum class LatticeForceKind { kElastic, kContact };

// Adds a Force::Custom applying `sheet`'s forces of `kind` as mobility forces (a lone particle's
// mobilities are its Ground-frame x, y, z) with the matching potential energy. `sheet` must
// outlive `forces`. Returns the element.
SimTK::Force::Custom AddLatticeForce(SimTK::GeneralForceSubsystem& forces, const SheetForces* sheet,
                                     LatticeForceKind kind);

// A grasped node's straight path over one environment step: `start` at time t0 to `goal` at t1,
// at constant `velocity` (the tool tip moves linearly over the step). The velocity is stored, not
// derived, so that a restored segment can reproduce a saved velocity to the bit.
struct GraspSegment {
  SimTK::Vec3 start{0}, goal{0};  // m
  SimTK::Vec3 velocity{0};        // m/s, (goal - start) / (t1 - t0)
  double t0 = 0, t1 = 1;          // s, t1 > t0
};

// Attaches a position-level Motion::Custom to `particle` (a Translation mobilizer) that follows
// `*segment`, disabled by default: enable it in a State to grasp the node. `segment` must outlive
// the system; after changing it, invalidate the State's cache from Stage::Time.
SimTK::Motion::Custom AddGraspMotion(SimTK::MobilizedBody& particle, const GraspSegment* segment);

}  // namespace rb
