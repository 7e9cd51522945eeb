#include "bullet/ordered_soft_world.h"

#include <BulletSoftBody/btSoftBody.h>
#include <BulletSoftBody/btSoftBodyInternals.h>
#include <BulletSoftBody/btSoftBodySolvers.h>

namespace rb {

void OrderedSoftRigidWorld::AddCollider(btRigidBody* body, const btVector3& bound_centre,
                                        const btVector3& bound_axes, double reach) {
  const btVector3 grown = bound_axes + btVector3(reach, reach, reach);
  const btVector3 inverse(1 / grown.x(), 1 / grown.y(), 1 / grown.z());
  colliders_.push_back({body, bound_centre, inverse});
}

void OrderedSoftRigidWorld::internalSingleStepSimulation(btScalar dt) {
  btSoftBodyArray& bodies = getSoftBodyArray();
  // The world's soft-body solver is private; every added body holds the same pointer.
  btSoftBodySolver* solver = bodies.size() ? bodies[0]->getSoftBodySolver() : nullptr;
  if (!solver) return btSoftRigidDynamicsWorld::internalSingleStepSimulation(dt);
  solver->optimize(bodies);
  // Rigid bodies, then every soft body's predictMotion (gravity, x = q + v dt); clears contacts.
  btDiscreteDynamicsWorld::internalSingleStepSimulation(dt);
  for (int b = 0; b < bodies.size(); ++b) {
    btSoftBody* body = bodies[b];
    // As btSoftBody::defaultCollisionHandler sets it up for SDF_RS and a collider at rest.
    const btScalar margin = body->getCollisionShape()->getMargin();
    for (const Reach& c : colliders_) {
      const btCollisionObjectWrapper wrap(nullptr, c.body->getCollisionShape(), c.body,
                                          c.body->getWorldTransform(), -1, -1);
      btSoftColliders::CollideSDF_RS collide;
      collide.psb = body;
      collide.m_colObj1Wrap = &wrap;
      collide.m_rigidBody = c.body;
      collide.dynmargin = margin;
      collide.stamargin = margin;
      for (int i = 0; i < body->m_nodes.size(); ++i) {
        btSoftBody::Node& n = body->m_nodes[i];
        if (((n.m_x - c.centre) * c.inverse_axes).length2() <= 1) collide.DoNode(n);
      }
    }
  }
  solveSoftBodiesConstraints(dt);
  solver->updateSoftBodies();
}

}  // namespace rb
