#pragma once
// The Bullet backend: the shared FlapLattice as one btSoftBody in Bullet's classic
// btSoftRigidDynamicsWorld, stepped by Bullet's own soft-body solver. Its links (structural and
// shear from the lattice, bending from btSoftBody::generateBendingConstraints) carry Bullet
// materials (kLST); contact and friction with the kidney (an exact ellipsoid) and the tumour
// (btSphereShape), static rigid bodies, are Bullet's SDF_RS contacts (margin, kDF, kKHR);
// damping is kDP. The attachment edge and the grasped nodes are Bullet's fixed nodes (zero
// mass), the grasped ones moved to tip + offset through their velocity (docs/backends.md).
#include <memory>

#include "retractbench/backends/tissue.h"

namespace rb {

std::vector<ParameterSpec> BulletParameterSpecs();
std::unique_ptr<TissueBackend> MakeBulletTissue(const Scene& scene, const Parameters& parameters);

}  // namespace rb
