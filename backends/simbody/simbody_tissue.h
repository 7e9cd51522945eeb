#pragma once
// The Simbody backend: the shared FlapLattice as point masses, one MobilizedBody::Translation per
// free node directly on Ground (Simbody's fast lone-particle path), the attachment-edge nodes as
// Ground stations, and every spring, damper, gravity and the kidney/tumour penalty contact in one
// Simbody ForceSubsystem (the forces themselves in sheet_forces.h). The rest
// shape comes from LocalEnergyMinimizer followed by a short dynamic check. Grasped nodes are
// driven kinematically: the force subsystem leaves them out and each environment step sets their
// velocity so that they travel in a straight line to tip + offset (docs/backends.md).
#include <memory>

#include "retractbench/backends/tissue.h"

namespace rb {

std::vector<ParameterSpec> SimbodyParameterSpecs();
std::unique_ptr<TissueBackend> MakeSimbodyTissue(const Scene& scene, const Parameters& parameters);

}  // namespace rb
