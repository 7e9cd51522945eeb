#pragma once
// Bullet's classic soft-rigid world with its soft-rigid contacts made in a fixed order.
#include <BulletSoftBody/btSoftRigidDynamicsWorld.h>

#include <vector>

namespace rb {

// btSoftRigidDynamicsWorld's internal step, unchanged but for how the soft-rigid contacts are
// found: by Bullet's own SDF_RS collider (btSoftColliders::CollideSDF_RS, which tests a node
// against the collider's sparse signed-distance field and makes the RContact that
// btSoftBody::PSolve_RContacts solves), called for every node in index order and for the
// colliders in the order they were added, instead of through the broadphase pair cache and the
// flap's node tree. Two reasons:
//  * determinism: the pair cache's order depends on history (pairs are dropped and re-made as
//    bounding boxes part and meet), and a node touching both kidney and tumour is corrected by
//    its two contacts in that order, so a restored state could continue differently;
//  * speed: walking the node tree over the kidney's box tests nearly every node (measured: the
//    grasped step 2.3x slower); an exact bound skips the ones that cannot be within reach.
// Soft bodies are to be added with a collision mask of 0, so that the broadphase makes no
// soft-rigid pairs of its own. The base step's soft-soft pass is left out: no soft-soft collision
// flag is set, so it does nothing.
class OrderedSoftRigidWorld final : public btSoftRigidDynamicsWorld {
 public:
  using btSoftRigidDynamicsWorld::btSoftRigidDynamicsWorld;

  // A static collider lying inside the ellipsoid `bound_centre` + `bound_axes` (m); nodes outside
  // that ellipsoid with its axes grown by `reach` (m: the soft body's margin plus the distance
  // field's interpolation error) cannot touch it and are not tested.
  void AddCollider(btRigidBody* body, const btVector3& bound_centre, const btVector3& bound_axes,
                   double reach);

 protected:
  void internalSingleStepSimulation(btScalar dt) override;

 private:
  struct Reach {
    btRigidBody* body;
    btVector3 centre, inverse_axes;  // 1 / (bound axes + reach)
  };
  std::vector<Reach> colliders_;
};

}  // namespace rb
