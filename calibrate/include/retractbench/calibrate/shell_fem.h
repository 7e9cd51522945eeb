#pragma once
// A quasi-static finite-element model of a thin hyperelastic sheet, independent of every tissue
// backend (it shares only the scene's rigid shapes): the phantom reference that calibration fits
// the backends to. The sheet is a structured nu x nv grid over flat-sheet (material) coordinates
// with a stress-free reference surface given per node (the flap cast in place on the kidney).
//  * membrane: compressible Neo-Hookean, linear triangles (two per grid cell), plane stress
//    W = mu/2 (I1 - 2 - 2 ln J) + lambda'/2 (ln J)^2 per unit reference area times thickness,
//    lambda' = 2 mu lambda / (lambda + 2 mu) (the plane-stress Lame constant, so the small-strain
//    limit is linear plane-stress elasticity);
//  * bending: Koiter's small-strain, large-rotation plate energy D/2 [nu tr(P)^2 + (1-nu) tr(P^2)],
//    P = A^-1 (b - b_ref), b_ab = n . x_,ab the second fundamental form from central finite
//    differences on the grid, A the reference metric, D = E t^3 / (12 (1 - nu^2));
//  * gravity on lumped node masses, and frictionless penalty contact of the mid-surface, offset by
//    half the thickness, against rigid ellipsoids and spheres (smooth distance estimate; one
//    penalty per obstacle, so the energy stays smooth where two obstacles meet);
//  * fixed (pinned or prescribed) nodes.
// Static equilibrium = the minimum of the total potential energy, found by a projected Newton
// method (exact membrane Hessians, projected element by element onto the PSD cone when the sum is
// not positive definite; Gauss-Newton for contact, and for bending until it stalls)
// with a sparse Cholesky solve and a backtracking line search.
#include <string>
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <array>
#include <vector>

#include "retractbench/backends/scene.h"

namespace rb {

struct ShellMaterial {
  // The silicone tissue of the same group's SOFA retraction scene (sofa_env, tissue "from
  // PMC3966138 without thinner"; docs/calibration.md).
  double youngs_modulus = 27040;  // Pa
  double poisson_ratio = 0.4287;  // 1
  double density = 1070;         // kg/m^3
  double thickness = 3e-3;       // m

  bool IsValid(std::string* why) const;
};

struct ShellFemOptions {
  double gravity = 9.81;               // m/s^2, along -z
  double contact_stiffness = 1e7;      // Pa/m: pressure per metre of penetration
  int max_iterations = 300;            // Newton iterations per Solve
  double step_tolerance = 1e-10;       // m: converged when a full Newton step moves no node more
  // Or when no free DOF feels a net force above this fraction of the heaviest node's weight.
  double relative_force_tolerance = 1e-5;
  // A bending stencil is outside the model's domain (its finite-difference normal is meaningless)
  // when a central chord shrinks below this fraction of its reference length (the sheet folded
  // back at that node: a 3 mm sheet cannot bend that sharply over two cells) or the sine of the
  // angle between the two chords below this fraction of its reference value; such a state has
  // infinite energy, as an inverted triangle does, so the line search never enters it.
  double min_stencil_ratio = 0.5;      // 1

  bool IsValid(std::string* why) const;
};

struct ShellSolveReport {
  int iterations = 0;
  double energy = 0;          // J
  double max_force = 0;       // N, largest residual force on a free DOF
  bool converged = false;
  std::string failure;        // why not converged, if the solve gave up (empty otherwise)
};

class ShellFem {
 public:
  // reference: nu * nv stress-free positions, index iv * nu + iu, at material coordinates
  // material_min + (iu * hu, iv * hv). nu, nv >= 3.
  ShellFem(int nu, int nv, Eigen::Vector2d material_min, Eigen::Vector2d material_max,
           std::vector<Eigen::Vector3d> reference, ShellMaterial material,
           ShellFemOptions options = {});

  void AddObstacle(const Ellipsoid& e) { ellipsoids_.push_back(e); }
  void AddObstacle(const Sphere& s) { spheres_.push_back(s); }

  int nu() const { return nu_; }
  int nv() const { return nv_; }
  int size() const { return nu_ * nv_; }
  int Index(int iu, int iv) const { return iv * nu_ + iu; }
  Eigen::Vector2d Material(int node) const;

  void Fix(int node, const Eigen::Vector3d& x);  // pinned or prescribed
  void Free(int node);
  bool fixed(int node) const { return fixed_[node] != 0; }

  const std::vector<Eigen::Vector3d>& positions() const { return x_; }
  void set_positions(std::vector<Eigen::Vector3d> x);

  // Static equilibrium from the current positions (a warm start). Never throws for a start state
  // or a path it cannot solve: it then returns converged = false with `failure` set.
  ShellSolveReport Solve();
  // Total potential energy (J) at positions x; +inf for inverted triangles or folded stencils.
  double Energy(const std::vector<Eigen::Vector3d>& x) const;

  // Bilinear interpolation of the current positions at a material point inside the grid.
  Eigen::Vector3d Interpolate(const Eigen::Vector2d& material) const;

 private:
  struct Triangle {
    std::array<int, 3> node;
    Eigen::Matrix2d dm_inv;  // inverse of the reference edge matrix in the triangle's own frame
    double area;             // m^2, reference
  };
  struct Stencil {
    int centre;
    Eigen::Vector3d b_ref;    // reference (b_uu, b_vv, b_uv)
    Eigen::Matrix3d l_t;      // bending energy = 0.5 |l_t (b - b_ref)|^2
    double chord_u, chord_v;  // reference central chords |x(u+1) - x(u-1)|, |x(v+1) - x(v-1)|, m
    double sine;              // reference sine of the angle between them
  };
  bool Folded(const Stencil& s, const Eigen::Vector3d* p) const;
  double Gradient(const std::vector<Eigen::Vector3d>& x, std::vector<double>* g,
                  std::vector<Eigen::Triplet<double>>* h, bool project, bool exact_bending) const;

  int nu_, nv_;
  Eigen::Vector2d min_;
  double hu_, hv_;
  std::vector<Eigen::Vector3d> ref_, x_;
  ShellMaterial material_;
  ShellFemOptions options_;
  std::vector<Triangle> triangles_;
  std::vector<Stencil> stencils_;
  std::vector<double> area_;  // lumped reference area per node, m^2
  std::vector<char> fixed_;
  std::vector<Ellipsoid> ellipsoids_;
  std::vector<Sphere> spheres_;
};

}  // namespace rb
