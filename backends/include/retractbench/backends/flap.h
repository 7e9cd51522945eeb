#pragma once
// The fat flap as a node lattice, shared by every backend so that results can be compared node
// by node: nodes on a regular grid over the flap's top-view extent, structural (stretch), shear
// (both diagonals) and bending (two-hop) links, two triangles per cell, a pinned attachment edge
// and lumped masses. Rest lengths are those of the draped shape: the fat lies in its natural,
// unstretched shape over kidney and tumour (like tissue grown in place or silicone cast on the
// phantom), and gravity then settles it. The flat sheet's lengths would put the draped flap
// under up to 40% strain before anyone touches it. Also the backend-independent
// measurements taken from node positions: link strain and the point-to-surface distance.
#include <Eigen/Core>
#include <array>
#include <vector>

#include "retractbench/backends/scene.h"

namespace rb {

struct FlapLink {
  int a = 0, b = 0;
  double rest = 0;  // m
};

struct FlapLattice {
  int nx = 0, ny = 0;                          // nodes along the flap's x and y extent
  std::vector<Eigen::Vector3d> material;       // flat-sheet coordinates (x, y, 0), m
  std::vector<Eigen::Vector3d> draped;         // initial guess laid over kidney and tumour, m
  std::vector<double> mass;                    // lumped node masses, kg (sum = flap mass)
  std::vector<std::array<int, 3>> triangles;   // counter-clockwise seen from +z
  std::vector<FlapLink> stretch, shear, bend;  // links between two pinned nodes are left out
  std::vector<int> pinned;                     // attachment-edge nodes, ascending
  std::vector<char> is_pinned;                 // per node

  int size() const { return nx * ny; }
  int Index(int ix, int iy) const { return iy * nx + ix; }
};

// Builds the lattice for a scene; nx, ny >= 2. The draped guess puts the flap's mid-surface
// half a thickness above the kidney and tumour (and sloping down beyond the kidney's outline);
// every backend settles from it under gravity.
FlapLattice MakeFlapLattice(const Scene& scene, int nx, int ny);

// The flap counts as at rest when the RMS speed of its free nodes is below 2 mm/s: a tolerance
// for a backend whose contact leaves some jitter (Bullet's own contact pass left 0.5-1.1 mm/s;
// both shipped backends now rest far below it).
constexpr double kRestSpeed = 2e-3;  // m/s
double RestKineticEnergyBound(const FlapLattice& lattice);  // J: 0.5 * free mass * kRestSpeed^2

// Largest stretch over structural and shear links: max(|x_a - x_b| / rest - 1, 0).
double MaxStrain(const FlapLattice& lattice, const std::vector<Eigen::Vector3d>& x);
// Per-node strain: the largest stretch of the structural and shear links at each node.
std::vector<double> NodeStrain(const FlapLattice& lattice, const std::vector<Eigen::Vector3d>& x);

// Distance from points to the flap's mid-surface triangle mesh, accelerated by a uniform grid of
// triangles. Build once per mesh state; queries beyond `max_distance` report +infinity quickly,
// which is all the grasp test needs.
class SurfaceDistance {
 public:
  SurfaceDistance(const FlapLattice& lattice, const std::vector<Eigen::Vector3d>& x,
                  double max_distance);
  // Distance (m) to the nearest triangle and the nearest point on it, or +inf if farther than
  // max_distance.
  double Query(const Eigen::Vector3d& p, Eigen::Vector3d* closest = nullptr) const;

 private:
  const FlapLattice* lattice_;
  const std::vector<Eigen::Vector3d>* x_;
  double max_distance_;
  double cell_;
  Eigen::Vector3d origin_;
  Eigen::Vector3i dims_;
  std::vector<int> cell_start_;  // CSR: triangles of cell c are items_[cell_start_[c] ..]
  std::vector<int> items_;
};

// Closest point on triangle (a, b, c) to p (Ericson, Real-Time Collision Detection, 5.1.5).
Eigen::Vector3d ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c);

}  // namespace rb
