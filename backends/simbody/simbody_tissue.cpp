#include "simbody/simbody_tissue.h"

#include <Simbody.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "retractbench/backends/sheet_elasticity.h"
#include "retractbench/common/error.h"

namespace rb {

std::vector<ParameterSpec> SimbodyParameterSpecs() {
  // Hand-set defaults: a soft silicone of E = 70 kPa, nu = 0.47, t = 3 mm (Ecoflex 00-30-like,
  // unverified datasheet values; docs/calibration.md). A square lattice with diagonals has an
  // in-plane stiffness of about the structural spring constant, independent of spacing, so
  // k ~ E*t = 210 N/m; bending D = E t^3 / (12 (1 - nu^2)) = 2.0e-4 N*m. Stiffer sheets need
  // more substeps (the constructor says how many); data/calibration/simbody.yaml holds the
  // values fitted to the phantom.
  return {
      {"stretch_stiffness", "N/m", 1, 5000, 210, true, false,
       "spring constant of an interior structural link (membrane stiffness ~ E*t); border links "
       "get half"},
      {"shear_stiffness", "N/m", 0, 5000, 70, true, false, "spring constant of the diagonal links"},
      {"bend_stiffness", "N/m", 0, 1000, 0, false, false,
       "spring constant of the two-hop bending links (chord-length links: cloth-like, off by "
       "default; plate_bending replaces them); border links get half"},
      {"plate_bending", "N*m", 0, 1e-2, 2.0e-4, true, false,
       "flexural rigidity D of the plate-bending hinges (sheet_elasticity.h)"},
      {"link_damping", "N*s/m", 0, 0.05, 0.001, false, false,
       "damper along structural and shear links, on their relative speed"},
      {"mass_damping", "1/s", 0, 100, 5, false, false,
       "damping force per node = -mass_damping * mass * velocity (air/viscous drag)"},
      {"contact_stiffness", "N/m", 1, 10000, 60, false, false,
       "penalty stiffness against kidney and tumour of a node with a full cell of area (border "
       "nodes get their area's share)"},
      {"contact_damping", "N*s/m", 0, 0.5, 0.01, false, false,
       "normal damper while in contact, per full cell (only pushes, never pulls)"},
      {"friction", "1", 0, 1.5, 0.5, true, false,
       "Coulomb friction coefficient against kidney and tumour (regularised)"},
      {"slip_speed_mm_s", "mm/s", 0.01, 100, 5, false, false,
       "tangential speed at which friction reaches its Coulomb value (regularisation)"},
      {"contact_offset_mm", "mm", 0, 5, 1.5, false, false,
       "node-to-surface distance at which contact starts (half the flap thickness keeps the "
       "mid-surface off the kidney)"},
      {"nodes_x", "1", 5, 101, 21, false, true, "lattice nodes along the flap's x extent"},
      {"nodes_y", "1", 5, 101, 21, false, true, "lattice nodes along the flap's y extent"},
      {"step_s", "s", 1e-3, 0.1, 1.0 / 240, false, false, "simulated time per environment step"},
      {"substeps", "1", 1, 400, 18, false, true,
       "integration steps per environment step (fixed-step integrators)"},
      {"integrator", "1", 0, 3, 0, false, true,
       "0: semi-explicit Euler, udot = F/m from the Dynamics stage (fastest); "
       "1: semi-explicit Euler, udot from realize(Acceleration); "
       "2: SimTK::SemiExplicitEulerIntegrator (fixed step); "
       "3: SimTK::SemiExplicitEuler2Integrator (error-controlled, uses accuracy)"},
      {"accuracy", "1", 1e-6, 1, 1e-2, false, false, "relative accuracy of integrator 3"},
      {"settle_tolerance", "N", 1e-10, 1e-4, 1e-6, false, false,
       "LocalEnergyMinimizer convergence tolerance (its finest rung)"},
      {"settle_max_s", "s", 0, 30, 1, false, false,
       "longest simulated time of the dynamic check after energy minimisation"},
  };
}

namespace {

constexpr double kGravity = 9.81;  // m/s^2, along -z
constexpr double kMaxContactDepth = 10e-3;  // m: the contact push saturates beyond this depth
constexpr double kYieldStrain = 2.0;        // link tension stops growing beyond this strain

// The State's q, u and udot are contiguous; element access through SimTK::Vector::operator[] is
// an out-of-line call per element (about 15% of a step in a profile), so loops use the raw data.
const double* Data(const SimTK::Vector& v) { return v.getContiguousScalarData(); }
double* Data(SimTK::Vector& v) { return v.updContiguousScalarData(); }

// Everything the custom force reads: the node-to-particle map, masses, springs and contact
// coefficients. The backend owns it and changes only `driven` (at Grasp/Release/Restore, after
// which it invalidates the State's Dynamics cache so Simbody recomputes the forces).
struct SheetModel {
  struct Spring {
    int a = 0, b = 0;
    double rest = 0;  // m
    double k = 0;     // N/m
    double c = 0;     // N*s/m
  };
  int n = 0;
  std::vector<int> q;                     // first q (and u) index of node i's particle; -1 pinned
  std::vector<SimTK::MobilizedBodyIndex> body;
  std::vector<double> mass;               // kg
  std::vector<char> driven;               // pinned or grasped: gets no force, moves kinematically
  std::vector<Eigen::Vector3d> fixed_x;   // positions of pinned nodes, m
  std::vector<double> z_ref;              // reference height of gravity's potential, m
  std::vector<Spring> springs;
  std::vector<BendingHinge> hinges;
  double rigidity = 0;                    // N*m, plate bending
  double mass_damping = 0;                // 1/s
  Ellipsoid kidney;
  Eigen::Vector3d inv_a = Eigen::Vector3d::Ones();  // 1 / kidney semi-axes, 1/m
  double a_min = 0;                                 // smallest kidney semi-axis, m
  Sphere tumour;
  double offset = 0;                      // m
  double k_contact = 0;                   // N/m, for a node with a full cell of area
  double c_contact = 0;                   // N*s/m, likewise
  std::vector<double> area;               // node's share of a full cell: 1, 1/2 edge, 1/4 corner
  double mu = 0;
  double slip_speed = 0;                  // m/s
  double max_friction_rate = 0;           // 1/s: cap of the friction damper over the node's mass
};

// Penalty contact of one node against the kidney ellipsoid and the tumour sphere. The elastic part
// is the exact gradient of 0.5*k*delta^2 (delta = offset - distance), so calcPotentialEnergy and
// calcForce agree and LocalEnergyMinimizer converges. The ellipsoid distance is Quilez's
// first-order estimate k0*(k0-1)/k1 (k0 = |p/a|, k1 = |p/a^2|), exact on the surface and within
// microns at the millimetre offsets used here; the exact distance is an iterative root find.
// Adds the force on the node to *f and returns the elastic energy.
double Contact(const SheetModel& m, int node, const Eigen::Vector3d& x, const Eigen::Vector3d& v,
               Eigen::Vector3d* f) {
  double energy = 0;
  // Penalty per unit area: a node carrying half a cell of flap presses with half the stiffness.
  const double kc = m.k_contact * m.area[node], cc = m.c_contact * m.area[node];
  auto respond = [&](double delta, const Eigen::Vector3d& grad) {
    // grad: gradient of the distance; |grad| = 1 on the surface.
    const double gn = grad.norm();
    const Eigen::Vector3d n = grad / gn;
    const double vn = v.dot(n);
    // Deep inside the ellipsoid the distance estimate's gradient grows like 1/|p| (its angular
    // part), and a node dragged or flung that deep was kicked out at tens of m/s. Past
    // kMaxContactDepth the elastic push stays at its value there; a resting node is microns deep.
    const double elastic = kc * std::min(delta * gn, kMaxContactDepth);
    const double fn = std::max(elastic - cc * vn, 0.0);
    const Eigen::Vector3d vt = v - vn * n;
    // Below the slip speed regularised friction is a damper c = mu f_n / v_s. Where the flap is
    // pressed hard (taut over the tumour) c h / m exceeded 2, explicit Euler flipped the
    // tangential velocity every substep and the "rest" kept a steady chatter (~1 mm/s). Capping
    // c at 0.5 m / h lets friction at most halve a node's sliding speed per substep: it still
    // stops the node, without overshooting.
    const double c_t =
        std::min(m.mu * fn / std::sqrt(vt.squaredNorm() + m.slip_speed * m.slip_speed),
                 m.max_friction_rate * m.mass[node]);
    *f += fn * n - c_t * vt;
    energy += 0.5 * kc * delta * delta;
  };
  {
    const Eigen::Vector3d p = x - m.kidney.centre;
    // Multiplications by precomputed 1/a, 1/a^2: nine divisions per node were a fifth of this.
    const Eigen::Vector3d w = p.cwiseProduct(m.inv_a);
    const double k0 = w.norm();
    // The level-k0 ellipsoid lies at least (k0 - 1) * min(a) outside the kidney: cheap rejection.
    if (k0 > 1e-9 && (k0 - 1) * m.a_min < m.offset) {
      const Eigen::Vector3d w1 = w.cwiseProduct(m.inv_a);   // p / a^2
      const Eigen::Vector3d w2 = w1.cwiseProduct(m.inv_a);  // p / a^4
      const double k1 = w1.norm();
      const double inv_k1 = 1.0 / k1;
      const double d = k0 * (k0 - 1) * inv_k1;
      const double delta = m.offset - d;
      if (delta > 0) {
        const Eigen::Vector3d grad =
            ((2 * k0 - 1) * (k1 / k0) * w1 - k0 * (k0 - 1) * inv_k1 * w2) * (inv_k1 * inv_k1);
        respond(delta, grad);
      }
    }
  }
  {
    const Eigen::Vector3d p = x - m.tumour.centre;
    const double reach = m.tumour.radius + m.offset;
    const double r2 = p.squaredNorm();
    if (r2 < reach * reach && r2 > 1e-24) {
      const double r = std::sqrt(r2);
      respond(m.offset - (r - m.tumour.radius), p / r);
    }
  }
  return energy;
}

// The one Force::Custom: springs, link and mass damping, gravity and contact for every free node.
// Gravity is here rather than in a Force::UniformGravity because grasped particles must feel no
// force at all: they move at the velocity the backend sets (see SimbodyTissue::Step).
class SheetForce final : public SimTK::Force::Custom::Implementation {
 public:
  explicit SheetForce(const SheetModel* model) : m_(*model) {}

  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>& /*particle_forces: unused by Simbody*/,
                 SimTK::Vector& /*mobility_forces*/) const override {
    Gather(state);
    f_.assign(m_.n, Eigen::Vector3d::Zero());
    if (m_.rigidity > 0) {
      AddBendingForces(m_.hinges, m_.rigidity, x_, &f_);
    }
    for (const SheetModel::Spring& s : m_.springs) {
      const Eigen::Vector3d d = x_[s.b] - x_[s.a];
      const double len2 = d.squaredNorm();
      if (len2 < 1e-24) continue;
      // Tension over length times d: one division and one square root per spring. (Computing
      // all spring forces first and summing them per node in a second pass measured 15% slower.)
      // A link squeezed below half its rest length (a fold, a crumpled flap after a released
      // stretch) has a transverse stiffness k (rest / len - 1) that grows without bound and blew
      // the explicit integration up; below rest/2 the link pushes like -k d instead (transverse
      // stiffness at most k). At rest no link is near that.
      // Beyond kYieldStrain the tension stops growing (the sheet yields): a link pulled to 6x
      // its length otherwise stored enough energy to fling the released flap through the kidney
      // at ~10 m/s. The task lets the grasp slip at a smaller strain (scene slip_strain).
      const double inv_len = 1.0 / std::max(std::sqrt(len2), 0.5 * s.rest);
      double t = s.k * std::min(1.0 - s.rest * inv_len, kYieldStrain * s.rest * inv_len);
      if (s.c > 0) t += s.c * (v_[s.b] - v_[s.a]).dot(d) * inv_len * inv_len;
      f_[s.a] += t * d;
      f_[s.b] -= t * d;
    }
    // SpatialVec = (moment, force), 6 doubles per body; the cache vector is contiguous (checked),
    // so write through the raw data instead of an out-of-line element call per body.
    double* out = body_forces.hasContiguousData()
                      ? body_forces.updContiguousScalarData()
                      : nullptr;
    for (int i = 0; i < m_.n; ++i) {
      if (m_.driven[i]) continue;
      Eigen::Vector3d f = f_[i] - m_.mass_damping * m_.mass[i] * v_[i];
      f.z() -= m_.mass[i] * kGravity;
      Contact(m_, i, x_[i], v_[i], &f);
      if (out) {
        double* o = out + 6 * int(m_.body[i]) + 3;
        o[0] += f.x();
        o[1] += f.y();
        o[2] += f.z();
      } else {
        body_forces[m_.body[i]][1] += SimTK::Vec3(f.x(), f.y(), f.z());
      }
    }
  }

  SimTK::Real calcPotentialEnergy(const SimTK::State& state) const override {
    Gather(state);
    double e = 0;
    for (const SheetModel::Spring& s : m_.springs) {
      const double stretch = (x_[s.b] - x_[s.a]).norm() - s.rest;
      const double yield = kYieldStrain * s.rest;
      e += stretch < yield ? 0.5 * s.k * stretch * stretch
                           : s.k * yield * (stretch - 0.5 * yield);
    }
    if (m_.rigidity > 0) e += BendingEnergy(m_.hinges, m_.rigidity, x_);
    Eigen::Vector3d unused = Eigen::Vector3d::Zero();
    for (int i = 0; i < m_.n; ++i) {
      if (m_.driven[i]) continue;
      // Height relative to the draped guess: the same gradient, but energies near rest stay small
      // so the minimiser's line search can resolve the tiny differences it compares.
      e += m_.mass[i] * kGravity * (x_[i].z() - m_.z_ref[i]);
      e += Contact(m_, i, x_[i], Eigen::Vector3d::Zero(), &unused);
    }
    return e;
  }

 private:
  // Node positions and velocities straight from q and u: a Translation mobilizer on Ground with
  // identity frames has q = position and u = velocity, and reading the vectors avoids a
  // per-body lookup through the matter subsystem.
  void Gather(const SimTK::State& state) const {
    const double* q = Data(state.getQ());
    const double* u = Data(state.getU());
    x_.resize(m_.n);
    v_.resize(m_.n);
    for (int i = 0; i < m_.n; ++i) {
      const int k = m_.q[i];
      if (k < 0) {
        x_[i] = m_.fixed_x[i];
        v_[i].setZero();
      } else {
        x_[i] = {q[k], q[k + 1], q[k + 2]};
        v_[i] = {u[k], u[k + 1], u[k + 2]};
      }
    }
  }

  const SheetModel& m_;
  // Scratch reused across calls (no allocation per force evaluation). Simbody calls this force
  // from one thread: shouldBeParallelIfPossible() keeps its default, false.
  mutable std::vector<Eigen::Vector3d> x_, v_, f_;
};

class SimbodyTissue final : public TissueBackend {
 public:
  SimbodyTissue(const Scene& scene, const Parameters& params)
      : scene_(scene),
        params_(params),
        lattice_(MakeFlapLattice(scene, params.GetInt("nodes_x"), params.GetInt("nodes_y"))),
        substeps_(params.GetInt("substeps")),
        step_(params.Get("step_s")),
        h_(step_ / substeps_),
        integrator_(params.GetInt("integrator")),
        matter_(system_),
        forces_(system_) {
    BuildModel();
    CheckStability();
    state_ = system_.realizeTopology();
    system_.realizeModel(state_);
    for (int i = 0; i < model_.n; ++i) {
      if (lattice_.is_pinned[i]) continue;
      const SimTK::MobilizedBody& b = matter_.getMobilizedBody(model_.body[i]);
      model_.q[i] = b.getFirstQIndex(state_);
      if (int(b.getFirstUIndex(state_)) != model_.q[i]) {
        throw Error("simbody: internal error: particle q and u indices differ");
      }
    }
    if (integrator_ == 2) {
      integ_ = std::make_unique<SimTK::SemiExplicitEulerIntegrator>(system_, h_);
    } else if (integrator_ == 3) {
      auto integ = std::make_unique<SimTK::SemiExplicitEuler2Integrator>(system_);
      integ->setAccuracy(params_.Get("accuracy"));
      integ->setMaximumStepSize(step_);
      integ_ = std::move(integ);
    }
    TissueState initial;
    initial.x = lattice_.draped;
    initial.v.assign(lattice_.size(), Eigen::Vector3d::Zero());
    Restore(initial);
  }

  std::string name() const override { return "simbody"; }
  const FlapLattice& lattice() const override { return lattice_; }
  const Parameters& parameters() const override { return params_; }
  double step_duration() const override { return step_; }

  SettleReport Settle() override {
    const auto t0 = std::chrono::steady_clock::now();
    Release();
    SetVelocitiesToZero();
    // The rest shape is a minimum of the potential energy (springs, gravity, contact); friction
    // and damping vanish at rest. Minimising is far faster than damping the dynamics to rest.
    Minimize(params_.Get("settle_tolerance"));
    state_.setTime(0);
    time_ = 0;
    Refresh();
    // Dynamic check: step until the free nodes' mean speed stays below 0.05 mm/s for 30 steps.
    SettleReport r;
    const double ke_rest = 0.5 * FreeMass() * 0.05e-3 * 0.05e-3;
    const int max_steps = static_cast<int>(params_.Get("settle_max_s") / step_duration());
    int quiet = 0;
    for (r.steps = 0; r.steps < max_steps && quiet < 30; ++r.steps) {
      Step(Eigen::Vector3d::Zero());
      quiet = KineticEnergy() < ke_rest ? quiet + 1 : 0;
    }
    r.simulated_s = r.steps * step_duration();
    r.kinetic_energy = KineticEnergy();
    rest_ = Save();
    rest_.v.assign(lattice_.size(), Eigen::Vector3d::Zero());
    rest_.time = 0;
    Restore(rest_);
    r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  }

  const TissueState& rest_state() const override { return rest_; }

  TissueState Save() const override {
    TissueState s;
    s.x = x_;
    s.v.assign(lattice_.size(), Eigen::Vector3d::Zero());
    const double* u = Data(state_.getU());
    for (int i = 0; i < model_.n; ++i) {
      const int k = model_.q[i];
      if (k >= 0) s.v[i] = {u[k], u[k + 1], u[k + 2]};
    }
    s.grasped = grasped_;
    s.offsets = offsets_;
    s.time = time_;
    return s;
  }

  void Restore(const TissueState& s) override {
    CheckRestorable(s, lattice_, "simbody");
    double* q = Data(state_.updQ());
    for (int i = 0; i < model_.n; ++i) {
      const int k = model_.q[i];
      if (k < 0) continue;
      for (int j = 0; j < 3; ++j) q[k + j] = s.x[i][j];
    }
    double* u = Data(state_.updU());
    for (int i = 0; i < model_.n; ++i) {
      const int k = model_.q[i];
      if (k < 0) continue;
      for (int j = 0; j < 3; ++j) u[k + j] = s.v[i][j];
    }
    grasped_ = s.grasped;
    offsets_ = s.offsets;
    time_ = s.time;
    state_.setTime(time_);
    ApplyDriven();
    Refresh();
  }

  void Grasp(const std::vector<int>& nodes, const Eigen::Vector3d& tip) override {
    Release();
    std::vector<int> sorted = nodes;
    std::sort(sorted.begin(), sorted.end());
    sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
    for (int i : sorted) {
      if (i < 0 || i >= lattice_.size()) throw Error("simbody: grasp of a node out of range");
      if (lattice_.is_pinned[i]) continue;
      grasped_.push_back(i);
      offsets_.push_back(x_[i] - tip);
    }
    ApplyDriven();
  }

  void Release() override {
    grasped_.clear();
    offsets_.clear();
    ApplyDriven();
  }

  const std::vector<int>& grasped() const override { return grasped_; }

  void Step(const Eigen::Vector3d& tip) override {
    // A grasped particle gets no force, so it keeps the velocity set here and travels in a
    // straight line from where it is to tip + offset over the step (semi-explicit Euler moves a
    // force-free particle exactly by u*h per substep). Its end position is then set exactly,
    // removing the round-off of the substep sum.
    std::vector<Eigen::Vector3d> goal(grasped_.size());
    if (!grasped_.empty()) {
      double* u = Data(state_.updU());
      for (size_t g = 0; g < grasped_.size(); ++g) {
        const int i = grasped_[g];
        goal[g] = tip + offsets_[g];
        const Eigen::Vector3d vel = (goal[g] - x_[i]) / step_;
        const int k = model_.q[i];
        for (int j = 0; j < 3; ++j) u[k + j] = vel[j];
      }
    }
    Advance();
    if (!grasped_.empty()) {
      double* q = Data(state_.updQ());
      for (size_t g = 0; g < grasped_.size(); ++g) {
        const int k = model_.q[grasped_[g]];
        for (int j = 0; j < 3; ++j) q[k + j] = goal[g][j];
      }
    }
    time_ += step_;
    state_.setTime(time_);
    Refresh();
  }

  const std::vector<Eigen::Vector3d>& positions() const override { return x_; }

  double KineticEnergy() const override {
    const double* u = Data(state_.getU());
    double e = 0;
    for (int i = 0; i < model_.n; ++i) {
      if (model_.driven[i]) continue;
      const int k = model_.q[i];
      e += 0.5 * model_.mass[i] * (u[k] * u[k] + u[k + 1] * u[k + 1] + u[k + 2] * u[k + 2]);
    }
    return e;
  }

 private:
  void BuildModel() {
    const int n = lattice_.size();
    model_.n = n;
    model_.q.assign(n, -1);
    model_.body.assign(n, SimTK::MobilizedBodyIndex());
    model_.mass = lattice_.mass;
    model_.driven.assign(n, 0);
    model_.fixed_x.assign(n, Eigen::Vector3d::Zero());
    model_.z_ref.assign(n, 0.0);
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d& x = lattice_.draped[i];
      model_.z_ref[i] = x.z();
      if (lattice_.is_pinned[i]) {
        model_.fixed_x[i] = x;  // a Ground station: no mobilizer, no degrees of freedom
        continue;
      }
      // Parent Ground, identity frames, no children: Simbody builds its fast lone-particle node.
      SimTK::MobilizedBody::Translation p(
          matter_.Ground(), SimTK::Transform(),
          SimTK::Body::Rigid(SimTK::MassProperties(lattice_.mass[i], SimTK::Vec3(0),
                                                   SimTK::Inertia(0))),
          SimTK::Transform());
      p.setDefaultTranslation(SimTK::Vec3(x.x(), x.y(), x.z()));
      model_.body[i] = p.getMobilizedBodyIndex();
    }
    const double c = params_.Get("link_damping");
    // A link along the flap's border carries half a cell's width of material, so it gets half
    // the stiffness and damping (as its nodes get half the mass). Without this the border nodes
    // are twice as stiff per unit mass as interior ones and set the stability limit.
    const double max_mass = *std::max_element(lattice_.mass.begin(), lattice_.mass.end());
    model_.area.resize(n);
    for (int i = 0; i < n; ++i) model_.area[i] = lattice_.mass[i] / max_mass;
    auto add = [&](const std::vector<FlapLink>& links, double k, double damping) {
      if (k <= 0 && damping <= 0) return;
      for (const FlapLink& l : links) {
        const double w = LinkShare(lattice_, l);
        model_.springs.push_back({l.a, l.b, l.rest, w * k, w * damping});
      }
    };
    add(lattice_.stretch, params_.Get("stretch_stiffness"), c);
    add(lattice_.shear, params_.Get("shear_stiffness"), c);
    add(lattice_.bend, params_.Get("bend_stiffness"), 0.0);
    model_.hinges = MakeBendingHinges(lattice_);
    model_.rigidity = params_.Get("plate_bending");
    model_.mass_damping = params_.Get("mass_damping");
    model_.kidney = scene_.kidney;
    model_.inv_a = scene_.kidney.semi_axes.cwiseInverse();
    model_.a_min = scene_.kidney.semi_axes.minCoeff();
    model_.tumour = scene_.tumour;
    model_.offset = params_.Get("contact_offset_mm") * 1e-3;
    model_.k_contact = params_.Get("contact_stiffness");
    model_.c_contact = params_.Get("contact_damping");
    model_.mu = params_.Get("friction");
    model_.slip_speed = params_.Get("slip_speed_mm_s") * 1e-3;
    // h_ is the fixed-step substep; integrator 3 chooses its own steps (at most step_s) and its
    // error control shortens them if the cap is too loose for them.
    model_.max_friction_rate = 0.5 / h_;
    // Simbody's API: the Force::Custom handle takes ownership of the heap-allocated Impl and the
    // GeneralForceSubsystem (owned by system_) deletes it. The Impl only reads model_, which is
    // declared before system_ and so outlives it.
    SimTK::Force::Custom(forces_, new SheetForce(&model_));
  }

  // LocalEnergyMinimizer (L-BFGS) from loose to tight tolerance, each rung starting where the
  // last ended. Its line search gives up ("more than 20 function evaluations") once the energy
  // differences it compares reach round-off, which on this flap happens between tolerances 1e-4
  // and 1e-5, and a failed call leaves the state untouched. So a failed rung keeps the previous
  // rung's result; the dynamic check in Settle() does the rest.
  void Minimize(double tolerance) {
    for (double tol = 1e-3; ; tol = std::max(tol * 0.1, tolerance)) {
      SimTK::State trial = state_;
      try {
        SimTK::LocalEnergyMinimizer::minimizeEnergy(system_, trial, tol);
      } catch (const std::exception&) {
        break;  // the previous rung's minimum stands
      }
      state_ = trial;
      if (tol <= tolerance) break;
    }
  }

  // Semi-explicit Euler is stable for h * omega_max < 2. Bound omega_max^2 per node by
  // Gershgorin (twice the stiffness of its links plus its contact stiffness, over its mass) and
  // refuse a substep that is too long, naming the parameter to change, rather than let the flap
  // explode. Gershgorin overestimates omega^2 here. Measured on the default flap (60 N/m) with
  // the conformance suite: substeps of 0.50 ms were stable, 0.52 ms (8 per 1/240 s) gained
  // energy at rest and blew up after a hard drag. The check scales the bound by 0.85, which puts
  // its limit (0.47 ms) 10% below the measured one.
  void CheckStability() const {
    if (integrator_ == 3) return;  // error-controlled: picks its own step
    std::vector<double> k_sum(model_.n, 0.0), c_sum(model_.n, 0.0);
    for (const SheetModel::Spring& s : model_.springs) {
      k_sum[s.a] += 2 * s.k;
      k_sum[s.b] += 2 * s.k;
      c_sum[s.a] += 2 * s.c;
      c_sum[s.b] += 2 * s.c;
    }
    // A hinge's Gauss-Newton Hessian D w g g^T (g = (1, -2, 1) along n) has Gershgorin rows
    // 4k, 8k, 4k. The normal's share of the exact Hessian vanishes at rest, where this check
    // runs, but not in a sharply bent sheet: after the conformance suite's hardest drag (to the
    // far workspace corner), a released flap of the calibrated set at its bound (9 substeps)
    // still moved with ~3e-7 J after 900 steps (far below the suite's 1e-3 J bound), where 12
    // substeps came fully to rest (docs/backends.md).
    for (const BendingHinge& hg : model_.hinges) {
      const double k = model_.rigidity * hg.weight;
      k_sum[hg.a] += 4 * k;
      k_sum[hg.b] += 8 * k;
      k_sum[hg.c] += 4 * k;
    }
    double w2 = 0, gamma = 0;
    for (int i = 0; i < model_.n; ++i) {
      if (lattice_.is_pinned[i]) continue;
      w2 = std::max(w2, (k_sum[i] + model_.k_contact * model_.area[i]) / model_.mass[i]);
      // Friction adds at most max_friction_rate (see Contact) on top of the linear dampers.
      gamma = std::max(gamma, (c_sum[i] + model_.c_contact * model_.area[i]) / model_.mass[i] +
                                  model_.mass_damping + model_.max_friction_rate);
    }
    const double h_max = std::min(2.0 / std::sqrt(0.85 * w2), 2.0 / gamma);
    if (h_ > h_max) {
      std::ostringstream msg;
      msg << "simbody: parameter 'substeps': " << substeps_ << " substeps of step_s "
          << step_ << " s give " << h_ * 1e3 << " ms, above the stability limit " << h_max * 1e3
          << " ms of these stiffness, damping and masses; expected substeps >= "
          << static_cast<int>(std::ceil(step_ / h_max));
      throw Error(msg.str());
    }
  }

  // Advances state_ by one environment step with the chosen integrator.
  void Advance() {
    if (integrator_ >= 2) {
      // Starting the integrator afresh every step makes the result a function of the state
      // alone, so Save/Restore and repeat runs are bit-identical even for integrator 3, whose
      // step size would otherwise carry history.
      const double t_end = time_ + step_;
      integ_->initialize(state_);
      while (integ_->getTime() < t_end) integ_->stepTo(t_end);
      state_ = integ_->getState();
      return;
    }
    // Semi-explicit (symplectic) Euler: u += h * udot(q, u); q += h * u. For these particles
    // qdot = u, so this is what SemiExplicitEulerIntegrator computes, without its per-step
    // initialisation, projection, event and interpolation bookkeeping.
    const int nu = state_.getNU();
    udot_.resize(nu);
    for (int s = 0; s < substeps_; ++s) {
      if (integrator_ == 0) {
        // Each particle's mass matrix is m*I, so udot = F/m exactly: read the forces at the
        // Dynamics stage and skip the Acceleration stage, whose articulated-body inertias and
        // two tree sweeps cost a third of a substep and only re-derive F/m for lone particles.
        system_.realize(state_, SimTK::Stage::Dynamics);
        const SimTK::Vector_<SimTK::SpatialVec>& forces =
            system_.getRigidBodyForces(state_, SimTK::Stage::Dynamics);
        if (!forces.hasContiguousData()) {
          throw Error("simbody: internal error: body forces are not contiguous");
        }
        const double* f = forces.getContiguousScalarData();
        for (int i = 0; i < model_.n; ++i) {
          const int k = model_.q[i];
          if (k < 0) continue;
          const double* fi = f + 6 * int(model_.body[i]) + 3;  // SpatialVec = (moment, force)
          const double inv_m = 1.0 / model_.mass[i];
          for (int j = 0; j < 3; ++j) udot_[k + j] = fi[j] * inv_m;
        }
      } else {
        system_.realize(state_, SimTK::Stage::Acceleration);
        const double* a = Data(state_.getUDot());
        std::copy(a, a + nu, udot_.begin());  // updU() below invalidates the cache holding udot
      }
      double* u = Data(state_.updU());
      for (int k = 0; k < nu; ++k) u[k] += h_ * udot_[k];
      double* q = Data(state_.updQ());
      for (int k = 0; k < nu; ++k) q[k] += h_ * u[k];
    }
  }

  void ApplyDriven() {
    for (int i = 0; i < model_.n; ++i) model_.driven[i] = lattice_.is_pinned[i];
    for (int i : grasped_) model_.driven[i] = 1;
    // The force reads `driven`, which Simbody cannot see: drop the cached forces.
    state_.invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);
  }

  void SetVelocitiesToZero() { state_.updU() = 0; }

  double FreeMass() const {
    double m = 0;
    for (int i = 0; i < model_.n; ++i) m += lattice_.is_pinned[i] ? 0 : model_.mass[i];
    return m;
  }

  void Refresh() {
    x_.resize(model_.n);
    const double* q = Data(state_.getQ());
    for (int i = 0; i < model_.n; ++i) {
      const int k = model_.q[i];
      x_[i] = k < 0 ? model_.fixed_x[i] : Eigen::Vector3d(q[k], q[k + 1], q[k + 2]);
    }
  }

  Scene scene_;
  Parameters params_;
  FlapLattice lattice_;
  int substeps_;
  double step_;  // s per environment step
  double h_;     // s per substep
  int integrator_;

  SheetModel model_;  // before system_: the force Impl owned by system_ reads it
  SimTK::MultibodySystem system_;
  SimTK::SimbodyMatterSubsystem matter_;
  SimTK::GeneralForceSubsystem forces_;
  SimTK::State state_;
  std::unique_ptr<SimTK::Integrator> integ_;  // integrators 2 and 3 only
  std::vector<double> udot_;                  // scratch of integrators 0 and 1

  std::vector<int> grasped_;
  std::vector<Eigen::Vector3d> offsets_;
  double time_ = 0;
  std::vector<Eigen::Vector3d> x_;
  TissueState rest_;
};

}  // namespace

std::unique_ptr<TissueBackend> MakeSimbodyTissue(const Scene& scene, const Parameters& parameters) {
  return std::make_unique<SimbodyTissue>(scene, parameters);
}

}  // namespace rb
