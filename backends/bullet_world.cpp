#include "bullet_world.h"

#include <BulletSoftBody/btSoftBodyRigidBodyCollisionConfiguration.h>
#include <BulletSoftBody/btSoftBodySolvers.h>
#include <BulletSoftBody/btSoftRigidDynamicsWorld.h>
#include <btBulletDynamicsCommon.h>

#include "ellipsoid_shape.h"
#include "retractbench/common/error.h"
#include "retractbench/common/validate.h"

namespace rb {

bool BulletWorldOptions::IsValid(std::string* why) const {
  return valid::Positive(why, "sdf_voxel", sdf_voxel) &&
         valid::InRange(why, "reach", reach, 0.0, 1.0);
}

class BulletWorld::OrderedWorld final : public btSoftRigidDynamicsWorld {
 public:
  OrderedWorld(btCollisionDispatcher* dispatcher, btBroadphaseInterface* broadphase,
               btSequentialImpulseConstraintSolver* solver,
               btSoftBodyRigidBodyCollisionConfiguration* config, ContactPass contacts,
               Solver solve)
      : btSoftRigidDynamicsWorld(dispatcher, broadphase, solver, config),
        contacts_(std::move(contacts)),
        solve_(std::move(solve)) {}

  // `reach` (m) grows the bound's semi-axes.
  void AddCollider(btRigidBody* body, const btVector3& bound_centre, const btVector3& bound_axes,
                   double reach) {
    const btVector3 grown = bound_axes + btVector3(reach, reach, reach);
    colliders_.push_back({body, bound_centre, btVector3(1 / grown.x(), 1 / grown.y(), 1 / grown.z())});
  }

 protected:
  void internalSingleStepSimulation(btScalar dt) override {
    btSoftBodyArray& bodies = getSoftBodyArray();
    // The world's soft-body solver is private; every added body holds the same pointer.
    btSoftBodySolver* solver = bodies.size() ? bodies[0]->getSoftBodySolver() : nullptr;
    if (!solver) return btSoftRigidDynamicsWorld::internalSingleStepSimulation(dt);
    solver->optimize(bodies);
    // Rigid bodies, then every soft body's predictMotion (gravity, x = q + v dt); clears contacts.
    btDiscreteDynamicsWorld::internalSingleStepSimulation(dt);
    for (int b = 0; b < bodies.size(); ++b) {
      for (const BulletCollider& c : colliders_) {
        const btCollisionObjectWrapper wrap(nullptr, c.body->getCollisionShape(), c.body,
                                            c.body->getWorldTransform(), -1, -1);
        contacts_(bodies[b], c, wrap);
      }
      if (solve_) solve_(bodies[b], dt);
    }
    if (!solve_) solveSoftBodiesConstraints(dt);
    solver->updateSoftBodies();
  }

 private:
  std::vector<BulletCollider> colliders_;
  ContactPass contacts_;
  Solver solve_;
};

namespace {

// Friction 1, so that Bullet's contact friction kDF * friction is the bullet backend's kDF (the
// xpbd backend applies its own friction and reads none). Static bodies need no motion state.
std::unique_ptr<btRigidBody> MakeStatic(btCollisionShape* shape, const Eigen::Vector3d& at) {
  btTransform t;
  t.setIdentity();
  t.setOrigin(Bt(at));
  btRigidBody::btRigidBodyConstructionInfo info(0, nullptr, shape);
  info.m_startWorldTransform = t;
  info.m_friction = 1;
  return std::make_unique<btRigidBody>(info);
}

}  // namespace

BulletWorld::BulletWorld(const Scene& scene, const FlapLattice& lattice,
                         const BulletWorldOptions& options, ContactPass contacts, Solver solve)
    : lattice_(&lattice) {
  CheckValid(options, "Bullet world");
  if (!contacts) throw Error("Bullet world: no contact pass");
  config_ = std::make_unique<btSoftBodyRigidBodyCollisionConfiguration>();
  dispatcher_ = std::make_unique<btCollisionDispatcher>(config_.get());
  broadphase_ = std::make_unique<btDbvtBroadphase>();
  solver_ = std::make_unique<btSequentialImpulseConstraintSolver>();
  world_ = std::make_unique<OrderedWorld>(dispatcher_.get(), broadphase_.get(), solver_.get(),
                                          config_.get(), std::move(contacts), std::move(solve));
  const btVector3 gravity(0, 0, -9.81);
  world_->setGravity(gravity);
  btSoftBodyWorldInfo& wi = world_->getWorldInfo();
  wi.m_gravity = gravity;  // what btSoftBody::predictMotion applies
  wi.air_density = 0;      // no aerodynamic forces (Bullet's default is air)
  wi.water_density = 0;
  // The voxel size applies from Reset on.
  wi.m_sparsesdf.Initialize();
  wi.m_sparsesdf.setDefaultVoxelsz(options.sdf_voxel);
  wi.m_sparsesdf.Reset();

  kidney_shape_ = std::make_unique<EllipsoidShape>(Bt(scene.kidney.semi_axes));
  tumour_shape_ = std::make_unique<btSphereShape>(scene.tumour.radius);
  kidney_ = MakeStatic(kidney_shape_.get(), scene.kidney.centre);
  world_->addRigidBody(kidney_.get());
  tumour_ = MakeStatic(tumour_shape_.get(), scene.tumour.centre);
  world_->addRigidBody(tumour_.get());
  const double r = scene.tumour.radius;
  world_->AddCollider(kidney_.get(), Bt(scene.kidney.centre), Bt(scene.kidney.semi_axes),
                      options.reach);
  world_->AddCollider(tumour_.get(), Bt(scene.tumour.centre), btVector3(r, r, r), options.reach);
}

BulletWorld::~BulletWorld() {
  // Bodies leave the world before anything they point at is destroyed.
  RemoveFlap();
  world_->removeRigidBody(kidney_.get());
  world_->removeRigidBody(tumour_.get());
}

btSoftBodyWorldInfo& BulletWorld::info() { return world_->getWorldInfo(); }

std::unique_ptr<btSoftBody> BulletWorld::NewFlap(const std::vector<Eigen::Vector3d>& x,
                                                 double margin) {
  const int n = lattice_->size();
  if (static_cast<int>(x.size()) != n) throw Error("Bullet world: flap positions do not fit the lattice");
  std::vector<btVector3> at(n);
  std::vector<btScalar> m(n);
  for (int i = 0; i < n; ++i) {
    at[i] = Bt(x[i]);
    m[i] = lattice_->mass[i];
  }
  auto flap = std::make_unique<btSoftBody>(&info(), n, at.data(), m.data());
  flap->m_cfg.collisions = btSoftBody::fCollision::SDF_RS;
  flap->getCollisionShape()->setMargin(margin);
  return flap;
}

btSoftBody* BulletWorld::AddFlap(std::unique_ptr<btSoftBody> flap) {
  if (flap_) throw Error("Bullet world: a flap is in the world already");
  flap_ = std::move(flap);
  flap_->updateConstants();
  flap_->m_bUpdateRtCst = false;
  world_->addSoftBody(flap_.get(), btBroadphaseProxy::DefaultFilter, 0);
  return flap_.get();
}

void BulletWorld::RemoveFlap() {
  if (!flap_) return;
  world_->removeSoftBody(flap_.get());
  flap_.reset();
}

void BulletWorld::Grasp(const std::vector<int>& nodes, const Eigen::Vector3d& tip,
                        const std::string& backend) {
  Release();
  for (int i : nodes) {
    if (i < 0 || i >= lattice_->size()) throw Error(backend + ": grasp of a node out of range");
    if (lattice_->is_pinned[i]) continue;
    grasped_.push_back(i);
    offsets_.push_back(Ei(flap_->m_nodes[i].m_x) - tip);
  }
  SetMasses();
}

void BulletWorld::SetGrasp(const std::vector<int>& grasped,
                           const std::vector<Eigen::Vector3d>& offsets) {
  grasped_ = grasped;
  offsets_ = offsets;
  SetMasses();
}

void BulletWorld::Step(const Eigen::Vector3d& tip, int steps, double dt) {
  start_.resize(grasped_.size());
  for (size_t k = 0; k < grasped_.size(); ++k) start_[k] = flap_->m_nodes[grasped_[k]].m_x;
  const auto goal = [&](size_t k, double f) {
    return start_[k] + (Bt(tip + offsets_[k]) - start_[k]) * f;
  };
  for (int s = 1; s <= steps; ++s) {
    const double f = double(s) / steps;
    for (size_t k = 0; k < grasped_.size(); ++k) {
      btSoftBody::Node& n = flap_->m_nodes[grasped_[k]];
      n.m_v = (goal(k, f) - n.m_x) / dt;
    }
    world_->stepSimulation(dt, 0);
    for (size_t k = 0; k < grasped_.size(); ++k) flap_->m_nodes[grasped_[k]].m_x = goal(k, f);
  }
}

void BulletWorld::SetMasses() {
  const FlapLattice& L = *lattice_;
  for (int i = 0; i < L.size(); ++i) flap_->m_nodes[i].m_im = L.is_pinned[i] ? 0 : 1.0 / L.mass[i];
  for (int i : grasped_) flap_->m_nodes[i].m_im = 0;
  flap_->updateLinkConstants();
}

TissueState BulletWorld::Save() const {
  TissueState s;
  CopyPositions(&s.x);
  s.v.resize(flap_->m_nodes.size());
  for (int i = 0; i < flap_->m_nodes.size(); ++i) s.v[i] = Ei(flap_->m_nodes[i].m_v);
  s.grasped = grasped_;
  s.offsets = offsets_;
  return s;
}

double BulletWorld::KineticEnergy() const {
  double e = 0;
  for (int i = 0; i < flap_->m_nodes.size(); ++i) {
    const btSoftBody::Node& n = flap_->m_nodes[i];
    if (n.m_im > 0) e += 0.5 / n.m_im * n.m_v.length2();
  }
  return e;
}

void BulletWorld::CopyPositions(std::vector<Eigen::Vector3d>* x) const {
  x->resize(flap_->m_nodes.size());
  for (int i = 0; i < flap_->m_nodes.size(); ++i) (*x)[i] = Ei(flap_->m_nodes[i].m_x);
}

}  // namespace rb
