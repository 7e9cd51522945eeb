#include "bullet/soft_body_tissue.h"

#include <BulletSoftBody/btSoftBody.h>
#include <BulletSoftBody/btSoftBodyRigidBodyCollisionConfiguration.h>
#include <btBulletDynamicsCommon.h>

#include <chrono>

#include "ellipsoid_shape.h"
#include "bullet/ordered_soft_world.h"
#include "retractbench/common/error.h"

namespace rb {

std::vector<ParameterSpec> BulletParameterSpecs() {
  // Hand-set, not fitted (data/calibration/bullet.yaml says so until `calibrate` replaces them).
  // kLST is the share of a link's length error that one pass of Bullet's link solver removes, so
  // the sheet's stiffness depends on it, on bullet_steps and piterations, and on the lattice: it
  // has no unit and no conversion from a Young's modulus (docs/backends.md).
  return {
      {"klst_stretch", "1", 1e-3, 1, 0.5, true, false,
       "kLST of the material on the structural links (Bullet's linear stiffness coefficient: the "
       "share of a link's length error removed per solver pass)"},
      {"klst_shear", "1", 1e-3, 1, 0.5, true, false, "kLST of the material on the diagonal links"},
      {"klst_bend", "1", 1e-3, 1, 0.1, true, false,
       "kLST of the material on the bending links of btSoftBody::generateBendingConstraints(2) "
       "(every pair of nodes two links apart)"},
      {"kdf", "1", 1e-3, 1, 0.05, true, false,
       "kDF, Bullet's dynamic friction coefficient against kidney and tumour (whose own friction "
       "is 1): a sliding contact removes this share of a node's tangential motion per pass; "
       "below kDF times the normal motion the node sticks"},
      {"kdp", "1", 0, 0.5, 0.01, false, false,
       "kDP, Bullet's damping: every Bullet step ends with v = (x - x_start) / dt * (1 - kDP) "
       "(so its effect per second grows with bullet_steps)"},
      {"kkhr", "1", 0, 1, 0, false, false,
       "kKHR, Bullet's contact hardness against static colliders: the share of a node's depth "
       "below the margin that a contact pushes back per pass (0: resting nodes stay still; "
       "above 0 they creep out to where contact is lost and fall back, docs/backends.md)"},
      {"piterations", "1", 1, 50, 1, false, true,
       "piterations, Bullet's position-solver passes (links, then contacts) per Bullet step; "
       "above 1 resting nodes may creep (with stiffer links they did, docs/backends.md)"},
      {"bullet_steps", "1", 1, 64, 4, false, true,
       "Bullet steps per environment step, each stepSimulation(step_s / bullet_steps, 0); the "
       "links' stiffness depends on it (not named substeps: calibrate resets a parameter of "
       "that name to the fewest a stability check accepts)"},
      {"margin_mm", "mm", 0.1, 5.0, 1.5, false, false,
       "collision margin of the soft body: nodes rest this far from kidney and tumour (half the "
       "flap's thickness puts its faces on them)"},
      {"sdf_voxel_mm", "mm", 0.5, 10.0, 2.0, false, false,
       "voxel size of Bullet's sparse signed-distance field of kidney and tumour"},
      {"nodes_x", "1", 5, 101, 21, false, true, "lattice nodes along the flap's x extent"},
      {"nodes_y", "1", 5, 101, 21, false, true, "lattice nodes along the flap's y extent"},
      {"step_s", "s", 1e-3, 0.1, 1.0 / 240, false, false, "simulated time per environment step"},
      {"settle_max_s", "s", 0.1, 30.0, 4.0, false, false, "longest simulated time for settling"},
  };
}

namespace {

btVector3 Bt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
Eigen::Vector3d Ei(const btVector3& v) { return {v.x(), v.y(), v.z()}; }

class SoftBodyTissue final : public TissueBackend {
 public:
  SoftBodyTissue(const Scene& scene, const Parameters& params)
      : params_(params),
        lattice_(MakeFlapLattice(scene, params.GetInt("nodes_x"), params.GetInt("nodes_y"))),
        bullet_steps_(params.GetInt("bullet_steps")),
        dt_(params.Get("step_s") / bullet_steps_) {
    BuildWorld(scene);
    BuildBody();
    TissueState initial;
    initial.x = lattice_.draped;
    initial.v.assign(lattice_.size(), Eigen::Vector3d::Zero());
    Restore(initial);
  }

  ~SoftBodyTissue() override {
    // Bodies leave the world before anything they point at is destroyed.
    world_->removeSoftBody(body_.get());
    world_->removeRigidBody(kidney_.get());
    world_->removeRigidBody(tumour_.get());
  }

  std::string name() const override { return "bullet"; }
  const FlapLattice& lattice() const override { return lattice_; }
  const Parameters& parameters() const override { return params_; }
  double step_duration() const override { return dt_ * bullet_steps_; }

  SettleReport Settle() override {
    const auto t0 = std::chrono::steady_clock::now();
    SettleReport r;
    const int max_steps = static_cast<int>(params_.Get("settle_max_s") / step_duration());
    // Rest: at least one simulated second, then 30 consecutive steps with the free nodes' RMS
    // speed below 2 um/s (a millionth of the rest bound's energy). Bullet's contacts hold resting
    // nodes exactly, so the flap gets there (in about 1.7 s from the draped guess); stopping at the
    // task's bound (2 mm/s) left a slow sag of ~17 um per 200 steps in the remembered rest shape.
    const double ke_rest = 1e-6 * RestKineticEnergyBound(lattice_);
    const int min_steps = static_cast<int>(1.0 / step_duration());
    int quiet = 0;
    const Eigen::Vector3d no_tip = Eigen::Vector3d::Zero();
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
    s.x = x_;
    s.v.resize(lattice_.size());
    for (int i = 0; i < lattice_.size(); ++i) s.v[i] = Ei(body_->m_nodes[i].m_v);
    s.grasped = grasped_;
    s.offsets = offsets_;
    s.time = time_;
    return s;
  }

  // A node's position and velocity are the whole of its state between Bullet steps:
  // predictMotion sets m_q = m_x and rebuilds every contact, the links' per-step constants and the
  // node tree's boxes from them. The tree's shape keeps its history, but no number depends on it
  // (contacts are made in node order, OrderedSoftRigidWorld), and the sparse distance field's
  // cells are exact functions of the static shapes, so keeping both changes no bit.
  void Restore(const TissueState& s) override {
    CheckRestorable(s, lattice_, "bullet");
    for (int i = 0; i < lattice_.size(); ++i) {
      btSoftBody::Node& n = body_->m_nodes[i];
      n.m_x = n.m_q = Bt(s.x[i]);
      n.m_v = Bt(s.v[i]);
      n.m_f.setZero();
    }
    grasped_ = s.grasped;
    offsets_ = s.offsets;
    time_ = s.time;
    ApplyMasses();
    Refresh();
  }

  void Grasp(const std::vector<int>& nodes, const Eigen::Vector3d& tip) override {
    Release();
    for (int i : nodes) {
      if (i < 0 || i >= lattice_.size()) throw Error("bullet: grasp of a node out of range");
      if (lattice_.is_pinned[i]) continue;
      grasped_.push_back(i);
      offsets_.push_back(x_[i] - tip);
    }
    ApplyMasses();
  }

  void Release() override {
    grasped_.clear();
    offsets_.clear();
    ApplyMasses();
  }

  const std::vector<int>& grasped() const override { return grasped_; }

  // The grasped nodes are Bullet's fixed nodes moving at the velocity we give them: predictMotion
  // moves a zero-mass node by v dt, and neither links nor contacts move it. Each Bullet step
  // takes them an equal part of the straight line to tip + offset.
  void Step(const Eigen::Vector3d& tip) override {
    start_.resize(grasped_.size());
    for (size_t k = 0; k < grasped_.size(); ++k) start_[k] = body_->m_nodes[grasped_[k]].m_x;
    for (int s = 1; s <= bullet_steps_; ++s) {
      const double f = double(s) / bullet_steps_;
      for (size_t k = 0; k < grasped_.size(); ++k) {
        btSoftBody::Node& n = body_->m_nodes[grasped_[k]];
        n.m_v = (Goal(k, tip, f) - n.m_x) / dt_;
      }
      world_->stepSimulation(dt_, 0);
      // Land exactly on the goal (x += v dt leaves round-off).
      for (size_t k = 0; k < grasped_.size(); ++k) {
        body_->m_nodes[grasped_[k]].m_x = Goal(k, tip, f);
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
  btVector3 Goal(size_t k, const Eigen::Vector3d& tip, double f) const {
    return start_[k] + (Bt(tip + offsets_[k]) - start_[k]) * f;
  }

  void BuildWorld(const Scene& scene) {
    config_ = std::make_unique<btSoftBodyRigidBodyCollisionConfiguration>();
    dispatcher_ = std::make_unique<btCollisionDispatcher>(config_.get());
    broadphase_ = std::make_unique<btDbvtBroadphase>();
    solver_ = std::make_unique<btSequentialImpulseConstraintSolver>();
    world_ = std::make_unique<OrderedSoftRigidWorld>(dispatcher_.get(), broadphase_.get(),
                                                     solver_.get(), config_.get());
    const btVector3 gravity(0, 0, -9.81);
    world_->setGravity(gravity);
    btSoftBodyWorldInfo& wi = world_->getWorldInfo();
    wi.m_gravity = gravity;  // what btSoftBody::predictMotion applies
    wi.air_density = 0;      // no aerodynamic forces (Bullet's default is air)
    wi.water_density = 0;
    // Bullet's default voxels (0.25 m) are far coarser than the tumour; the size applies on Reset.
    wi.m_sparsesdf.Initialize();
    wi.m_sparsesdf.setDefaultVoxelsz(params_.Get("sdf_voxel_mm") * 1e-3);
    wi.m_sparsesdf.Reset();

    kidney_shape_ = std::make_unique<EllipsoidShape>(Bt(scene.kidney.semi_axes));
    tumour_shape_ = std::make_unique<btSphereShape>(scene.tumour.radius);
    kidney_ = MakeStatic(kidney_shape_.get(), scene.kidney.centre);
    tumour_ = MakeStatic(tumour_shape_.get(), scene.tumour.centre);
    // A node may be in contact within the margin of the distance field's interpolated distance,
    // which can be short of the exact one by up to about a voxel.
    const double reach = (params_.Get("margin_mm") + 2 * params_.Get("sdf_voxel_mm")) * 1e-3;
    const double r = scene.tumour.radius;
    world_->AddCollider(kidney_.get(), Bt(scene.kidney.centre), Bt(scene.kidney.semi_axes), reach);
    world_->AddCollider(tumour_.get(), Bt(scene.tumour.centre), btVector3(r, r, r), reach);
  }

  // Friction 1, so that Bullet's contact friction kDF * friction is kDF.
  std::unique_ptr<btRigidBody> MakeStatic(btCollisionShape* shape, const Eigen::Vector3d& at) {
    btTransform t;
    t.setIdentity();
    t.setOrigin(Bt(at));
    btRigidBody::btRigidBodyConstructionInfo info(0, nullptr, shape);
    info.m_startWorldTransform = t;
    info.m_friction = 1;
    auto body = std::make_unique<btRigidBody>(info);
    world_->addRigidBody(body.get());
    return body;
  }

  // The soft body on the lattice's draped nodes, so that Bullet's rest lengths
  // (btSoftBody::updateConstants) are the lattice's; Restore() then sets the state.
  void BuildBody() {
    btSoftBodyWorldInfo& wi = world_->getWorldInfo();
    const int n = lattice_.size();
    std::vector<btVector3> x(n);
    std::vector<btScalar> m(n);
    for (int i = 0; i < n; ++i) {
      x[i] = Bt(lattice_.draped[i]);
      m[i] = lattice_.mass[i];
    }
    body_ = std::make_unique<btSoftBody>(&wi, n, x.data(), m.data());
    btSoftBody::Material* stretch = body_->m_materials[0];
    stretch->m_kLST = params_.Get("klst_stretch");
    btSoftBody::Material* shear = body_->appendMaterial();
    shear->m_kLST = params_.Get("klst_shear");
    btSoftBody::Material* bend = body_->appendMaterial();
    bend->m_kLST = params_.Get("klst_bend");
    for (const FlapLink& l : lattice_.stretch) body_->appendLink(l.a, l.b, stretch, false);
    for (const FlapLink& l : lattice_.shear) body_->appendLink(l.a, l.b, shear, false);
    body_->generateBendingConstraints(2, bend);

    btSoftBody::Config& cfg = body_->m_cfg;
    cfg.piterations = params_.GetInt("piterations");
    cfg.kDP = params_.Get("kdp");
    cfg.kDF = params_.Get("kdf");
    cfg.kKHR = params_.Get("kkhr");  // kidney and tumour are static: kCHR (dynamic ones) is unused
    cfg.collisions = btSoftBody::fCollision::SDF_RS;
    // Links first, contacts last in every pass (Bullet's default puts contacts first): a pass
    // then ends with every contact satisfied, and a node held by one has nowhere to creep
    // (docs/backends.md). There are no anchors or soft-soft contacts to solve.
    cfg.m_psequence.clear();
    cfg.m_psequence.push_back(btSoftBody::ePSolver::Linear);
    cfg.m_psequence.push_back(btSoftBody::ePSolver::RContacts);
    // Bullet's default margin is 0.25 m.
    body_->getCollisionShape()->setMargin(params_.Get("margin_mm") * 1e-3);
    body_->setActivationState(DISABLE_DEACTIVATION);

    // Rest lengths from the draped nodes now; never again (setMass() would flag it).
    body_->updateConstants();
    body_->m_bUpdateRtCst = false;
    world_->addSoftBody(body_.get(), btBroadphaseProxy::DefaultFilter, 0);
  }

  // Pinned and grasped nodes are Bullet's fixed nodes (zero inverse mass), the rest have their
  // lattice mass; the links' constants depend on the masses. (Set m_im directly: setMass()
  // would flag a rest-length reset.)
  void ApplyMasses() {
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

  Parameters params_;
  FlapLattice lattice_;
  int bullet_steps_;
  double dt_;  // s per Bullet step

  // Declared in construction order; destroyed in reverse, after ~SoftBodyTissue() has taken the
  // bodies out of the world.
  std::unique_ptr<btSoftBodyRigidBodyCollisionConfiguration> config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btBroadphaseInterface> broadphase_;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver_;
  std::unique_ptr<OrderedSoftRigidWorld> world_;
  std::unique_ptr<EllipsoidShape> kidney_shape_;
  std::unique_ptr<btSphereShape> tumour_shape_;
  std::unique_ptr<btRigidBody> kidney_, tumour_;
  std::unique_ptr<btSoftBody> body_;

  std::vector<int> grasped_;
  std::vector<Eigen::Vector3d> offsets_;
  std::vector<btVector3> start_;  // grasped nodes at the step's start (scratch)
  double time_ = 0;
  std::vector<Eigen::Vector3d> x_;
  TissueState rest_;
};

}  // namespace

std::unique_ptr<TissueBackend> MakeBulletTissue(const Scene& scene, const Parameters& parameters) {
  return std::make_unique<SoftBodyTissue>(scene, parameters);
}

}  // namespace rb
