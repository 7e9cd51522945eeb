#pragma once
// The xpbd backend's XPBD solve of the flap's elasticity (sheet_elasticity.h: membrane springs
// and plate-bending hinges), laid out for speed: per-constraint coefficients prepared once per
// time step and inverse-mass set instead of per sweep, and one normal per node (all hinges at a
// node share it: their tangents depend only on the node) instead of one per hinge. A sweep does
// the same arithmetic as ProjectSprings + ProjectBending up to round-off (tests/backends).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "retractbench/backends/sheet_elasticity.h"

namespace rb {

// How many constraints the sweeps and normals project at once. Every path does the same IEEE
// double operations in the same order per constraint (no fused multiply-add anywhere), and within
// one colour no two constraints share a node, so all of them give the same bits; they differ only
// in speed. kAuto takes the widest the CPU supports (checked once, at construction).
enum class XpbdKernels {
  kAuto,
  kScalar,  // one at a time (portable)
  kSse2,    // two (x86-64 baseline)
  kAvx2,    // four (AVX2; loads and stores lane by lane)
  kAvx512,  // eight (AVX-512F; hardware gathers and scatters)
};

// Whether this CPU (and build) can run `k`; kAuto always can.
bool XpbdKernelsSupported(XpbdKernels k);
// "auto", "scalar", "sse2", "avx2", "avx512".
std::string XpbdKernelsName(XpbdKernels k);
// The inverse; throws rb::Error naming the valid names.
XpbdKernels ParseXpbdKernels(const std::string& name);

class XpbdSheet {
 public:
  // Throws rb::Error if `kernels` is not supported here (XpbdKernelsSupported).
  XpbdSheet(const std::vector<SheetSpring>& springs, const std::vector<BendingHinge>& hinges,
            int nodes, double rigidity, XpbdKernels kernels = XpbdKernels::kAuto);

  // The path the sweeps take (never kAuto).
  XpbdKernels kernels() const { return kernels_; }

  // Prepares the coefficients for a (sub)step of h seconds with inverse masses w (1/kg per node;
  // 0: pinned or driven). Call again whenever either changes.
  void Prepare(double h, const std::vector<double>& w);

  // Zeroes the XPBD multipliers: once per (sub)step, before its first sweep.
  void BeginStep();

  // Every node's normal at x (bending uses them until the next call).
  void UpdateNormals(const std::vector<Eigen::Vector3d>& x);

  // One Gauss-Seidel sweep over the springs, then the hinges (with the normals of the last
  // UpdateNormals), in order or in reverse order.
  void Sweep(std::vector<Eigen::Vector3d>* x, bool reverse);

 private:
  void SpringSweep(std::vector<Eigen::Vector3d>& x, bool reverse);
  void HingeSweep(std::vector<Eigen::Vector3d>& x, bool reverse);

  // Structure of arrays, in colour order (xpbd_sheet.cpp): within one colour no two constraints
  // share a node, so they are projected several at a time (kernels_) in any order.
  struct Springs {
    std::vector<int> a, b;
    std::vector<int> a3, b3;         // 3 a, 3 b: offsets into the flat position array
    std::vector<double> rest;        // m
    std::vector<double> compliance;  // 1/k, m/N
    std::vector<double> alpha, wa, wb, inv_den;  // compliance / h^2; inverse masses; 1 / (wa + wb + alpha)
    std::vector<double> lambda;
    std::vector<int> colour_begin;   // colour c is [colour_begin[c], colour_begin[c + 1])
  } springs_;
  struct Hinges {
    std::vector<int> a, b, c;
    std::vector<int> a3, b3, c3;     // 3 a, 3 b, 3 c
    std::vector<double> rest;        // m
    std::vector<double> compliance;  // 1 / (D w_h)
    std::vector<double> alpha, wa, wb2, wc, wsum;  // wa, 2 wb, wc; wa + 4 wb + wc
    std::vector<double> lambda;
    std::vector<int> colour_begin;
  } hinges_;
  struct NodeFrame {
    int node, xl, xr, yd, yu;
    double eps2;
  };
  std::vector<NodeFrame> frames_;        // one per node that centres a hinge
  // The same frames as structure of arrays for the wide kernels: node index, 3 * node indices.
  struct Frames {
    std::vector<int> node, node3, xl3, xr3, yd3, yu3;
    std::vector<double> eps2;
  } frame_soa_;
  XpbdKernels kernels_ = XpbdKernels::kScalar;
  std::vector<Eigen::Vector3d> normal_;  // per node
  std::vector<double> normal2_;          // |normal|^2 per node
  bool bending_ = false;
};

}  // namespace rb
