#include "simbody/simbody_elements.h"

#include <algorithm>

#include "retractbench/common/error.h"

namespace rb {
namespace {

// Force::Custom hands every element its own zeroed mobility-force vector and adds it into the
// system's; a lone particle's generalised force is its force, so SheetForces writes straight in.
class LatticeForceImpl final : public SimTK::Force::Custom::Implementation {
 public:
  LatticeForceImpl(const SheetForces* sheet, LatticeForceKind kind) : sheet_(sheet), kind_(kind) {}

  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>&,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobility_forces) const override {
    if (!mobility_forces.hasContiguousData() || !state.getQ().hasContiguousData() ||
        !state.getU().hasContiguousData()) {
      throw Error("simbody: internal error: q, u or mobility forces are not contiguous");
    }
    const double* q = state.getQ().getContiguousScalarData();
    const double* u = state.getU().getContiguousScalarData();
    double* f = mobility_forces.updContiguousScalarData();
    if (kind_ == LatticeForceKind::kElastic) {
      sheet_->AddElasticForces(q, u, f);
    } else {
      sheet_->AddContactForces(q, u, f);
    }
  }

  SimTK::Real calcPotentialEnergy(const SimTK::State& state) const override {
    const double* q = state.getQ().getContiguousScalarData();
    return kind_ == LatticeForceKind::kElastic ? sheet_->ElasticEnergy(q) : sheet_->ContactEnergy(q);
  }

 private:
  const SheetForces* sheet_;  // owned by the backend
  LatticeForceKind kind_;
};

// q(t) = (1 - s) start + s goal with s = (t - t0) / (t1 - t0) clamped to [0, 1]: exactly `start`
// at t0 and exactly `goal` at t1 (no round-off from start + (goal - start)).
class GraspMotionImpl final : public SimTK::Motion::Custom::Implementation {
 public:
  explicit GraspMotionImpl(const GraspSegment* segment) : segment_(segment) {}

  SimTK::Motion::Level getLevel(const SimTK::State&) const override {
    return SimTK::Motion::Position;
  }

  void calcPrescribedPosition(const SimTK::State& state, int nq, SimTK::Real* q) const override {
    const GraspSegment& g = *segment_;
    const double s = std::clamp((state.getTime() - g.t0) / (g.t1 - g.t0), 0.0, 1.0);
    for (int j = 0; j < nq; ++j) q[j] = (1 - s) * g.start[j] + s * g.goal[j];
  }

  void calcPrescribedPositionDot(const SimTK::State&, int nq, SimTK::Real* qdot) const override {
    for (int j = 0; j < nq; ++j) qdot[j] = segment_->velocity[j];
  }

  void calcPrescribedPositionDotDot(const SimTK::State&, int nq, SimTK::Real* qdotdot) const override {
    for (int j = 0; j < nq; ++j) qdotdot[j] = 0;
  }

 private:
  const GraspSegment* segment_;  // owned by the backend
};

}  // namespace

// Simbody's handles take ownership of a heap-allocated implementation (its API has no other way).
SimTK::Force::Custom AddLatticeForce(SimTK::GeneralForceSubsystem& forces, const SheetForces* sheet,
                                     LatticeForceKind kind) {
  return SimTK::Force::Custom(forces, new LatticeForceImpl(sheet, kind));
}

SimTK::Motion::Custom AddGraspMotion(SimTK::MobilizedBody& particle, const GraspSegment* segment) {
  SimTK::Motion::Custom motion(particle, new GraspMotionImpl(segment));
  motion.setDisabledByDefault(true);
  return motion;
}

}  // namespace rb
