#include "simbody/simbody_tissue.h"

#include <Simbody.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "retractbench/common/error.h"
#include "simbody/sheet_forces.h"
#include "simbody/simbody_elements.h"

namespace rb {

std::vector<ParameterSpec> SimbodyParameterSpecs() {
  // Hand-set defaults: a soft silicone of E = 70 kPa, nu = 0.47, t = 3 mm (Ecoflex 00-30-like,
  // unverified datasheet values; docs/calibration.md). A square lattice with diagonals has an
  // in-plane stiffness of about the structural spring constant, independent of spacing, so
  // k ~ E*t = 210 N/m; bending D = E t^3 / (12 (1 - nu^2)) = 2.0e-4 N*m. Stiffer sheets need
  // more substeps (the constructor says how many). Calibrated parameters have lower bounds above
  // zero: calibrate fits them on log scales.
  return {
      {"stretch_stiffness", "N/m", 1, 5000, 210, true, false,
       "spring constant of an interior structural link (membrane stiffness ~ E*t); border links "
       "get half"},
      {"shear_stiffness", "N/m", 0.1, 5000, 70, true, false, "spring constant of the diagonal links"},
      {"bend_stiffness", "N/m", 0, 1000, 0, false, false,
       "spring constant of the two-hop bending links (chord-length links: cloth-like, off by "
       "default; plate_bending replaces them); border links get half"},
      {"plate_bending", "N*m", 1e-7, 1e-2, 2.0e-4, true, false,
       "flexural rigidity D of the plate-bending hinges (sheet_elasticity.h)"},
      {"link_damping", "N*s/m", 0, 0.05, 0.003, false, false,
       "damper along structural and shear links, on their relative speed (in the membrane's "
       "Force::Custom)"},
      {"global_damping", "N*s/m", 0, 0.01, 1e-4, false, false,
       "Simbody Force::GlobalDamper: force -global_damping * velocity on every node (drag; "
       "1e-4 is 5/s on an interior node of the 21 x 21 flap, twice that on its half-mass "
       "border nodes)"},
      {"contact_stiffness", "N/m", 1, 10000, 60, false, false,
       "penalty stiffness against kidney and tumour of a node with a full cell of area (border "
       "nodes get their area's share)"},
      {"contact_damping", "N*s/m", 0, 0.5, 0.01, false, false,
       "normal damper while in contact, per full cell (only pushes, never pulls)"},
      {"friction", "1", 0.01, 1.5, 0.5, true, false,
       "Coulomb friction coefficient against kidney and tumour (regularised)"},
      {"slip_speed_mm_s", "mm/s", 0.01, 100, 5, false, false,
       "tangential speed at which friction reaches its Coulomb value (regularisation)"},
      {"contact_offset_mm", "mm", 0, 5, 1.5, false, false,
       "node-to-surface distance at which contact starts (half the flap thickness keeps the "
       "mid-surface off the kidney)"},
      {"nodes_x", "1", 5, 101, 17, false, true, "lattice nodes along the flap's x extent"},
      {"nodes_y", "1", 5, 101, 17, false, true, "lattice nodes along the flap's y extent"},
      {"step_s", "s", 1e-3, 0.1, 1.0 / 240, false, false, "simulated time per environment step"},
      {"substeps", "1", 1, 400, 14, false, true,
       "integrator 0's fixed steps per environment step; also sets the friction cap's step"},
      {"integrator", "1", 0, 2, 0, false, true,
       "0: SimTK::SemiExplicitEulerIntegrator, fixed step step_s / substeps; "
       "1: SimTK::SemiExplicitEuler2Integrator (error-controlled, uses accuracy); "
       "2: SimTK::RungeKuttaMersonIntegrator (error-controlled, uses accuracy)"},
      {"accuracy", "1", 1e-8, 1, 1e-3, false, false,
       "accuracy of integrators 1 and 2 (Simbody's error norm: absolute, metres and m/s)"},
      {"settle_tolerance", "N", 1e-10, 1e-4, 1e-6, false, false,
       "LocalEnergyMinimizer convergence tolerance (its finest rung)"},
      {"settle_max_s", "s", 0, 30, 1, false, false,
       "longest simulated time of the dynamic check after energy minimisation"},
  };
}

namespace {

constexpr double kGravity = 9.81;  // m/s^2, along -z

const double* Data(const SimTK::Vector& v) { return v.getContiguousScalarData(); }
double* Data(SimTK::Vector& v) { return v.updContiguousScalarData(); }

SheetForceOptions MakeSheetForceOptions(const Parameters& p) {
  SheetForceOptions o;
  o.stretch_stiffness = p.Get("stretch_stiffness");
  o.shear_stiffness = p.Get("shear_stiffness");
  o.bend_stiffness = p.Get("bend_stiffness");
  o.link_damping = p.Get("link_damping");
  o.plate_bending = p.Get("plate_bending");
  o.contact_stiffness = p.Get("contact_stiffness");
  o.contact_damping = p.Get("contact_damping");
  o.friction = p.Get("friction");
  o.slip_speed = p.Get("slip_speed_mm_s") * 1e-3;
  o.contact_offset = p.Get("contact_offset_mm") * 1e-3;
  // Friction may at most halve a node's sliding speed per fixed step (sheet_forces.cpp); the
  // error-controlled integrators are held to steps no longer than that too (see MakeIntegrator).
  o.max_friction_rate = 0.5 / (p.Get("step_s") / p.GetInt("substeps"));
  return o;
}

class SimbodyTissue final : public TissueBackend {
 public:
  SimbodyTissue(const Scene& scene, const Parameters& params)
      : params_(params),
        lattice_(MakeFlapLattice(scene, params.GetInt("nodes_x"), params.GetInt("nodes_y"))),
        substeps_(params.GetInt("substeps")),
        step_(params.Get("step_s")),
        h_(step_ / substeps_),
        integrator_(params.GetInt("integrator")),
        sheet_(lattice_, scene, MakeSheetForceOptions(params)),
        matter_(system_),
        forces_(system_) {
    BuildModel();
    CheckStability();
    state_ = system_.realizeTopology();
    system_.realizeModel(state_);
    q_index_.assign(lattice_.size(), -1);
    for (int i = 0; i < lattice_.size(); ++i) {
      if (lattice_.is_pinned[i]) continue;
      const SimTK::MobilizedBody& b = matter_.getMobilizedBody(body_[i]);
      q_index_[i] = b.getFirstQIndex(state_);
      if (int(b.getFirstUIndex(state_)) != q_index_[i]) {
        throw Error("simbody: internal error: particle q and u indices differ");
      }
    }
    sheet_.SetIndex(q_index_);
    MakeIntegrator();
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
    state_ = integ_->getState();
    state_.updU() = 0;
    // The rest shape is a minimum of the potential energy (springs, bending, gravity, contact),
    // found by Simbody's LocalEnergyMinimizer; friction and damping vanish at rest. Then a
    // dynamic check with the integrator until the free nodes' mean speed stays below 0.05 mm/s
    // for 30 steps.
    Minimize(params_.Get("settle_tolerance"));
    state_.setTime(0);
    integ_->initialize(state_);
    Refresh(state_);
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
    const SimTK::State& state = integ_->getState();
    TissueState s;
    s.x = x_;
    s.v.assign(lattice_.size(), Eigen::Vector3d::Zero());
    const double* u = Data(state.getU());
    for (int i = 0; i < lattice_.size(); ++i) {
      const int k = q_index_[i];
      if (k >= 0) s.v[i] = {u[k], u[k + 1], u[k + 2]};
    }
    s.grasped = grasped_;
    s.offsets = offsets_;
    s.time = state.getTime();
    return s;
  }

  // The State's q, u and time from `s`, the grasp's Motions enabled for s.grasped and holding
  // each grasped node at its position and velocity, and the integrator started from it: the
  // same State, to the bit, as the one the saving run's integrator held (test: conformance).
  void Restore(const TissueState& s) override {
    CheckRestorable(s, lattice_, "simbody");
    if (started_) state_ = integ_->getState();  // keeps the Motions' enabled flags
    SetGrasp(s.grasped, s.offsets);
    double* q = Data(state_.updQ());
    double* u = Data(state_.updU());
    for (int i = 0; i < lattice_.size(); ++i) {
      const int k = q_index_[i];
      if (k < 0) continue;
      for (int j = 0; j < 3; ++j) {
        q[k + j] = s.x[i][j];
        u[k + j] = s.v[i][j];
      }
    }
    state_.setTime(s.time);
    Refresh(state_);
    HoldGrasped(s.v);
    integ_->initialize(state_);
    started_ = true;
  }

  void Grasp(const std::vector<int>& nodes, const Eigen::Vector3d& tip) override {
    std::vector<int> sorted = nodes;
    std::sort(sorted.begin(), sorted.end());
    sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
    std::vector<int> grasped;
    std::vector<Eigen::Vector3d> offsets;
    for (int i : sorted) {
      if (i < 0 || i >= lattice_.size()) throw Error("simbody: grasp of a node out of range");
      if (lattice_.is_pinned[i]) continue;
      grasped.push_back(i);
      offsets.push_back(x_[i] - tip);
    }
    Restart([&] {
      SetGrasp(grasped, offsets);
      HoldGrasped(std::vector<Eigen::Vector3d>(lattice_.size(), Eigen::Vector3d::Zero()));
    });
  }

  void Release() override {
    if (grasped_.empty()) return;
    Restart([&] { SetGrasp({}, {}); });
  }

  const std::vector<int>& grasped() const override { return grasped_; }

  void Step(const Eigen::Vector3d& tip) override {
    // Each grasped node's Motion runs straight from where it is to tip + offset over the step.
    // The integrator evaluates a Motion afresh at every one of its steps (each changes the time),
    // so the new segments need no cache invalidation; the State it holds from the last step was
    // realised with the old segments, whose end values the new ones start from.
    const double t0 = integ_->getTime(), t1 = t0 + step_;
    for (size_t g = 0; g < grasped_.size(); ++g) {
      const int i = grasped_[g];
      const SimTK::Vec3 start(x_[i].x(), x_[i].y(), x_[i].z());
      const Eigen::Vector3d end = tip + offsets_[g];
      const SimTK::Vec3 goal(end.x(), end.y(), end.z());
      segment_[i] = {start, goal, (goal - start) / step_, t0, t1};
    }
    // An error-controlled integrator's step-size history is not part of the State: restarting
    // it every step makes the step a function of the State alone (bit-exact Save/Restore).
    if (integrator_ != 0) integ_->initialize(integ_->getState());
    while (integ_->getTime() < t1) integ_->stepTo(t1);
    Refresh(integ_->getState());
  }

  const std::vector<Eigen::Vector3d>& positions() const override { return x_; }

  double KineticEnergy() const override {
    const double* u = Data(integ_->getState().getU());
    double e = 0;
    for (int i = 0; i < lattice_.size(); ++i) {
      const int k = q_index_[i];
      if (k < 0 || segment_held_[i]) continue;
      e += 0.5 * lattice_.mass[i] * (u[k] * u[k] + u[k + 1] * u[k + 1] + u[k + 2] * u[k + 2]);
    }
    return e;
  }

 private:
  void BuildModel() {
    const int n = lattice_.size();
    body_.assign(n, SimTK::MobilizedBodyIndex());
    segment_.assign(n, GraspSegment());
    segment_held_.assign(n, 0);
    SimTK::Force::Gravity gravity(forces_, matter_, -SimTK::ZAxis, kGravity);
    // Gravity's energy is measured from the draped flap's mean height: energies near rest stay
    // small, so the minimiser's line search can resolve the differences it compares.
    double z_mean = 0;
    for (const Eigen::Vector3d& x : lattice_.draped) z_mean += x.z() / n;
    gravity.setDefaultZeroHeight(z_mean);
    if (params_.Get("global_damping") > 0) {
      SimTK::Force::GlobalDamper(forces_, matter_, params_.Get("global_damping"));
    }
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d& x = lattice_.draped[i];
      const SimTK::Body::Rigid body(
          SimTK::MassProperties(lattice_.mass[i], SimTK::Vec3(0), SimTK::Inertia(0)));
      if (lattice_.is_pinned[i]) {
        // Welded to Ground where it lies: no degrees of freedom.
        SimTK::MobilizedBody::Weld w(matter_.Ground(), SimTK::Transform(SimTK::Vec3(x.x(), x.y(), x.z())),
                                     body, SimTK::Transform());
        body_[i] = w.getMobilizedBodyIndex();
        continue;
      }
      // Parent Ground, identity frames, no children: Simbody builds its fast lone-particle node.
      SimTK::MobilizedBody::Translation p(matter_.Ground(), SimTK::Transform(), body,
                                          SimTK::Transform());
      p.setDefaultTranslation(SimTK::Vec3(x.x(), x.y(), x.z()));
      body_[i] = p.getMobilizedBodyIndex();
      AddGraspMotion(p, &segment_[i]);
    }
    AddLatticeForce(forces_, &sheet_, LatticeForceKind::kElastic);
    AddLatticeForce(forces_, &sheet_, LatticeForceKind::kContact);
  }

  void MakeIntegrator() {
    if (integrator_ == 0) {
      integ_ = std::make_unique<SimTK::SemiExplicitEulerIntegrator>(system_, h_);
    } else {
      if (integrator_ == 1) {
        integ_ = std::make_unique<SimTK::SemiExplicitEuler2Integrator>(system_);
      } else {
        integ_ = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(system_);
      }
      integ_->setAccuracy(params_.Get("accuracy"));
      integ_->setMaximumStepSize(step_);
    }
    // stepTo must end exactly at the step's end, not return a state interpolated back to it.
    integ_->setAllowInterpolation(false);
  }

  // LocalEnergyMinimizer (L-BFGS) from loose to tight tolerance, each rung starting where the
  // last ended. Its line search gives up ("more than 20 function evaluations") once the energy
  // differences it compares reach round-off, and a failed call leaves the state untouched. So a
  // failed rung keeps the previous rung's result; the dynamic check in Settle() does the rest.
  void Minimize(double tolerance) {
    for (double tol = 1e-3;; tol = std::max(tol * 0.1, tolerance)) {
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
  // refuse a fixed step that is too long, naming the parameter to change, rather than let the
  // flap explode. Gershgorin overestimates omega^2 here; the check scales the bound by 0.85
  // (measured on the former semi-explicit Euler of this backend: 0.50 ms stable, 0.52 ms not).
  void CheckStability() const {
    if (integrator_ != 0) return;  // error-controlled: picks its own steps
    const double w2 = sheet_.MaxOmegaSquaredBound();
    const double min_mass = *std::min_element(lattice_.mass.begin(), lattice_.mass.end());
    const double gamma = sheet_.MaxDampingRate(params_.Get("global_damping") / min_mass);
    const double h_max = std::min(2.0 / std::sqrt(0.85 * w2), 2.0 / gamma);
    if (h_ > h_max) {
      std::ostringstream msg;
      msg << "simbody: parameter 'substeps': " << substeps_ << " substeps of step_s " << step_
          << " s give " << h_ * 1e3 << " ms, above the stability limit " << h_max * 1e3
          << " ms of these stiffness, damping and masses; expected substeps >= "
          << static_cast<int>(std::ceil(step_ / h_max));
      throw Error(msg.str());
    }
  }

  // Enables the grasp Motion of exactly the nodes in `nodes` (an Instance-stage change).
  void SetGrasp(const std::vector<int>& nodes, const std::vector<Eigen::Vector3d>& offsets) {
    std::vector<char> held(lattice_.size(), 0);
    for (int i : nodes) held[i] = 1;
    for (int i = 0; i < lattice_.size(); ++i) {
      if (held[i] == segment_held_[i]) continue;
      const SimTK::Motion& motion = matter_.getMobilizedBody(body_[i]).getMotion();
      if (held[i]) {
        motion.enable(state_);
      } else {
        motion.disable(state_);
      }
      segment_held_[i] = held[i];
    }
    grasped_ = nodes;
    offsets_ = offsets;
  }

  // Until the next Step, a grasped node's Motion holds it where it is, at velocity v[node]: a
  // segment that ended now.
  void HoldGrasped(const std::vector<Eigen::Vector3d>& v) {
    const double t = state_.getTime();
    for (int i : grasped_) {
      const SimTK::Vec3 x(x_[i].x(), x_[i].y(), x_[i].z());
      segment_[i] = {x, x, SimTK::Vec3(v[i].x(), v[i].y(), v[i].z()), t - step_, t};
    }
    state_.invalidateAllCacheAtOrAbove(SimTK::Stage::Time);
  }

  // Applies `change` to a copy of the integrator's State and restarts the integrator from it.
  template <class F>
  void Restart(F change) {
    state_ = integ_->getState();
    change();
    integ_->initialize(state_);
  }

  double FreeMass() const {
    double m = 0;
    for (int i = 0; i < lattice_.size(); ++i) m += lattice_.is_pinned[i] ? 0 : lattice_.mass[i];
    return m;
  }

  void Refresh(const SimTK::State& state) {
    x_.resize(lattice_.size());
    const double* q = Data(state.getQ());
    for (int i = 0; i < lattice_.size(); ++i) {
      const int k = q_index_[i];
      x_[i] = k < 0 ? lattice_.draped[i] : Eigen::Vector3d(q[k], q[k + 1], q[k + 2]);
    }
  }

  Parameters params_;
  FlapLattice lattice_;
  int substeps_;
  double step_;  // s per environment step
  double h_;     // s per fixed step (integrator 0)
  int integrator_;

  // Read by the system's elements, so declared (and built) before it and destroyed after it.
  SheetForces sheet_;
  std::vector<GraspSegment> segment_;  // per node: its grasp Motion's path
  SimTK::MultibodySystem system_;
  SimTK::SimbodyMatterSubsystem matter_;
  SimTK::GeneralForceSubsystem forces_;
  std::unique_ptr<SimTK::Integrator> integ_;  // holds the live State
  SimTK::State state_;                        // scratch for changes between steps
  bool started_ = false;                      // integ_ has been initialised

  std::vector<SimTK::MobilizedBodyIndex> body_;  // per node
  std::vector<int> q_index_;                     // per node: first q (= u) index, -1 pinned
  std::vector<char> segment_held_;               // per node: its grasp Motion is enabled
  std::vector<int> grasped_;
  std::vector<Eigen::Vector3d> offsets_;
  std::vector<Eigen::Vector3d> x_;
  TissueState rest_;
};

}  // namespace

std::unique_ptr<TissueBackend> MakeSimbodyTissue(const Scene& scene, const Parameters& parameters) {
  return std::make_unique<SimbodyTissue>(scene, parameters);
}

}  // namespace rb
