#pragma once
// The xpbd backend: our own XPBD solver of the shared lattice energy (xpbd_sheet.h; Macklin et
// al. 2016, 2019), the family of FleX, the paper's engine. It borrows Bullet for collision
// detection only: the flap is a btSoftBody in a classic btSoftRigidDynamicsWorld, with the kidney
// (scaled btMultiSphereShape) and the tumour (btSphereShape) as static rigid colliders, and
// Bullet's node-vs-distance-field test finds the contacts; Bullet's own soft-body solve never
// runs (the `bullet` backend is that solve). Pinned and grasped nodes have zero inverse mass and
// are driven kinematically through their velocity (docs/backends.md). Until the backends were
// split this was the `bullet` backend: the same physics, bit for bit.
#include <memory>

#include "xpbd/xpbd_sheet.h"
#include "retractbench/backends/tissue.h"

namespace rb {

// How the backend runs, not what it computes: every choice gives the same bits.
struct XpbdOptions {
  // SIMD path of the XPBD solve and the substep loops (xpbd_sheet.h). Default kAuto: the widest
  // this CPU supports. Tests force each path to check that they agree bit for bit.
  XpbdKernels kernels = XpbdKernels::kAuto;
};

std::vector<ParameterSpec> XpbdParameterSpecs();
std::unique_ptr<TissueBackend> MakeXpbdTissue(const Scene& scene, const Parameters& parameters);
// Throws rb::Error if options.kernels is not supported on this CPU.
std::unique_ptr<TissueBackend> MakeXpbdTissue(const Scene& scene, const Parameters& parameters,
                                                const XpbdOptions& options);

}  // namespace rb
