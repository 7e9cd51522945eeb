#include "xpbd/xpbd_tissue.h"

#include <BulletCollision/CollisionShapes/btConvexInternalShape.h>
#include <BulletSoftBody/btSoftBody.h>
#include <BulletSoftBody/btSoftBodyRigidBodyCollisionConfiguration.h>
#include <BulletSoftBody/btSoftBodyInternals.h>
#include <BulletSoftBody/btSoftBodySolvers.h>
#include <BulletSoftBody/btSoftRigidDynamicsWorld.h>
#include <btBulletDynamicsCommon.h>

#include <chrono>
#include <functional>

#include "ellipsoid_shape.h"
#include "xpbd/substep_loops.h"
#include "xpbd/xpbd_sheet.h"
#include "retractbench/backends/sheet_elasticity.h"
#include "retractbench/common/error.h"

namespace rb {

std::vector<ParameterSpec> XpbdParameterSpecs() {
  return {
      // Hand-set defaults: a soft silicone of E = 70 kPa, nu = 0.47, t = 3 mm (Ecoflex 00-30-like,
      // unverified datasheet values; docs/calibration.md): E t = 210 N/m,
      // D = E t^3 / (12 (1 - nu^2)) = 2.0e-4 N*m.
      {"stretch_stiffness", "N/m", 1, 5000, 210, true, false,
       "XPBD spring constant of an interior structural link (membrane stiffness ~ E*t); border "
       "links get half"},
      {"shear_stiffness", "N/m", 0, 5000, 70, true, false, "XPBD spring constant of the diagonal links"},
      {"plate_bending", "N*m", 0, 1e-2, 2.0e-4, true, false,
       "flexural rigidity D of the plate-bending hinges (sheet_elasticity.h)"},
      {"friction", "1", 0.0, 1.5, 0.5, true, false,
       "friction against kidney and tumour: a contact removes a node's sliding up to friction "
       "times its normal correction (position-based Coulomb)"},
      {"damping", "1", 0.0, 0.99, 0.05, false, false,
       "kDP, velocity damping per collision step (dt-dependent; fixed, not calibrated)"},
      {"nodes_x", "1", 5, 101, 21, false, true, "lattice nodes along the flap's x extent"},
      {"nodes_y", "1", 5, 101, 21, false, true, "lattice nodes along the flap's y extent"},
      {"step_s", "s", 1e-3, 0.1, 1.0 / 60, false, false, "simulated time per environment step"},
      {"substeps", "1", 1, 20, 1, false, true, "collision steps (Bullet's contact detection, then our XPBD solve) per environment step"},
      {"xpbd_substeps", "1", 1, 200, 8, false, true,
       "XPBD substeps per collision step (Macklin et al. 2019); contacts are found once per collision step"},
      {"xpbd_iterations", "1", 1, 200, 1, false, true,
       "Gauss-Seidel sweeps per XPBD substep (alternating direction) of membrane, bending and contacts"},
      {"margin_mm", "mm", 0.1, 5.0, 2.0, false, false,
       "soft-body collision margin: half the 3 mm flap plus 0.5 mm"},
      {"sdf_voxel_mm", "mm", 0.5, 10.0, 2.0, false, false, "sparse signed-distance voxel size"},
      {"settle_max_s", "s", 0.1, 30.0, 4.0, false, false, "longest simulated time for settling"},
  };
}

namespace {

// The classic world with its soft-rigid collision detection replaced by the same node-vs-distance-
// field test (btSoftBody::checkContact, the test of Bullet's SDF_RS model) run over the nodes in
// index order and the colliders in a fixed order. Three reasons:
//  * determinism: Bullet walks the flap's node tree to find contacts, and that tree's shape
//    depends on the body's history; contacts are solved sequentially, so a restored body (fresh
//    tree) would drift from the original in the last bits;
//  * speed: an analytic bound skips the distance-field lookup for nodes that cannot touch, and
//    the contacts go straight to our solve instead of into Bullet's RContacts (whose impulse
//    matrices and Jacobian buffers, unused by our solve, cost 18% of a step);
//  * pinned and grasped nodes need none (our solve moves only dynamic nodes).
// Otherwise this is btSoftRigidDynamicsWorld::internalSingleStepSimulation; the flap is added
// with a collision mask of 0 so that Bullet's broadphase makes no soft-rigid pairs of its own.
class OrderedSoftRigidWorld final : public btSoftRigidDynamicsWorld {
 public:
  struct Collider {
    btRigidBody* body;
    std::function<bool(const btVector3&)> may_touch;  // false only if certainly out of reach
  };
  struct Contact {
    int node = 0;
    btSoftBody::sCti cti;  // normal out of the collider; plane normal . x + offset = 0
  };
  using btSoftRigidDynamicsWorld::btSoftRigidDynamicsWorld;
  void AddCollider(Collider c) { colliders_.push_back(std::move(c)); }
  // Contacts are made for nodes within this distance (m) of a collider's surface (the body's
  // own margin only sets where the solve puts the contact plane).
  void SetDetectionMargin(double m) { detection_margin_ = m; }
  // Replaces Bullet's constraint solve of each soft body; runs after the contacts are found,
  // with them.
  using Solver = std::function<void(btSoftBody*, const std::vector<Contact>&, btScalar)>;
  void SetSolver(Solver f) { solve_ = std::move(f); }

 protected:
  void internalSingleStepSimulation(btScalar dt) override {
    // The world's solver is private; every added body holds the same pointer.
    btSoftBodySolver* solver =
        getSoftBodyArray().size() ? getSoftBodyArray()[0]->getSoftBodySolver() : nullptr;
    if (!solver) return btSoftRigidDynamicsWorld::internalSingleStepSimulation(dt);
    solver->optimize(getSoftBodyArray());
    btDiscreteDynamicsWorld::internalSingleStepSimulation(dt);  // predicts motion, clears contacts
    for (int b = 0; b < getSoftBodyArray().size(); ++b) {
      btSoftBody* body = getSoftBodyArray()[b];
      contacts_.clear();
      for (const Collider& c : colliders_) {
        const btCollisionObjectWrapper wrap(nullptr, c.body->getCollisionShape(), c.body,
                                            c.body->getWorldTransform(), -1, -1);
        Contact contact;
        for (int i = 0; i < body->m_nodes.size(); ++i) {
          const btSoftBody::Node& n = body->m_nodes[i];
          if (n.m_im <= 0 || !c.may_touch(n.m_x)) continue;
          if (body->checkContact(&wrap, n.m_x, detection_margin_, contact.cti)) {
            contact.node = i;
            contacts_.push_back(contact);
          }
        }
      }
      solve_(body, contacts_, dt);
    }
    solver->updateSoftBodies();
  }

 private:
  std::vector<Collider> colliders_;
  double detection_margin_ = 0;
  std::vector<Contact> contacts_;
  Solver solve_;
};

btVector3 Bt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
Eigen::Vector3d Ei(const btVector3& v) { return {v.x(), v.y(), v.z()}; }

class XpbdTissue final : public TissueBackend {
 public:
  XpbdTissue(const Scene& scene, const Parameters& params, const XpbdOptions& options)
      : scene_(scene),
        params_(params),
        lattice_(MakeFlapLattice(scene, params.GetInt("nodes_x"), params.GetInt("nodes_y"))),
        substeps_(params.GetInt("substeps")),
        dt_(params.Get("step_s") / substeps_),
        xpbd_substeps_(params.GetInt("xpbd_substeps")),
        xpbd_iterations_(params.GetInt("xpbd_iterations")),
        friction_(params.Get("friction")),
        springs_(MakeSheetSprings(lattice_, params.Get("stretch_stiffness"), params.Get("shear_stiffness"))),
        hinges_(MakeBendingHinges(lattice_)),
        sheet_(springs_, hinges_, lattice_.size(), params.Get("plate_bending"), options.kernels) {
    TissueState initial;
    initial.x = lattice_.draped;
    initial.v.assign(lattice_.size(), Eigen::Vector3d::Zero());
    BuildWorld();
    BuildBody(initial);
  }

  ~XpbdTissue() override { Teardown(); }

  std::string name() const override { return "xpbd"; }
  const FlapLattice& lattice() const override { return lattice_; }
  const Parameters& parameters() const override { return params_; }
  double step_duration() const override { return dt_ * substeps_; }

  SettleReport Settle() override {
    const auto t0 = std::chrono::steady_clock::now();
    SettleReport r;
    const int max_steps = static_cast<int>(params_.Get("settle_max_s") / step_duration());
    // Rest: at least one simulated second, then half the rest bound for 30 consecutive steps
    // (the margin keeps the jitter of a restored rest state below the bound).
    const double ke_rest = 0.5 * RestKineticEnergyBound(lattice_);
    const int min_steps = static_cast<int>(1.0 / step_duration());
    int quiet = 0;
    Eigen::Vector3d no_tip = Eigen::Vector3d::Zero();
    for (r.steps = 0; r.steps < max_steps && quiet < 30; ++r.steps) {
      Step(no_tip);
      quiet = (r.steps >= min_steps && KineticEnergy() < ke_rest) ? quiet + 1 : 0;
    }
    r.simulated_s = r.steps * step_duration();
    r.kinetic_energy = KineticEnergy();
    r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rest_ = Save();
    rest_.v.assign(lattice_.size(), Eigen::Vector3d::Zero());
    rest_.time = 0;
    Restore(rest_);
    return r;
  }

  const TissueState& rest_state() const override { return rest_; }

  TissueState Save() const override {
    TissueState s;
    s.x.resize(lattice_.size());
    s.v.resize(lattice_.size());
    for (int i = 0; i < lattice_.size(); ++i) {
      s.x[i] = Ei(body_->m_nodes[i].m_x);
      s.v[i] = Ei(body_->m_nodes[i].m_v);
    }
    s.grasped = grasped_;
    s.offsets = offsets_;
    s.time = time_;
    return s;
  }

  // Rebuilding the soft body (well under a millisecond) rather than patching its node arrays makes
  // a restored state bit-identical to the saved one: the body's bounding-volume tree and contact
  // order depend on its history. The world, its rigid bodies and the sparse distance field stay:
  // the field's cells are exact functions of the (static) shapes, so keeping them changes no
  // number and saves recomputing them every episode.
  void Restore(const TissueState& s) override {
    CheckRestorable(s, lattice_, "xpbd");
    world_->removeSoftBody(body_.get());
    body_.reset();
    BuildBody(s);
  }

  void Grasp(const std::vector<int>& nodes, const Eigen::Vector3d& tip) override {
    Release();
    for (int i : nodes) {
      if (i < 0 || i >= lattice_.size()) throw Error("xpbd: grasp of a node out of range");
      if (lattice_.is_pinned[i]) continue;
      grasped_.push_back(i);
      offsets_.push_back(Ei(body_->m_nodes[i].m_x) - tip);
    }
    ApplyGraspMasses();
  }

  void Release() override {
    grasped_.clear();
    offsets_.clear();
    ApplyGraspMasses();
  }

  const std::vector<int>& grasped() const override { return grasped_; }

  void Step(const Eigen::Vector3d& tip) override {
    // The grasped nodes follow a straight line from where they are to tip + offset.
    std::vector<btVector3> start(grasped_.size());
    for (size_t k = 0; k < grasped_.size(); ++k) start[k] = body_->m_nodes[grasped_[k]].m_x;
    for (int s = 1; s <= substeps_; ++s) {
      const double f = double(s) / substeps_;
      for (size_t k = 0; k < grasped_.size(); ++k) {
        btSoftBody::Node& n = body_->m_nodes[grasped_[k]];
        const btVector3 goal = start[k] + (Bt(tip + offsets_[k]) - start[k]) * f;
        n.m_v = (goal - n.m_x) / dt_;
      }
      world_->stepSimulation(dt_, 0);
      // Kinematic nodes land exactly on their goal; remove the round-off of x += v*dt.
      for (size_t k = 0; k < grasped_.size(); ++k) {
        body_->m_nodes[grasped_[k]].m_x = start[k] + (Bt(tip + offsets_[k]) - start[k]) * f;
      }
    }
    time_ += step_duration();
    Refresh();
  }

  const std::vector<Eigen::Vector3d>& positions() const override { return x_; }

  double KineticEnergy() const override {
    double e = 0;
    for (int i = 0; i < lattice_.size(); ++i) {
      const btSoftBody::Node& n = body_->m_nodes[i];
      if (n.m_im > 0) e += 0.5 / n.m_im * n.m_v.length2();
    }
    return e;
  }

 private:
  void BuildWorld() {
    config_ = std::make_unique<btSoftBodyRigidBodyCollisionConfiguration>();
    dispatcher_ = std::make_unique<btCollisionDispatcher>(config_.get());
    broadphase_ = std::make_unique<btDbvtBroadphase>();
    solver_ = std::make_unique<btSequentialImpulseConstraintSolver>();
    world_ = std::make_unique<OrderedSoftRigidWorld>(dispatcher_.get(), broadphase_.get(),
                                                        solver_.get(), config_.get());
    world_->setGravity(btVector3(0, 0, -9.81));
    btSoftBodyWorldInfo& wi = world_->getWorldInfo();
    wi.m_gravity = btVector3(0, 0, -9.81);
    // The soft-body collision pipeline finds its rigid partners through these two; left unset,
    // the flap falls through everything.
    wi.m_broadphase = broadphase_.get();
    wi.m_dispatcher = dispatcher_.get();
    wi.air_density = 0;
    wi.water_density = 0;
    wi.m_sparsesdf.Initialize();
    // Bullet's default voxels (0.25 m, set by Initialize) let the flap sink through the kidney.
    wi.m_sparsesdf.setDefaultVoxelsz(params_.Get("sdf_voxel_mm") * 1e-3);
    wi.m_sparsesdf.Reset();

    // The colliders' friction is Bullet's bookkeeping only: Solve() applies `friction` itself.
    const double friction = params_.Get("friction");
    kidney_shape_ = std::make_unique<EllipsoidShape>(Bt(scene_.kidney.semi_axes));
    tumour_shape_ = std::make_unique<btSphereShape>(scene_.tumour.radius);
    kidney_ = MakeStatic(kidney_shape_.get(), scene_.kidney.centre, friction);
    tumour_ = MakeStatic(tumour_shape_.get(), scene_.tumour.centre, friction);
    // Contacts are found at the predicted positions, once per step. Nodes up to twice the margin
    // away get one too (its plane still at the margin; Solve() only acts below it): with the
    // margin alone, a node predicted just outside found no contact, the elastic pull took it
    // inside within the step, and it left again the next, flip-flopping at 30 mm/s.
    const double margin = params_.Get("margin_mm") * 1e-3;
    world_->SetDetectionMargin(2 * margin);
    detection_extra_ = margin;
    // Conservative reach tests: a node farther than the reach from an ellipsoid lies outside the
    // ellipsoid grown by that distance on every axis; likewise for the sphere.
    const double reach = 2 * margin * 1.01;
    const Eigen::Vector3d kc = scene_.kidney.centre;
    const Eigen::Vector3d ka = scene_.kidney.semi_axes.array() + reach;
    const Eigen::Vector3d tc = scene_.tumour.centre;
    const double tr = scene_.tumour.radius + reach;
    world_->AddCollider({kidney_.get(), [kc, ka](const btVector3& p) {
                           return (Ei(p) - kc).cwiseQuotient(ka).squaredNorm() <= 1.0;
                         }});
    world_->AddCollider({tumour_.get(), [tc, tr](const btVector3& p) {
                           return (Ei(p) - tc).squaredNorm() <= tr * tr;
                         }});
    world_->SetSolver([this](btSoftBody* body, const std::vector<OrderedSoftRigidWorld::Contact>& contacts,
                             btScalar dt) { Solve(body, contacts, dt); });
  }

  // The step's constraint solve, with the contacts Bullet found at the predicted positions:
  // `xpbd_substeps` XPBD substeps, each of `xpbd_iterations` Gauss-Seidel sweeps of the flap's
  // elasticity (XpbdSheet: membrane springs and bending hinges) and then of the contacts, and
  // finally the last substep's velocity times (1 - kDP) as Bullet's own solve ends. Bullet's links are not used (their kLST stiffness has no unit and depends on
  // iterations; two-hop links hang like cloth: docs/backends.md), nor its contact pass
  // (PSolve_RContacts): that resets a node's normal motion to the step's start and adds back a
  // kKHR share of the depth it finds, so against the stiff XPBD pull a resting node crept
  // outward ~0.02 mm per step until its predicted position left the margin, found no contact and
  // fell 0.15 mm in one step (rest jitter of 50-90 mm/s). Bullet still integrates, finds the
  // contacts (signed-distance field, margin, normal) and holds the state.
  void Solve(btSoftBody* body, const std::vector<OrderedSoftRigidWorld::Contact>& found, btScalar dt) {
    const int n = lattice_.size();
    pass_x_.resize(n);
    pass_q_.resize(n);
    pass_w_.resize(n);
    for (int i = 0; i < n; ++i) {
      pass_x_[i] = Ei(body->m_nodes[i].m_x);
      pass_q_[i] = Ei(body->m_nodes[i].m_q);
      pass_w_[i] = body->m_nodes[i].m_im;
    }
    contacts_.clear();
    for (const OrderedSoftRigidWorld::Contact& c : found) {
      // Bullet's plane is the surface grown by the detection margin; move it to the margin.
      Contact contact{c.node, Ei(c.cti.m_normal), c.cti.m_offset + detection_extra_};
      // A node that began the step below its plane is lifted onto it, start and all, so that
      // removing old penetration does not become outward speed (Macklin et al. 2014,
      // pre-stabilisation): otherwise a node pushed out overshot and came back the next step.
      const double start_depth = -(contact.normal.dot(pass_q_[contact.node]) + contact.offset);
      if (start_depth > 0) {
        pass_q_[contact.node] += start_depth * contact.normal;
        pass_x_[contact.node] += start_depth * contact.normal;
      }
      contacts_.push_back(contact);
    }
    // Substeps (Macklin et al., "Small steps in physics simulation", SCA 2019): the step is cut
    // into xpbd_substeps, each predicting from its own velocity and projecting xpbd_iterations
    // sweeps. Bullet's prediction x = q + (v + g dt) dt is redone in parts: the kinematic nodes
    // (pinned, grasped) move in equal parts along their straight line to Bullet's prediction.
    const double h = dt / xpbd_substeps_;
    const Eigen::Vector3d g = Ei(body->m_worldInfo->m_gravity);
    pass_goal_ = pass_x_;
    pass_v_.resize(n);
    for (int i = 0; i < n; ++i) {
      pass_v_[i] = pass_w_[i] > 0 ? Eigen::Vector3d(Ei(body->m_nodes[i].m_v) - g * dt) : Eigen::Vector3d::Zero();
      pass_x_[i] = pass_q_[i];
    }
    if (h != prepared_h_ || pass_w_ != prepared_w_) {
      sheet_.Prepare(h, pass_w_);
      prepared_h_ = h;
      prepared_w_ = pass_w_;
    }
    // The substep loops run over flat arrays (substep_loops.h): which nodes are dynamic, and g h,
    // per element. They also update the kinematic nodes' pass_v_, which nothing reads (the copy
    // back below skips those nodes).
    pass_dynamic_.resize(3 * n);
    pass_gh_.resize(3 * n);
    pass_start_.resize(n);
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) {
        pass_dynamic_[3 * i + k] = pass_w_[i] > 0 ? 1.0 : 0.0;
        pass_gh_[3 * i + k] = g[k] * h;
      }
    }
    double* x = pass_x_.data()->data();
    double* v = pass_v_.data()->data();
    double* start = pass_start_.data()->data();
    for (int sub = 1; sub <= xpbd_substeps_; ++sub) {
      const double f = double(sub) / xpbd_substeps_;
      PredictSubstep(sheet_.kernels(), 3 * n, pass_dynamic_.data(), pass_gh_.data(), h, pass_q_.data()->data(),
                     pass_goal_.data()->data(), f, start, v, x);
      sheet_.BeginStep();
      for (int it = 0; it < xpbd_iterations_; ++it) {
        // The normals, refreshed every fourth sweep (and every substep): held for a whole step of
        // 16 sweeps, a flap folded by a hard drag kept ringing at ~1e-6 J after release (the
        // Gauss-Newton constraint is not conservative).
        if (it % 4 == 0) sheet_.UpdateNormals(pass_x_);
        // Alternating direction within a substep only: alternating it from one substep to the
        // next (one sweep each) made the flap ring and blow up in the stiff membrane's modes.
        sheet_.Sweep(&pass_x_, it % 2 == 1);
        ProjectContacts();
      }
      SubstepVelocities(sheet_.kernels(), 3 * n, x, start, h, v);
    }
    const double keep = 1 - body->m_cfg.kDP;
    for (int i = 0; i < n; ++i) {
      btSoftBody::Node& node = body->m_nodes[i];
      if (node.m_im <= 0) continue;
      node.m_x = Bt(pass_x_[i]);
      node.m_v = Bt(pass_v_[i] * keep);
      node.m_f.setZero();
    }
  }

  // Position-based contact (Macklin et al., "Unified particle physics for real-time
  // applications", SIGGRAPH 2014, sec. 6): a node below its contact plane (the collider's
  // surface grown by the margin) is put back on it, and its tangential motion this step is
  // removed up to friction times that correction (all of it inside the friction cone): its
  // tangential motion since the substep's start.
  void ProjectContacts() {
    for (const Contact& c : contacts_) {
      Eigen::Vector3d& x = pass_x_[c.node];
      const double depth = -(c.normal.dot(x) + c.offset);
      if (depth <= 0) continue;
      x += depth * c.normal;
      Eigen::Vector3d slide = x - pass_start_[c.node];
      slide -= slide.dot(c.normal) * c.normal;
      const double length = slide.norm();
      const double limit = friction_ * depth;
      x -= length <= limit ? slide : Eigen::Vector3d(slide * (limit / length));
    }
  }

  void BuildBody(const TissueState& s) {
    btSoftBodyWorldInfo& wi = world_->getWorldInfo();
    const int n = lattice_.size();
    std::vector<btVector3> x(n);
    std::vector<btScalar> m(n);
    for (int i = 0; i < n; ++i) {
      x[i] = Bt(s.x[i]);
      m[i] = lattice_.mass[i];
    }
    body_ = std::make_unique<btSoftBody>(&wi, n, x.data(), m.data());
    // No faces: contacts are node-vs-distance-field (SDF_RS) and the elastic pass has its own
    // normals, so Bullet's face normals, areas and face tree would be work for nothing.
    for (int i : lattice_.pinned) body_->m_nodes[i].m_im = 0;

    btSoftBody::Config& cfg = body_->m_cfg;
    cfg.kDP = params_.Get("damping");  // read by Solve(); Bullet's own solve does not run
    cfg.collisions = btSoftBody::fCollision::SDF_RS;
    body_->getCollisionShape()->setMargin(params_.Get("margin_mm") * 1e-3);

    // With no links, updateConstants() only refreshes Bullet's per-body constants; run it once
    // now so that it does not run later on a flag.
    body_->updateConstants();
    body_->m_bUpdateRtCst = false;

    for (int i = 0; i < n; ++i) {
      body_->m_nodes[i].m_v = Bt(s.v[i]);
      body_->m_nodes[i].m_q = body_->m_nodes[i].m_x;
    }
    world_->addSoftBody(body_.get(), btBroadphaseProxy::DefaultFilter, 0);

    grasped_ = s.grasped;
    offsets_ = s.offsets;
    time_ = s.time;
    ApplyGraspMasses();
    Refresh();
  }

  std::unique_ptr<btRigidBody> MakeStatic(btCollisionShape* shape, const Eigen::Vector3d& at,
                                          double friction) {
    btTransform t;
    t.setIdentity();
    t.setOrigin(Bt(at));
    motion_states_.push_back(std::make_unique<btDefaultMotionState>(t));
    btRigidBody::btRigidBodyConstructionInfo info(0, motion_states_.back().get(), shape);
    info.m_startWorldTransform = t;
    info.m_friction = friction;
    auto body = std::make_unique<btRigidBody>(info);
    world_->addRigidBody(body.get());
    return body;
  }

  // Pinned and grasped nodes get zero inverse mass; the rest their lattice mass. Set m_im
  // directly: setMass() would flag a rest-length reset.
  void ApplyGraspMasses() {
    for (int i = 0; i < lattice_.size(); ++i) {
      body_->m_nodes[i].m_im = lattice_.is_pinned[i] ? 0 : 1.0 / lattice_.mass[i];
    }
    for (int i : grasped_) body_->m_nodes[i].m_im = 0;
    body_->updateLinkConstants();
  }

  void Refresh() {
    x_.resize(lattice_.size());
    for (int i = 0; i < lattice_.size(); ++i) x_[i] = Ei(body_->m_nodes[i].m_x);
  }

  void Teardown() {
    if (world_ && body_) world_->removeSoftBody(body_.get());
    if (world_ && kidney_) world_->removeRigidBody(kidney_.get());
    if (world_ && tumour_) world_->removeRigidBody(tumour_.get());
    body_.reset();
    kidney_.reset();
    tumour_.reset();
    world_.reset();
    motion_states_.clear();
    solver_.reset();
    broadphase_.reset();
    dispatcher_.reset();
    config_.reset();
  }

  Scene scene_;
  Parameters params_;
  FlapLattice lattice_;
  int substeps_;
  double dt_;
  int xpbd_substeps_;
  int xpbd_iterations_;
  double friction_;
  double detection_extra_ = 0;  // m: detection margin minus the body's margin
  std::vector<SheetSpring> springs_;
  std::vector<BendingHinge> hinges_;
  XpbdSheet sheet_;
  double prepared_h_ = 0;            // the substep and inverse masses sheet_ is prepared for
  std::vector<double> prepared_w_;
  // Scratch of the elastic pass (no allocation per step).
  std::vector<Eigen::Vector3d> pass_x_;
  std::vector<double> pass_w_;
  struct Contact {
    int node = 0;
    Eigen::Vector3d normal;  // out of the collider
    double offset = 0;       // m: the plane normal . x + offset = 0 is the surface grown by the margin
  };
  std::vector<Contact> contacts_;
  std::vector<Eigen::Vector3d> pass_q_;  // positions at the step's start
  std::vector<Eigen::Vector3d> pass_goal_, pass_v_, pass_start_;  // Bullet's prediction; substep
  std::vector<double> pass_dynamic_, pass_gh_;  // per element: 1 if the node is dynamic; g h (m/s)

  std::unique_ptr<btSoftBodyRigidBodyCollisionConfiguration> config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btBroadphaseInterface> broadphase_;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver_;
  std::unique_ptr<OrderedSoftRigidWorld> world_;
  std::unique_ptr<EllipsoidShape> kidney_shape_;
  std::unique_ptr<btSphereShape> tumour_shape_;
  std::vector<std::unique_ptr<btDefaultMotionState>> motion_states_;
  std::unique_ptr<btRigidBody> kidney_, tumour_;
  std::unique_ptr<btSoftBody> body_;

  std::vector<int> grasped_;
  std::vector<Eigen::Vector3d> offsets_;
  double time_ = 0;
  std::vector<Eigen::Vector3d> x_;
  TissueState rest_;
};

}  // namespace

std::unique_ptr<TissueBackend> MakeXpbdTissue(const Scene& scene, const Parameters& parameters) {
  return MakeXpbdTissue(scene, parameters, XpbdOptions{});
}

std::unique_ptr<TissueBackend> MakeXpbdTissue(const Scene& scene, const Parameters& parameters,
                                                const XpbdOptions& options) {
  return std::make_unique<XpbdTissue>(scene, parameters, options);
}

}  // namespace rb
