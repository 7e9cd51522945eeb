#pragma once
// The lattice forces of the Simbody backend's flap, for all nodes at once: membrane springs with
// link damping and plate bending (sheet_elasticity.h), and the kidney/tumour penalty contact with
// regularised friction. simbody_elements.cpp wraps each group in a Simbody Force::Custom, which
// Simbody's GeneralForceSubsystem realises (gravity and mass damping are Simbody's own elements);
// this file knows nothing of Simbody (it is compiled with the project's flags, not the Simbody
// object's).
//
// Why a padded grid: the lattice is regular, so every link class (x, y, the two diagonals,
// two-hop x and y) and every hinge direction is a fixed offset in a node array. Positions,
// velocities and forces live in struct-of-arrays form on the lattice with a one-node ghost ring,
// and every loop runs over contiguous memory with no gather and no scatter, which the compiler
// vectorises. A missing link or hinge has zero stiffness. The ghost ring carries the border
// nodes' one-sided normals: a ghost holds a copy of the border node beside it, so the central
// difference there is MakeBendingHinges' clamped one, and the force it receives is added back to
// that node. Each force is summed in a fixed order, so results are bit-identical run to run.
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "retractbench/backends/flap.h"
#include "retractbench/backends/scene.h"

namespace rb {

struct SheetForceOptions {
  double stretch_stiffness = 0;  // N/m, interior structural link (border links get half)
  double shear_stiffness = 0;    // N/m, diagonal link
  double bend_stiffness = 0;     // N/m, two-hop link (border links get half)
  double link_damping = 0;       // N*s/m, along structural and shear links
  double plate_bending = 0;      // N*m, flexural rigidity D of the hinges
  double contact_stiffness = 0;  // N/m per full cell of area
  double contact_damping = 0;    // N*s/m per full cell of area
  double friction = 0;           // 1, Coulomb coefficient
  double slip_speed = 0;         // m/s at which friction reaches its Coulomb value
  double contact_offset = 0;     // m, node-to-surface distance at which contact starts
  double max_friction_rate = 0;  // 1/s: cap of the friction damper over the node's mass

  bool IsValid(std::string* why) const;  // every field finite and >= 0
};

class SheetForces {
 public:
  // Throws rb::Error if the lattice's links or hinges are not those of a regular grid.
  SheetForces(const FlapLattice& lattice, const Scene& scene, const SheetForceOptions& options);

  // Generalised coordinates: free node i has position q[index[i]..+2] and velocity
  // u[index[i]..+2]; index[i] < 0 for a pinned node, which sits at its draped position.
  void SetIndex(const std::vector<int>& index);
  // Add every free node's force (N) to f at its index: the membrane's and bending's, or the
  // kidney's and tumour's. u may be null (velocities 0).
  void AddElasticForces(const double* q, const double* u, double* f) const;
  void AddContactForces(const double* q, const double* u, double* f) const;
  // Their potential energies (J): springs and bending; contact.
  double ElasticEnergy(const double* q) const;
  double ContactEnergy(const double* q) const;

  // Stability bound of semi-explicit Euler, h < 2 / omega_max: an upper bound on omega_max^2
  // (1/s^2) over every state, see the definition.
  double MaxOmegaSquaredBound() const;
  // Largest damping rate (1/s) of a node: link and contact damping, the friction cap and
  // `mass_damping` (1/s, applied by the backend's own damper elements).
  double MaxDampingRate(double mass_damping) const;

 private:
  struct LinkClass {
    int offset = 0;  // padded index of b minus that of a
    std::vector<double> rest, half_rest, yield_rest, k, c;  // per padded index of a
  };
  void Gather(const double* q, const double* u) const;
  void LinkForces(const LinkClass& l, std::vector<double>* t) const;
  void HingeTerms() const;
  void SumForces(int links) const;
  void FoldGhosts(std::vector<double>* f) const;
  double Contact(int node, const Eigen::Vector3d& x, const Eigen::Vector3d& v,
                 Eigen::Vector3d* f) const;

  int nx_ = 0, ny_ = 0, w_ = 0;  // lattice size; w_ = padded row length nx + 2
  int pad_ = 0;                  // leading (and trailing) padding of every array
  int begin_ = 0, end_ = 0;      // padded range of the lattice's rows (ghost columns included)
  std::vector<int> padded_;      // node -> padded index
  std::vector<int> index_;       // node -> q index, -1 pinned
  std::vector<char> pinned_;
  std::vector<double> mass_, area_;  // per node
  std::vector<Eigen::Vector3d> fixed_;       // per node: the draped position (pinned nodes)
  std::vector<LinkClass> links_;
  // Hinges by direction (x, y, diagonal, anti-diagonal), per padded index of the middle node.
  static constexpr int kDirections = 4;
  int hinge_offset_[kDirections] = {};
  std::vector<double> hinge_k_[kDirections], hinge_rest_[kDirections];
  std::vector<double> eps2_;  // per padded index: the normal's fade, 1 where no hinge
  bool bending_ = false;
  SheetForceOptions o_;
  Ellipsoid kidney_;
  Eigen::Vector3d inv_a_ = Eigen::Vector3d::Ones();   // 1 / kidney semi-axes, 1/m
  Eigen::Vector3d inv_a2_ = Eigen::Vector3d::Ones();  // their squares, 1/m^2
  double a_min_ = 0;
  Sphere tumour_;

  // Scratch on the padded grid, reused across calls (no allocation per evaluation): positions,
  // velocities, forces and the bending terms. Single-threaded use only.
  mutable std::vector<double> x_[3], v_[3], f_[3];
  mutable std::vector<std::array<std::vector<double>, 3>> t_;  // per link class: t (x_b - x_a)
  mutable std::vector<double> n_[3], gx_[3], gy_[3];            // per hinge middle node
  mutable std::vector<double> kc_[kDirections];                 // k c per direction
  mutable std::vector<double> b_;                               // 2 sum(k c)
};

}  // namespace rb
