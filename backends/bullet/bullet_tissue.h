#pragma once
// The Bullet backend: a btSoftBody cloth built from the shared FlapLattice in a classic
// btSoftRigidDynamicsWorld, with the kidney (scaled btMultiSphereShape) and the tumour
// (btSphereShape) as static rigid colliders. Pinned and grasped nodes have zero inverse mass and
// are driven kinematically through their velocity (docs/backends.md).
#include <memory>

#include "bullet/xpbd_sheet.h"
#include "retractbench/backends/tissue.h"

namespace rb {

// How the backend runs, not what it computes: every choice gives the same bits.
struct BulletOptions {
  // SIMD path of the XPBD solve and the substep loops (xpbd_sheet.h). Default kAuto: the widest
  // this CPU supports. Tests force each path to check that they agree bit for bit.
  XpbdKernels kernels = XpbdKernels::kAuto;
};

std::vector<ParameterSpec> BulletParameterSpecs();
std::unique_ptr<TissueBackend> MakeBulletTissue(const Scene& scene, const Parameters& parameters);
// Throws rb::Error if options.kernels is not supported on this CPU.
std::unique_ptr<TissueBackend> MakeBulletTissue(const Scene& scene, const Parameters& parameters,
                                                const BulletOptions& options);

}  // namespace rb
