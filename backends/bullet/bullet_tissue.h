#pragma once
// The Bullet backend: a btSoftBody cloth built from the shared FlapLattice in a classic
// btSoftRigidDynamicsWorld, with the kidney (scaled btMultiSphereShape) and the tumour
// (btSphereShape) as static rigid colliders. Pinned and grasped nodes have zero inverse mass and
// are driven kinematically through their velocity (docs/backends.md).
#include <memory>

#include "retractbench/backends/tissue.h"

namespace rb {

std::vector<ParameterSpec> BulletParameterSpecs();
std::unique_ptr<TissueBackend> MakeBulletTissue(const Scene& scene, const Parameters& parameters);

}  // namespace rb
