#include "simbody/simbody_tissue.h"

#include <Simbody.h>
#include <simbody/internal/ForceSubsystemGuts.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "retractbench/common/error.h"
#include "simbody/sheet_forces.h"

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
      {"integrator", "1", 0, 4, 0, false, true,
       "0: semi-explicit Euler, udot = F/m with F evaluated by the force subsystem on the "
       "State's q and u, no realisation (fastest; the same bits as 4); "
       "1: semi-explicit Euler, udot from realize(Acceleration); "
       "2: SimTK::SemiExplicitEulerIntegrator (fixed step); "
       "3: SimTK::SemiExplicitEuler2Integrator (error-controlled, uses accuracy); "
       "4: semi-explicit Euler, udot = F/m read from realize(Dynamics)"},
      {"accuracy", "1", 1e-6, 1, 1e-2, false, false, "relative accuracy of integrator 3"},
      {"settle_tolerance", "N", 1e-10, 1e-4, 1e-6, false, false,
       "LocalEnergyMinimizer convergence tolerance (its finest rung)"},
      {"settle_max_s", "s", 0, 30, 1, false, false,
       "longest simulated time of the dynamic check after energy minimisation"},
  };
}

namespace {

// The State's q, u and udot are contiguous; element access through SimTK::Vector::operator[] is
// an out-of-line call per element (about 15% of a step in a profile), so loops use the raw data.
const double* Data(const SimTK::Vector& v) { return v.getContiguousScalarData(); }
double* Data(SimTK::Vector& v) { return v.updContiguousScalarData(); }

// The flap's forces (sheet_forces.h) as a Simbody force subsystem: at Stage::Dynamics it adds
// every free node's force to the system's mobility forces (for a Translation mobilizer on Ground
// with identity frames, the generalised force is the force itself). A Force::Custom in a
// GeneralForceSubsystem did the same through per-evaluation scratch arrays that Simbody zeroes
// and adds into the system's arrays element by element: 10% of a grasped step in a profile.
// Gravity is here too, rather than in a Force::UniformGravity, because grasped particles must
// feel no force at all: they move at the velocity the backend sets (see SimbodyTissue::Step).
class SheetForceGuts final : public SimTK::ForceSubsystem::Guts {
 public:
  explicit SheetForceGuts(const SheetForces* forces)
      : SimTK::ForceSubsystem::Guts("retractbench sheet forces", "1"), forces_(forces) {}

  SheetForceGuts* cloneImpl() const override { return new SheetForceGuts(*this); }

  int realizeSubsystemDynamicsImpl(const SimTK::State& state) const override {
    SimTK::Vector& f = getMultibodySystem().updMobilityForces(state, SimTK::Stage::Dynamics);
    if (!f.hasContiguousData() || f.size() != state.getNU()) {
      throw Error("simbody: internal error: mobility forces are not contiguous");
    }
    forces_->AddForces(Data(state.getQ()), Data(state.getU()), Data(f));
    return 0;
  }

  SimTK::Real calcPotentialEnergy(const SimTK::State& state) const override {
    return forces_->PotentialEnergy(Data(state.getQ()));
  }

 private:
  const SheetForces* forces_;  // owned by the backend, which outlives the system
};

class SheetForceSubsystem : public SimTK::ForceSubsystem {
 public:
  SheetForceSubsystem(SimTK::MultibodySystem& system, const SheetForces* forces) {
    adoptSubsystemGuts(new SheetForceGuts(forces));
    system.addForceSubsystem(*this);
  }
};

SheetForceOptions MakeSheetForceOptions(const Parameters& p, double substep) {
  SheetForceOptions o;
  o.stretch_stiffness = p.Get("stretch_stiffness");
  o.shear_stiffness = p.Get("shear_stiffness");
  o.bend_stiffness = p.Get("bend_stiffness");
  o.link_damping = p.Get("link_damping");
  o.plate_bending = p.Get("plate_bending");
  o.mass_damping = p.Get("mass_damping");
  o.contact_stiffness = p.Get("contact_stiffness");
  o.contact_damping = p.Get("contact_damping");
  o.friction = p.Get("friction");
  o.slip_speed = p.Get("slip_speed_mm_s") * 1e-3;
  o.contact_offset = p.Get("contact_offset_mm") * 1e-3;
  // The fixed-step substep; integrator 3 chooses its own steps (at most step_s) and its error
  // control shortens them if the cap is too loose for them.
  o.max_friction_rate = 0.5 / substep;
  return o;
}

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
        sheet_(lattice_, scene, MakeSheetForceOptions(params, h_)),
        matter_(system_),
        forces_(system_, &sheet_) {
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
    sheet_.SetIndex(model_.q);
    model_.inv_mass.assign(state_.getNU(), 0.0);
    for (int i = 0; i < model_.n; ++i) {
      const int k = model_.q[i];
      if (k < 0) continue;
      for (int j = 0; j < 3; ++j) model_.inv_mass[k + j] = 1.0 / model_.mass[i];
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
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d& x = lattice_.draped[i];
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
  // its limit (0.47 ms) 10% below the measured one. Re-measured on the calibrated set
  // (2026-12-16, check switched off): 8 substeps fail the conformance suite's drag and release,
  // so the check is not what keeps the count at 9 (docs/PERFORMANCE.md).
  void CheckStability() const {
    if (integrator_ == 3) return;  // error-controlled: picks its own step
    const double w2 = sheet_.MaxOmegaSquaredBound();
    const double gamma = sheet_.MaxDampingRate();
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
    if (integrator_ == 2 || integrator_ == 3) {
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
    if (integrator_ == 0) {
      // Integrator 4 without Simbody's realisation. For lone Translation particles on Ground its
      // Position, Velocity and Dynamics stages compute identity kinematics, zero the force arrays
      // and let the force subsystem add into them: ~390 k of a substep's ~580 k instructions
      // (docs/PERFORMANCE.md), for nothing the step uses. This calls the same AddForces on the
      // same q and u into a zeroed array, so the result is bit-identical to 4 (a test checks).
      // updQ() and updU() invalidate every cache entry at Position and above, as each substep's
      // writes did before, so a later realisation recomputes from these q and u.
      double* u = Data(state_.updU());
      double* q = Data(state_.updQ());
      const double* inv_m = model_.inv_mass.data();
      for (int s = 0; s < substeps_; ++s) {
        std::fill(udot_.begin(), udot_.end(), 0.0);
        sheet_.AddForces(q, u, udot_.data());
        for (int k = 0; k < nu; ++k) u[k] += h_ * (udot_[k] * inv_m[k]);
        for (int k = 0; k < nu; ++k) q[k] += h_ * u[k];
      }
      return;
    }
    for (int s = 0; s < substeps_; ++s) {
      if (integrator_ == 4) {
        // Each particle's mass matrix is m*I, so udot = F/m exactly: read the forces at the
        // Dynamics stage and skip the Acceleration stage, whose articulated-body inertias and
        // two tree sweeps cost a third of a substep and only re-derive F/m for lone particles.
        system_.realize(state_, SimTK::Stage::Dynamics);
        const double* f = Data(system_.getMobilityForces(state_, SimTK::Stage::Dynamics));
        const double* inv_m = model_.inv_mass.data();
        for (int k = 0; k < nu; ++k) udot_[k] = f[k] * inv_m[k];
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
    sheet_.SetDriven(model_.driven);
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

  // Per node: its q (and u) index (-1 pinned), body, mass, whether driven, pinned position.
  struct Nodes {
    int n = 0;
    std::vector<int> q;
    std::vector<SimTK::MobilizedBodyIndex> body;
    std::vector<double> mass;        // kg
    std::vector<double> inv_mass;    // 1/kg, per u index
    std::vector<char> driven;        // pinned or grasped: gets no force, moves kinematically
    std::vector<Eigen::Vector3d> fixed_x;  // positions of pinned nodes, m
  };
  Nodes model_;
  SheetForces sheet_;  // before system_: the force subsystem owned by system_ reads it
  SimTK::MultibodySystem system_;
  SimTK::SimbodyMatterSubsystem matter_;
  SheetForceSubsystem forces_;
  SimTK::State state_;
  std::unique_ptr<SimTK::Integrator> integ_;  // integrators 2 and 3 only
  std::vector<double> udot_;                  // scratch: forces (integrator 0), udot (1 and 4)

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
