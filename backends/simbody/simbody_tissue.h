#pragma once
// The Simbody backend: Simbody steps the flap. Each free lattice node is a Simbody body on a
// MobilizedBody::Translation directly on Ground (Simbody's lone-particle path), each pinned node a
// MobilizedBody::Weld to Ground. A Simbody integrator (fixed-step SemiExplicitEulerIntegrator by
// default; SemiExplicitEuler2 or RungeKuttaMerson by parameter) advances the State, and every
// force is an element of Simbody's GeneralForceSubsystem: Force::Gravity, Force::GlobalDamper
// (drag), and two Force::Custom elements for the lattice's membrane and bending (sheet_forces.h)
// and the kidney/tumour contact (CompliantContactSubsystem cost 2.3 ms per evaluation on this
// flap: docs/backends.md). A grasped node's
// mobilizer follows the tip through a prescribed Motion. The rest shape comes from Simbody's
// LocalEnergyMinimizer and a short dynamic check (docs/backends.md).
#include <memory>

#include "retractbench/backends/tissue.h"

namespace rb {

std::vector<ParameterSpec> SimbodyParameterSpecs();
std::unique_ptr<TissueBackend> MakeSimbodyTissue(const Scene& scene, const Parameters& parameters);

}  // namespace rb
