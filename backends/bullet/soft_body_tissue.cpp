#include "bullet/soft_body_tissue.h"

#include <BulletSoftBody/btSoftBody.h>
#include <BulletSoftBody/btSoftBodyInternals.h>

#include "bullet_world.h"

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
       "kLST of the material on the bending links of btSoftBody::generateBendingConstraints "
       "(every pair of nodes up to bending_distance links apart)"},
      // Not fitted: the phantom is frictionless, and a fitted kDF of 0.17 left a node caught after
      // the conformance suite's drag-and-release (strain 2.0; docs/backends.md).
      {"kdf", "1", 1e-3, 1, 0.05, false, false,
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
      {"bending_distance", "1", 2, 6, 2, false, true,
       "distance of btSoftBody::generateBendingConstraints: a bending link joins every pair of "
       "nodes up to this many links apart (2: two-hop links only; longer links resist bending "
       "at the scale of a fold)"},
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

// A node may be in contact within the margin of the distance field's interpolated distance,
// which can be short of the exact one by up to about a voxel.
BulletWorldOptions WorldOptions(const Parameters& params) {
  BulletWorldOptions o;
  o.sdf_voxel = params.Get("sdf_voxel_mm") * 1e-3;
  o.reach = (params.Get("margin_mm") + 2 * params.Get("sdf_voxel_mm")) * 1e-3;
  return o;
}

// The contacts as Bullet's SDF_RS collider makes them (btSoftColliders::CollideSDF_RS, which
// tests a node against the collider's sparse signed-distance field and makes the RContact that
// btSoftBody::PSolve_RContacts solves), set up as btSoftBody::defaultCollisionHandler does for a
// collider at rest; Bullet's own solve then runs.
void CollideInOrder(btSoftBody* body, const BulletCollider& c, const btCollisionObjectWrapper& wrap) {
  const btScalar margin = body->getCollisionShape()->getMargin();
  btSoftColliders::CollideSDF_RS collide;
  collide.psb = body;
  collide.m_colObj1Wrap = &wrap;
  collide.m_rigidBody = c.body;
  collide.dynmargin = margin;
  collide.stamargin = margin;
  for (int i = 0; i < body->m_nodes.size(); ++i) {
    btSoftBody::Node& n = body->m_nodes[i];
    if (c.MayTouch(n.m_x)) collide.DoNode(n);
  }
}

class SoftBodyTissue final : public TissueBackend {
 public:
  SoftBodyTissue(const Scene& scene, const Parameters& params)
      : params_(params),
        lattice_(MakeFlapLattice(scene, params.GetInt("nodes_x"), params.GetInt("nodes_y"))),
        bullet_steps_(params.GetInt("bullet_steps")),
        dt_(params.Get("step_s") / bullet_steps_),
        world_(scene, lattice_, WorldOptions(params), CollideInOrder) {
    BuildBody();
    TissueState initial;
    initial.x = lattice_.draped;
    initial.v.assign(lattice_.size(), Eigen::Vector3d::Zero());
    Restore(initial);
  }

  std::string name() const override { return "bullet"; }
  const FlapLattice& lattice() const override { return lattice_; }
  const Parameters& parameters() const override { return params_; }
  double step_duration() const override { return dt_ * bullet_steps_; }

  // Rest: at least one simulated second, then 30 consecutive steps with the free nodes' RMS speed
  // below 2 um/s (a millionth of the rest bound's energy). Bullet's contacts hold resting nodes
  // exactly, so the flap gets there (in about 1.7 s from the draped guess); stopping at the task's
  // bound (2 mm/s) left a slow sag of ~17 um per 200 steps in the remembered rest shape.
  SettleReport Settle() override {
    return SettleByStepping(*this, 1e-6 * RestKineticEnergyBound(lattice_), 1.0,
                            params_.Get("settle_max_s"), &rest_);
  }

  const TissueState& rest_state() const override { return rest_; }

  TissueState Save() const override {
    TissueState s = world_.Save();
    s.time = time_;
    return s;
  }

  // A node's position and velocity are the whole of its state between Bullet steps:
  // predictMotion sets m_q = m_x and rebuilds every contact, the links' per-step constants and the
  // node tree's boxes from them. The tree's shape keeps its history, but no number depends on it
  // (contacts are made in node order, BulletWorld), and the sparse distance field's
  // cells are exact functions of the static shapes, so keeping both changes no bit.
  void Restore(const TissueState& s) override {
    CheckRestorable(s, lattice_, "bullet");
    for (int i = 0; i < lattice_.size(); ++i) {
      btSoftBody::Node& n = world_.flap()->m_nodes[i];
      n.m_x = n.m_q = Bt(s.x[i]);
      n.m_v = Bt(s.v[i]);
      n.m_f.setZero();
    }
    world_.SetGrasp(s.grasped, s.offsets);
    time_ = s.time;
    world_.CopyPositions(&x_);
  }

  void Grasp(const std::vector<int>& nodes, const Eigen::Vector3d& tip) override {
    world_.Grasp(nodes, tip, "bullet");
  }
  void Release() override { world_.Release(); }
  const std::vector<int>& grasped() const override { return world_.grasped(); }

  // The grasped nodes are Bullet's fixed nodes moving at the velocity we give them: predictMotion
  // moves a zero-mass node by v dt, and neither links nor contacts move it.
  void Step(const Eigen::Vector3d& tip) override {
    world_.Step(tip, bullet_steps_, dt_);
    time_ += step_duration();
    world_.CopyPositions(&x_);
  }

  const std::vector<Eigen::Vector3d>& positions() const override { return x_; }

  double KineticEnergy() const override { return world_.KineticEnergy(); }

 private:
  // The soft body on the lattice's draped nodes, so that Bullet's rest lengths
  // (btSoftBody::updateConstants, in AddFlap) are the lattice's; Restore() then sets the state.
  void BuildBody() {
    std::unique_ptr<btSoftBody> body =
        world_.NewFlap(lattice_.draped, params_.Get("margin_mm") * 1e-3);
    btSoftBody::Material* stretch = body->m_materials[0];
    stretch->m_kLST = params_.Get("klst_stretch");
    btSoftBody::Material* shear = body->appendMaterial();
    shear->m_kLST = params_.Get("klst_shear");
    btSoftBody::Material* bend = body->appendMaterial();
    bend->m_kLST = params_.Get("klst_bend");
    for (const FlapLink& l : lattice_.stretch) body->appendLink(l.a, l.b, stretch, false);
    for (const FlapLink& l : lattice_.shear) body->appendLink(l.a, l.b, shear, false);
    body->generateBendingConstraints(params_.GetInt("bending_distance"), bend);

    btSoftBody::Config& cfg = body->m_cfg;
    cfg.piterations = params_.GetInt("piterations");
    cfg.kDP = params_.Get("kdp");
    cfg.kDF = params_.Get("kdf");
    cfg.kKHR = params_.Get("kkhr");  // kidney and tumour are static: kCHR (dynamic ones) is unused
    // Links first, contacts last in every pass (Bullet's default puts contacts first): a pass
    // then ends with every contact satisfied, and a node held by one has nowhere to creep
    // (docs/backends.md). There are no anchors or soft-soft contacts to solve.
    cfg.m_psequence.clear();
    cfg.m_psequence.push_back(btSoftBody::ePSolver::Linear);
    cfg.m_psequence.push_back(btSoftBody::ePSolver::RContacts);
    body->setActivationState(DISABLE_DEACTIVATION);
    world_.AddFlap(std::move(body));
  }

  Parameters params_;
  FlapLattice lattice_;
  int bullet_steps_;
  double dt_;  // s per Bullet step

  BulletWorld world_;

  double time_ = 0;
  std::vector<Eigen::Vector3d> x_;
  TissueState rest_;
};

}  // namespace

std::unique_ptr<TissueBackend> MakeBulletTissue(const Scene& scene, const Parameters& parameters) {
  return std::make_unique<SoftBodyTissue>(scene, parameters);
}

}  // namespace rb
