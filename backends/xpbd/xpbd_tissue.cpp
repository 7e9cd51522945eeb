#include "xpbd/xpbd_tissue.h"

#include <BulletSoftBody/btSoftBody.h>

#include "bullet_world.h"
#include "xpbd/substep_loops.h"
#include "xpbd/xpbd_sheet.h"
#include "retractbench/backends/sheet_elasticity.h"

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

// The bound's reach is the contact detection distance (twice the margin, FindContacts) and 1%.
// On the kidney's flanks that bound lets through only the nodes within 3.77 mm of the default
// 4.04 mm (BulletWorldOptions::reach), short of the 4 mm detection distance.
BulletWorldOptions WorldOptions(const Parameters& params) {
  BulletWorldOptions o;
  o.sdf_voxel = params.Get("sdf_voxel_mm") * 1e-3;
  const double margin = params.Get("margin_mm") * 1e-3;
  o.reach = 2 * margin * 1.01;
  return o;
}

class XpbdTissue final : public TissueBackend {
 public:
  XpbdTissue(const Scene& scene, const Parameters& params, const XpbdOptions& options)
      : params_(params),
        lattice_(MakeFlapLattice(scene, params.GetInt("nodes_x"), params.GetInt("nodes_y"))),
        substeps_(params.GetInt("substeps")),
        dt_(params.Get("step_s") / substeps_),
        xpbd_substeps_(params.GetInt("xpbd_substeps")),
        xpbd_iterations_(params.GetInt("xpbd_iterations")),
        friction_(params.Get("friction")),
        springs_(MakeSheetSprings(lattice_, params.Get("stretch_stiffness"), params.Get("shear_stiffness"))),
        hinges_(MakeBendingHinges(lattice_)),
        sheet_(springs_, hinges_, lattice_.size(), params.Get("plate_bending"), options.kernels),
        margin_(params.Get("margin_mm") * 1e-3),
        world_(scene, lattice_, WorldOptions(params),
               [this](btSoftBody* body, const BulletCollider& c, const btCollisionObjectWrapper& wrap) {
                 FindContacts(body, c, wrap);
               },
               [this](btSoftBody* body, btScalar dt) { Solve(body, dt); }) {
    TissueState initial;
    initial.x = lattice_.draped;
    initial.v.assign(lattice_.size(), Eigen::Vector3d::Zero());
    BuildBody(initial);
  }

  std::string name() const override { return "xpbd"; }
  const FlapLattice& lattice() const override { return lattice_; }
  const Parameters& parameters() const override { return params_; }
  double step_duration() const override { return dt_ * substeps_; }

  // Rest: at least one simulated second, then half the rest bound for 30 consecutive steps (the
  // margin keeps the jitter of a restored rest state below the bound).
  SettleReport Settle() override {
    return SettleByStepping(*this, 0.5 * RestKineticEnergyBound(lattice_), 1.0,
                            params_.Get("settle_max_s"), &rest_);
  }

  const TissueState& rest_state() const override { return rest_; }

  TissueState Save() const override {
    TissueState s = world_.Save();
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
    world_.RemoveFlap();
    BuildBody(s);
  }

  void Grasp(const std::vector<int>& nodes, const Eigen::Vector3d& tip) override {
    world_.Grasp(nodes, tip, "xpbd");
  }
  void Release() override { world_.Release(); }
  const std::vector<int>& grasped() const override { return world_.grasped(); }

  // The grasped nodes follow a straight line from where they are to tip + offset, in equal parts
  // per collision step (BulletWorld::Step).
  void Step(const Eigen::Vector3d& tip) override {
    world_.Step(tip, substeps_, dt_);
    time_ += step_duration();
    world_.CopyPositions(&x_);
  }

  const std::vector<Eigen::Vector3d>& positions() const override { return x_; }

  double KineticEnergy() const override { return world_.KineticEnergy(); }

 private:
  // Bullet's node-vs-distance-field test (btSoftBody::checkContact, the test of its SDF_RS
  // model) for the dynamic nodes within reach, in index order; pinned and grasped nodes need none
  // (Solve() moves only dynamic nodes). The contacts go straight to Solve() rather than into
  // Bullet's RContacts, whose impulse matrices and Jacobian buffers it does not use (they cost 18%
  // of a step). Contacts are found at the predicted positions, once per collision step, for nodes
  // up to twice the margin away, with the plane moved from there to the margin (Solve() acts only
  // below it): with the margin alone, a node predicted just outside found no contact, the elastic
  // pull took it inside within the step, and it left again the next, flip-flopping at 30 mm/s.
  void FindContacts(btSoftBody* body, const BulletCollider& c, const btCollisionObjectWrapper& wrap) {
    btSoftBody::sCti cti;
    for (int i = 0; i < body->m_nodes.size(); ++i) {
      const btSoftBody::Node& n = body->m_nodes[i];
      if (n.m_im <= 0 || !c.MayTouch(n.m_x)) continue;
      if (body->checkContact(&wrap, n.m_x, 2 * margin_, cti)) {
        contacts_.push_back({i, Ei(cti.m_normal), cti.m_offset + margin_});
      }
    }
  }

  // The step's constraint solve, with the contacts found at the predicted positions (consumed):
  // `xpbd_substeps` XPBD substeps, each of `xpbd_iterations` Gauss-Seidel sweeps of the flap's
  // elasticity (XpbdSheet: membrane springs and bending hinges) and then of the contacts, and
  // finally the last substep's velocity times (1 - kDP) as Bullet's own solve ends. Bullet's links are not used (their kLST stiffness has no unit and depends on
  // iterations; two-hop links hang like cloth: docs/backends.md), nor its contact pass
  // (PSolve_RContacts): that resets a node's normal motion to the step's start and adds back a
  // kKHR share of the depth it finds, so against the stiff XPBD pull a resting node crept
  // outward ~0.02 mm per step until its predicted position left the margin, found no contact and
  // fell 0.15 mm in one step (rest jitter of 50-90 mm/s). Bullet still integrates, finds the
  // contacts (signed-distance field, margin, normal) and holds the state.
  void Solve(btSoftBody* body, btScalar dt) {
    const int n = lattice_.size();
    pass_x_.resize(n);
    pass_q_.resize(n);
    pass_w_.resize(n);
    for (int i = 0; i < n; ++i) {
      pass_x_[i] = Ei(body->m_nodes[i].m_x);
      pass_q_[i] = Ei(body->m_nodes[i].m_q);
      pass_w_[i] = body->m_nodes[i].m_im;
    }
    for (const Contact& contact : contacts_) {
      // A node that began the step below its plane is lifted onto it, start and all, so that
      // removing old penetration does not become outward speed (Macklin et al. 2014,
      // pre-stabilisation): otherwise a node pushed out overshot and came back the next step.
      const double start_depth = -(contact.normal.dot(pass_q_[contact.node]) + contact.offset);
      if (start_depth > 0) {
        pass_q_[contact.node] += start_depth * contact.normal;
        pass_x_[contact.node] += start_depth * contact.normal;
      }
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
    contacts_.clear();  // the next collision step finds its own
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
    std::unique_ptr<btSoftBody> body = world_.NewFlap(s.x, margin_);
    // No faces: contacts are node-vs-distance-field (SDF_RS) and the elastic pass has its own
    // normals, so Bullet's face normals, areas and face tree would be work for nothing. With no
    // links, AddFlap's updateConstants() only refreshes Bullet's per-body constants.
    for (int i : lattice_.pinned) body->m_nodes[i].m_im = 0;
    body->m_cfg.kDP = params_.Get("damping");  // read by Solve(); Bullet's own solve does not run
    for (int i = 0; i < lattice_.size(); ++i) {
      body->m_nodes[i].m_v = Bt(s.v[i]);
      body->m_nodes[i].m_q = body->m_nodes[i].m_x;
    }
    world_.AddFlap(std::move(body));

    world_.SetGrasp(s.grasped, s.offsets);
    time_ = s.time;
    world_.CopyPositions(&x_);
  }

  Parameters params_;
  FlapLattice lattice_;
  int substeps_;
  double dt_;
  int xpbd_substeps_;
  int xpbd_iterations_;
  double friction_;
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

  double margin_;  // m: the flap's collision margin; contacts are detected within twice it
  BulletWorld world_;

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
