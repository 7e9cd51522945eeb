#pragma once
// Elastic energies of the flap lattice, shared by the backends: springs on the stretch and shear
// links (the membrane) and discrete plate bending. Force-based backends (Simbody) add the
// forces; position-based ones (Bullet) project them with XPBD (Macklin, Mueller, Chentanez,
// "XPBD: position-based simulation of compliant constrained dynamics", MIG 2016), whose
// compliance gives the same energies physical units (N/m, N*m) instead of an iteration-dependent
// stiffness factor.
//
// Why plate bending: the lattice's two-hop links resist bending only through their chord, which
// shortens at second order in the bending angle, so a flap of them hangs like cloth; a 3 mm
// silicone sheet holds its shape over a bending length (D / (rho g t))^(1/3) of 1-2 cm
// (docs/calibration.md). A hinge is a straight triple of nodes a - b - c (along x, y or a cell
// diagonal); its value is the normal component of the second difference,
//     C = n_b . (x_a - 2 x_b + x_c) - C_rest,
// n_b the node's normal (from its neighbours' positions: central differences, one-sided on the
// border; unit length in the flat sheet, fading where the sheet folds flat) and C_rest the value in the draped (stress-free) shape, so it measures change of
// curvature and is invariant to rigid motion. The energy
//     E = sum_h 0.5 * D * w_h * C_h^2,   w_h = A_b / (1.5 h^4),
// approximates the plate energy D/2 kappa^2 per unit area (A_b the node's share of the sheet, h
// the hinge's node spacing; the 1.5 makes cylindrical bending exact over the four hinge
// directions; twist comes out ~1.3x an isotropic plate's).
#include <Eigen/Core>
#include <vector>

#include "retractbench/backends/flap.h"

namespace rb {

// ---- membrane ----

// The share of a full cell's material a link carries: 1/2 along the flap's border, else 1 (as
// border nodes carry half a cell of mass).
double LinkShare(const FlapLattice& lattice, const FlapLink& link);

struct SheetSpring {
  int a = 0, b = 0;
  double rest = 0;  // m
  double k = 0;     // N/m
};

// The stretch links at stretch_k and the shear links at shear_k (N/m), border links at half.
std::vector<SheetSpring> MakeSheetSprings(const FlapLattice& lattice, double stretch_k, double shear_k);

// One Gauss-Seidel XPBD sweep over the springs for a time step dt (s), moving x in place: in
// order, or in reverse order if `reverse` (alternating the two carries a load across the sheet
// both ways, as symmetric Gauss-Seidel does). inv_mass per node (0: pinned or driven, not moved).
// *lambda holds each spring's accumulated multiplier: zero it at the start of the step, keep it
// across that step's sweeps.
void ProjectSprings(const std::vector<SheetSpring>& springs, double dt,
                    const std::vector<double>& inv_mass, std::vector<double>* lambda,
                    std::vector<Eigen::Vector3d>* x, bool reverse = false);

// ---- plate bending ----

struct BendingHinge {
  int a = 0, b = 0, c = 0;            // b in the middle
  int xl = 0, xr = 0, yd = 0, yu = 0;  // b's normal from m = (x_xr - x_xl) x (x_yu - x_yd)
  double eps2 = 0;     // m^4: (fade |m| of the flat sheet)^2, see sheet_elasticity.cpp
  double rest = 0;     // C of the draped (stress-free) shape, m
  double weight = 0;   // w_h, 1/m^2: the hinge's stiffness is D * weight (N/m)
};

// Every hinge of the lattice whose three nodes are not all pinned, in a fixed order.
std::vector<BendingHinge> MakeBendingHinges(const FlapLattice& lattice);

// C of one hinge (m) at positions x.
double HingeValue(const BendingHinge& h, const std::vector<Eigen::Vector3d>& x);

// C and its exact gradient (the normal's dependence on the neighbours included): the nodes it
// depends on, each once, with dC/dx of that node.
struct HingeGradient {
  int count = 0;
  int node[7] = {};
  Eigen::Vector3d g[7];
};
double HingeValueAndGradient(const BendingHinge& h, const std::vector<Eigen::Vector3d>& x,
                             HingeGradient* gradient);

// The bending energy sum_h 0.5 D w_h C_h^2 (J) for rigidity D (N*m).
double BendingEnergy(const std::vector<BendingHinge>& hinges, double rigidity,
                     const std::vector<Eigen::Vector3d>& x);

// Adds the bending forces -dE/dx (N) to *f and returns the energy (J). The exact gradient makes
// them conservative: with the normals held fixed (the Gauss-Newton part only) a released flap
// kept ringing, the forces doing work around closed paths.
double AddBendingForces(const std::vector<BendingHinge>& hinges, double rigidity,
                        const std::vector<Eigen::Vector3d>& x, std::vector<Eigen::Vector3d>* f);

// Hinge h's normal n_b at positions x (it depends only on the middle node b: every hinge at b
// has the same).
Eigen::Vector3d HingeNormal(const BendingHinge& h, const std::vector<Eigen::Vector3d>& x);

// Each hinge's normal n_b at positions x, into *normals (one per hinge).
void HingeNormals(const std::vector<BendingHinge>& hinges, const std::vector<Eigen::Vector3d>& x,
                  std::vector<Eigen::Vector3d>* normals);

// One Gauss-Seidel XPBD sweep of the bending energy over the hinges (compliance
// 1 / (D w_h dt^2)), with the normals held at `normals` (from HingeNormals; the Bullet backend
// refreshes them every fourth sweep): the Gauss-Newton form of the constraint, whose gradient
// (n, -2n, n) touches three nodes instead of seven. With the exact gradient Bullet's grasped
// step ran at 520/s instead of ~1,290/s. Arguments as ProjectSprings.
void ProjectBending(const std::vector<BendingHinge>& hinges, double rigidity, double dt,
                    const std::vector<double>& inv_mass, const std::vector<Eigen::Vector3d>& normals,
                    std::vector<double>* lambda, std::vector<Eigen::Vector3d>* x,
                    bool reverse = false);

}  // namespace rb
