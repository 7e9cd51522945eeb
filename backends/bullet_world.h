#pragma once
// The Bullet world of the two backends that use Bullet (xpbd: our XPBD solve on Bullet's
// collision detection; bullet: Bullet's classic soft-body solver): the world and what it needs
// (collision configuration, dispatcher, broadphase, rigid-body solver), the scene's kidney
// (EllipsoidShape) and tumour (btSphereShape) as static colliders, the flap's soft body, and the
// Bullet step with the soft-rigid contacts made in a fixed order, with the grasped nodes carried by
// the tip. Private to backends/.
#include <BulletCollision/CollisionDispatch/btCollisionObjectWrapper.h>
#include <BulletSoftBody/btSoftBody.h>

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "retractbench/backends/flap.h"
#include "retractbench/backends/scene.h"
#include "retractbench/backends/tissue.h"

class btBroadphaseInterface;
class btCollisionDispatcher;
class btRigidBody;
class btSequentialImpulseConstraintSolver;
class btSoftBodyRigidBodyCollisionConfiguration;
class btSphereShape;

namespace rb {

class EllipsoidShape;

inline btVector3 Bt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
inline Eigen::Vector3d Ei(const btVector3& v) { return {v.x(), v.y(), v.z()}; }

struct BulletWorldOptions {
  // Voxel size of Bullet's sparse signed-distance field of kidney and tumour, m (default 2e-3;
  // Bullet's own, 0.25 m, is far coarser than the tumour and lets the flap sink through).
  double sdf_voxel = 2e-3;
  // Nodes outside a collider's ellipsoid with its semi-axes grown by this (m, default 4e-3) are
  // not tested. For the tumour (a sphere) those are the nodes farther than `reach`; the grown
  // kidney is not its offset surface and passes closer on the flanks: for the shipped kidney
  // (semi-axes 55, 30, 25 mm) it lets through every node within 0.934 of the reach (3.77 mm of
  // the xpbd backend's 4.04 mm, 5.15 mm of the bullet backend's 5.5 mm), not all beyond.
  double reach = 4e-3;
  bool IsValid(std::string* why) const;
};

// A static collider and the ellipsoid it lies inside, grown by the reach.
struct BulletCollider {
  btRigidBody* body = nullptr;
  btVector3 centre;        // m
  btVector3 inverse_axes;  // 1 / (bound semi-axes + reach), 1/m
  // False only where no node can touch the collider.
  bool MayTouch(const btVector3& x) const { return ((x - centre) * inverse_axes).length2() <= 1; }
};

// btSoftRigidDynamicsWorld's step, unchanged but for the soft-rigid contacts: instead of the
// broadphase's pair cache and the flap's node tree, the backend's contact pass is called for
// every collider in the order they were added (kidney, tumour) and tests the nodes in index
// order. Two reasons:
//  * determinism: the pair cache's order depends on history (pairs are dropped and re-made as
//    bounding boxes part and meet) and the node tree's shape on the body's history; contacts are
//    solved one after another, so a restored state could continue differently;
//  * speed: walking the node tree over the kidney's box tests nearly every node (measured on the
//    bullet backend: the grasped step 2.3x slower); the bound skips the ones out of reach.
// The base step's soft-soft pass is left out: no soft-soft collision flag is set.
class BulletWorld {
 public:
  // Called in every Bullet step after Bullet's prediction (x = q + v dt; contacts cleared), for
  // each collider in order, with Bullet's wrapper of it for the contact tests.
  using ContactPass = std::function<void(btSoftBody* flap, const BulletCollider& collider,
                                         const btCollisionObjectWrapper& wrap)>;
  // Replaces Bullet's constraint solve of the flap (run after its contact pass); empty: Bullet's
  // own solve (btSoftRigidDynamicsWorld::solveSoftBodiesConstraints).
  using Solver = std::function<void(btSoftBody* flap, btScalar dt)>;

  // `lattice` is the flap's and must outlive the world.
  BulletWorld(const Scene& scene, const FlapLattice& lattice, const BulletWorldOptions& options,
              ContactPass contacts, Solver solve = nullptr);
  ~BulletWorld();
  BulletWorld(const BulletWorld&) = delete;
  BulletWorld& operator=(const BulletWorld&) = delete;

  // A soft body with a node at each x (m) of the lattice's mass, Bullet's node-vs-distance-field
  // contacts (SDF_RS) and collision margin `margin` (m; Bullet's default is 0.25 m). The caller
  // adds its links and settings, then AddFlap().
  std::unique_ptr<btSoftBody> NewFlap(const std::vector<Eigen::Vector3d>& x, double margin);
  // Computes the flap's rest lengths and per-body constants from its nodes now, never again on a
  // flag (setMass() would raise it), and adds it with a collision mask of 0 so that the
  // broadphase makes no soft-rigid pairs of its own. Replaces no flap: RemoveFlap() first.
  btSoftBody* AddFlap(std::unique_ptr<btSoftBody> flap);
  void RemoveFlap();  // takes the flap out of the world and destroys it
  btSoftBody* flap() const { return flap_.get(); }
  btSoftBodyWorldInfo& info();

  // Grasped nodes are fixed nodes (zero inverse mass) that keep their offset to the tip. Grasp
  // releases, then grasps `nodes` but the pinned ones at their offset from `tip` (m); a node out
  // of range throws rb::Error naming `backend`. SetGrasp takes a saved grasp (CheckRestorable).
  void Grasp(const std::vector<int>& nodes, const Eigen::Vector3d& tip, const std::string& backend);
  void SetGrasp(const std::vector<int>& grasped, const std::vector<Eigen::Vector3d>& offsets);
  void Release() { SetGrasp({}, {}); }
  const std::vector<int>& grasped() const { return grasped_; }

  // One environment step of `steps` Bullet steps of `dt` s. The grasped nodes move at the
  // velocity given them, in equal parts of the straight line from where they are to tip + offset
  // (m), and land exactly on each part's end (x += v dt leaves round-off).
  void Step(const Eigen::Vector3d& tip, int steps, double dt);

  TissueState Save() const;      // positions, velocities and grasp; time 0
  double KineticEnergy() const;  // J, of the nodes with mass
  void CopyPositions(std::vector<Eigen::Vector3d>* x) const;  // the flap's nodes, m

 private:
  class OrderedWorld;

  // Pinned and grasped nodes get zero inverse mass, the rest their lattice mass; then the links'
  // constants, which depend on the masses. (m_im is set directly: setMass() would flag a
  // rest-length reset.)
  void SetMasses();

  const FlapLattice* lattice_;

  // Declared in construction order, destroyed in reverse after ~BulletWorld() has taken the
  // bodies out of the world.
  std::unique_ptr<btSoftBodyRigidBodyCollisionConfiguration> config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btBroadphaseInterface> broadphase_;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver_;
  std::unique_ptr<OrderedWorld> world_;
  std::unique_ptr<EllipsoidShape> kidney_shape_;
  std::unique_ptr<btSphereShape> tumour_shape_;
  std::unique_ptr<btRigidBody> kidney_, tumour_;
  std::unique_ptr<btSoftBody> flap_;

  std::vector<int> grasped_;
  std::vector<Eigen::Vector3d> offsets_;  // grasped node minus tip, m
  std::vector<btVector3> start_;          // grasped nodes at the step's start (scratch of Step)
};

}  // namespace rb
