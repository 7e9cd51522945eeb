#include "simbody/sheet_forces.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <Eigen/Geometry>

#include "retractbench/backends/sheet_elasticity.h"
#include "retractbench/common/error.h"
#include "retractbench/common/validate.h"

namespace rb {

namespace {

constexpr double kMaxContactDepth = 10e-3;  // m: the contact push saturates beyond this depth
constexpr double kYieldStrain = 2.0;        // link tension stops growing beyond this strain
// The hinge normal's fade (sheet_elasticity.cpp, kNormalFade = 0.5): |n| = |m| / len with
// len^2 = (|m|^2 + eps2) / (1 + fade^2).
constexpr double kFadeFactor = 1.25;  // 1 + fade^2

}  // namespace

// The three stencil kernels are also compiled for AVX2 and picked at load time where the CPU has
// it (4 doubles per instruction instead of SSE2's 2). Both clones compute the same bits: the
// loops are element-wise IEEE operations (add, multiply, divide, sqrt, min, max, select), with
// no reduction the compiler could reorder and no contraction into FMA (-ffp-contract=off).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(RB_NO_TARGET_CLONES)
#define RB_STENCIL_KERNEL __attribute__((target_clones("avx2", "default")))
#else
#define RB_STENCIL_KERNEL
#endif

namespace {

}  // namespace

bool SheetForceOptions::IsValid(std::string* why) const {
  const std::pair<const char*, double> fields[] = {
      {"stretch_stiffness", stretch_stiffness}, {"shear_stiffness", shear_stiffness},
      {"bend_stiffness", bend_stiffness},       {"link_damping", link_damping},
      {"plate_bending", plate_bending},
      {"contact_stiffness", contact_stiffness}, {"contact_damping", contact_damping},
      {"friction", friction},                   {"slip_speed", slip_speed},
      {"contact_offset", contact_offset},       {"max_friction_rate", max_friction_rate}};
  for (const auto& [name, value] : fields)
    if (!valid::InRange(why, name, value, 0.0, 1e300)) return false;
  return true;
}

SheetForces::SheetForces(const FlapLattice& L, const Scene& scene, const SheetForceOptions& o)
    : nx_(L.nx), ny_(L.ny), w_(L.nx + 2), o_(CheckValid(o, "Simbody sheet forces")) {
  pad_ = 2 * w_ + 2;
  const int rows = ny_ + 2;
  const int total = 2 * pad_ + rows * w_;
  begin_ = pad_ + w_;
  end_ = pad_ + (ny_ + 1) * w_;
  const int n = L.size();
  padded_.resize(n);
  for (int iy = 0; iy < ny_; ++iy) {
    for (int ix = 0; ix < nx_; ++ix) padded_[L.Index(ix, iy)] = pad_ + (iy + 1) * w_ + ix + 1;
  }
  index_.assign(n, -1);
  pinned_ = L.is_pinned;
  mass_ = L.mass;
  const double max_mass = *std::max_element(L.mass.begin(), L.mass.end());
  area_.resize(n);
  fixed_ = L.draped;
  for (int i = 0; i < n; ++i) {
    area_[i] = L.mass[i] / max_mass;
  }

  // Links: one class per padded offset; a border link carries half a cell's width of material,
  // so it gets half the stiffness and damping (as its nodes get half the mass).
  auto add = [&](const std::vector<FlapLink>& links, double k, double damping) {
    if (k <= 0 && damping <= 0) return;
    for (const FlapLink& l : links) {
      int pa = padded_[l.a], pb = padded_[l.b];
      if (pa > pb) std::swap(pa, pb);
      const int offset = pb - pa;
      auto it = std::find_if(links_.begin(), links_.end(),
                             [&](const LinkClass& c) { return c.offset == offset; });
      if (it == links_.end()) {
        LinkClass c;
        c.offset = offset;
        c.rest.assign(total, 1.0);
        c.half_rest.assign(total, 0.5);
        c.yield_rest.assign(total, kYieldStrain);
        c.k.assign(total, 0.0);
        c.c.assign(total, 0.0);
        links_.push_back(std::move(c));
        it = links_.end() - 1;
      }
      if (it->k[pa] != 0 || it->c[pa] != 0) {
        throw Error("simbody: internal error: two links at one lattice offset");
      }
      const double w = LinkShare(L, l);
      it->rest[pa] = l.rest;
      it->half_rest[pa] = 0.5 * l.rest;
      it->yield_rest[pa] = kYieldStrain * l.rest;
      it->k[pa] = w * k;
      it->c[pa] = w * damping;
    }
  };
  add(L.stretch, o.stretch_stiffness, o.link_damping);
  add(L.shear, o.shear_stiffness, o.link_damping);
  add(L.bend, o.bend_stiffness, 0.0);
  for (const LinkClass& c : links_) {
    if (c.offset > 2 * w_) throw Error("simbody: internal error: a link longer than two rows");
  }

  // Hinges: x, y, diagonal and anti-diagonal triples a - b - c, as MakeBendingHinges makes them.
  hinge_offset_[0] = 1;
  hinge_offset_[1] = w_;
  hinge_offset_[2] = w_ + 1;
  hinge_offset_[3] = w_ - 1;
  for (int d = 0; d < kDirections; ++d) {
    hinge_k_[d].assign(total, 0.0);
    hinge_rest_[d].assign(total, 0.0);
  }
  eps2_.assign(total, 1.0);
  bending_ = o.plate_bending > 0;
  for (const BendingHinge& h : MakeBendingHinges(L)) {
    const int pb = padded_[h.b];
    const int offset = std::abs(padded_[h.c] - pb);
    const int d = int(std::find(hinge_offset_, hinge_offset_ + kDirections, offset) - hinge_offset_);
    const int ix = h.b % nx_, iy = h.b / nx_;
    const bool regular =
        d < kDirections && padded_[h.a] - pb == pb - padded_[h.c] &&
        h.xl == L.Index(std::max(ix - 1, 0), iy) && h.xr == L.Index(std::min(ix + 1, nx_ - 1), iy) &&
        h.yd == L.Index(ix, std::max(iy - 1, 0)) && h.yu == L.Index(ix, std::min(iy + 1, ny_ - 1));
    if (!regular || hinge_k_[d][pb] != 0) {
      throw Error("simbody: internal error: a bending hinge off the lattice stencil");
    }
    hinge_k_[d][pb] = o.plate_bending * h.weight;
    hinge_rest_[d][pb] = h.rest;
    eps2_[pb] = h.eps2;
  }

  kidney_ = scene.kidney;
  inv_a_ = scene.kidney.semi_axes.cwiseInverse();
  inv_a2_ = inv_a_.cwiseProduct(inv_a_);
  a_min_ = scene.kidney.semi_axes.minCoeff();
  tumour_ = scene.tumour;

  // Scratch; the stencils read zeros outside the lattice rows.
  t_.resize(links_.size());
  for (int j = 0; j < 3; ++j) {
    for (auto* a : {&x_[j], &v_[j], &f_[j], &n_[j], &gx_[j], &gy_[j]}) a->assign(total, 0.0);
    for (auto& t : t_) t[j].assign(total, 0.0);
  }
  for (auto& kc : kc_) kc.assign(total, 0.0);
  b_.assign(total, 0.0);
}

void SheetForces::SetIndex(const std::vector<int>& index) {
  if (index.size() != index_.size()) throw Error("simbody: internal error: index size");
  index_ = index;
}

void SheetForces::Gather(const double* q, const double* u) const {
  for (size_t i = 0; i < index_.size(); ++i) {
    const int p = padded_[i], k = index_[i];
    for (int j = 0; j < 3; ++j) {
      x_[j][p] = k < 0 ? fixed_[i][j] : q[k + j];
      v_[j][p] = k < 0 || !u ? 0.0 : u[k + j];
    }
  }
  // Ghosts: a copy of the border node beside them (the one-sided normal there), velocity 0.
  const int w = w_;
  for (int j = 0; j < 3; ++j) {
    double* x = x_[j].data();
    for (int iy = 0; iy < ny_; ++iy) {
      const int row = pad_ + (iy + 1) * w;
      x[row] = x[row + 1];
      x[row + nx_ + 1] = x[row + nx_];
    }
    const int bottom = pad_ + w, top = pad_ + ny_ * w;
    for (int ix = 0; ix < nx_ + 2; ++ix) {
      x[bottom - w + ix] = x[bottom + ix];
      x[top + w + ix] = x[top + ix];
    }
  }
}

// Each link's force on its first node, t (x_b - x_a), into t (three arrays); SumForces adds it
// to a and subtracts it from b.
RB_STENCIL_KERNEL void SheetForces::LinkForces(const LinkClass& l, std::vector<double>* t3) const {
  const int begin = begin_, end = end_;
  const int off = l.offset;
  const double* __restrict xx = x_[0].data();
  const double* __restrict xy = x_[1].data();
  const double* __restrict xz = x_[2].data();
  const double* __restrict vx = v_[0].data();
  const double* __restrict vy = v_[1].data();
  const double* __restrict vz = v_[2].data();
  const double* __restrict rest = l.rest.data();
  const double* __restrict half = l.half_rest.data();
  const double* __restrict yield = l.yield_rest.data();
  const double* __restrict k = l.k.data();
  const double* __restrict c = l.c.data();
  double* __restrict tx = t3[0].data();
  double* __restrict ty = t3[1].data();
  double* __restrict tz = t3[2].data();
#pragma GCC ivdep
  for (int p = begin; p < end; ++p) {
    const double dx = xx[p + off] - xx[p], dy = xy[p + off] - xy[p], dz = xz[p + off] - xz[p];
    const double len2 = dx * dx + dy * dy + dz * dz;
    // A link squeezed below half its rest length pushes like -k d (its transverse stiffness
    // k (rest / len - 1) would grow without bound and blew the explicit integration up); beyond
    // kYieldStrain the tension stops growing (the sheet yields): a link pulled to 6x its length
    // otherwise stored enough energy to fling the released flap through the kidney.
    const double inv_len = 1.0 / std::max(std::sqrt(len2), half[p]);
    double t = k[p] * std::min(1.0 - rest[p] * inv_len, yield[p] * inv_len);
    const double dvx = vx[p + off] - vx[p], dvy = vy[p + off] - vy[p], dvz = vz[p + off] - vz[p];
    t += c[p] * (dvx * dx + dvy * dy + dvz * dz) * inv_len * inv_len;
    t = len2 < 1e-24 ? 0.0 : t;
    tx[p] = t * dx;
    ty[p] = t * dy;
    tz[p] = t * dz;
  }
}

// The forces of AddBendingForces (sheet_elasticity.cpp), per node with the normal shared by its
// four hinge directions: -k c n on the hinge's ends, +2 k c n on its middle, and the derivative
// through the normal, U = sum k c (I - n n^T / (1 + fade^2)) kappa / len, as ty x U on x_xr
// (minus on x_xl) and U x tx on x_yu (minus on x_yd). Writes each node's terms (k c n per
// direction, the middle's 2 sum(k c) n, ty x U and U x tx) for SumForces.
RB_STENCIL_KERNEL void SheetForces::HingeTerms() const {
  const int begin = begin_, end = end_, w = w_;
  const int o0 = hinge_offset_[0], o1 = hinge_offset_[1], o2 = hinge_offset_[2],
            o3 = hinge_offset_[3];
  const double* __restrict xx = x_[0].data();
  const double* __restrict xy = x_[1].data();
  const double* __restrict xz = x_[2].data();
  const double* __restrict eps2 = eps2_.data();
  const double* __restrict k0 = hinge_k_[0].data();
  const double* __restrict k1 = hinge_k_[1].data();
  const double* __restrict k2 = hinge_k_[2].data();
  const double* __restrict k3 = hinge_k_[3].data();
  const double* __restrict r0 = hinge_rest_[0].data();
  const double* __restrict r1 = hinge_rest_[1].data();
  const double* __restrict r2 = hinge_rest_[2].data();
  const double* __restrict r3 = hinge_rest_[3].data();
  double* __restrict c0 = kc_[0].data();
  double* __restrict c1 = kc_[1].data();
  double* __restrict c2 = kc_[2].data();
  double* __restrict c3 = kc_[3].data();
  double* __restrict nx = n_[0].data();
  double* __restrict ny = n_[1].data();
  double* __restrict nz = n_[2].data();
  double* __restrict bs = b_.data();
  double* __restrict gxx = gx_[0].data();
  double* __restrict gxy = gx_[1].data();
  double* __restrict gxz = gx_[2].data();
  double* __restrict gyx = gy_[0].data();
  double* __restrict gyy = gy_[1].data();
  double* __restrict gyz = gy_[2].data();
#pragma GCC ivdep
  for (int p = begin; p < end; ++p) {
    const double tx0 = xx[p + 1] - xx[p - 1], tx1 = xy[p + 1] - xy[p - 1], tx2 = xz[p + 1] - xz[p - 1];
    const double ty0 = xx[p + w] - xx[p - w], ty1 = xy[p + w] - xy[p - w], ty2 = xz[p + w] - xz[p - w];
    const double m0 = tx1 * ty2 - tx2 * ty1, m1 = tx2 * ty0 - tx0 * ty2, m2 = tx0 * ty1 - tx1 * ty0;
    const double len = std::sqrt((m0 * m0 + m1 * m1 + m2 * m2 + eps2[p]) / kFadeFactor);
    const double inv_len = 1.0 / len;
    const double n0 = m0 * inv_len, n1 = m1 * inv_len, n2 = m2 * inv_len;
    // kappa = x_a - 2 x_b + x_c of the four directions, its normal part c, and k c.
    const double xb0 = 2 * xx[p], xb1 = 2 * xy[p], xb2 = 2 * xz[p];
    const double a00 = xx[p - o0] - xb0 + xx[p + o0], a01 = xy[p - o0] - xb1 + xy[p + o0],
                 a02 = xz[p - o0] - xb2 + xz[p + o0];
    const double a10 = xx[p - o1] - xb0 + xx[p + o1], a11 = xy[p - o1] - xb1 + xy[p + o1],
                 a12 = xz[p - o1] - xb2 + xz[p + o1];
    const double a20 = xx[p - o2] - xb0 + xx[p + o2], a21 = xy[p - o2] - xb1 + xy[p + o2],
                 a22 = xz[p - o2] - xb2 + xz[p + o2];
    const double a30 = xx[p - o3] - xb0 + xx[p + o3], a31 = xy[p - o3] - xb1 + xy[p + o3],
                 a32 = xz[p - o3] - xb2 + xz[p + o3];
    const double kc0 = k0[p] * (n0 * a00 + n1 * a01 + n2 * a02 - r0[p]);
    const double kc1 = k1[p] * (n0 * a10 + n1 * a11 + n2 * a12 - r1[p]);
    const double kc2 = k2[p] * (n0 * a20 + n1 * a21 + n2 * a22 - r2[p]);
    const double kc3 = k3[p] * (n0 * a30 + n1 * a31 + n2 * a32 - r3[p]);
    c0[p] = kc0;
    c1[p] = kc1;
    c2[p] = kc2;
    c3[p] = kc3;
    nx[p] = n0;
    ny[p] = n1;
    nz[p] = n2;
    bs[p] = 2 * (kc0 + kc1 + kc2 + kc3);
    const double s0 = kc0 * a00 + kc1 * a10 + kc2 * a20 + kc3 * a30;
    const double s1 = kc0 * a01 + kc1 * a11 + kc2 * a21 + kc3 * a31;
    const double s2 = kc0 * a02 + kc1 * a12 + kc2 * a22 + kc3 * a32;
    const double ns = (n0 * s0 + n1 * s1 + n2 * s2) / kFadeFactor;
    const double u0 = (s0 - ns * n0) * inv_len, u1 = (s1 - ns * n1) * inv_len,
                 u2 = (s2 - ns * n2) * inv_len;
    gxx[p] = ty1 * u2 - ty2 * u1;
    gxy[p] = ty2 * u0 - ty0 * u2;
    gxz[p] = ty0 * u1 - ty1 * u0;
    gyx[p] = u1 * tx2 - u2 * tx1;
    gyy[p] = u2 * tx0 - u0 * tx2;
    gyz[p] = u0 * tx1 - u1 * tx0;
  }
}

// Every node's elastic force (ghost rows and columns included, for FoldGhosts), gathered from
// the terms of the hinges and links around it: one pass per component for the hinges, one per
// link class. Arrays are zero outside the lattice rows, so the stencils read zeros there.
RB_STENCIL_KERNEL void SheetForces::SumForces(int links) const {
  const int begin = begin_ - w_, end = end_ + w_, w = w_;
  const int o0 = hinge_offset_[0], o1 = hinge_offset_[1], o2 = hinge_offset_[2],
            o3 = hinge_offset_[3];
  const double* __restrict c0 = kc_[0].data();
  const double* __restrict c1 = kc_[1].data();
  const double* __restrict c2 = kc_[2].data();
  const double* __restrict c3 = kc_[3].data();
  const double* __restrict bs = b_.data();
  for (int j = 0; j < 3; ++j) {
    double* __restrict f = f_[j].data();
    if (bending_) {
      const double* __restrict n = n_[j].data();
      const double* __restrict gx = gx_[j].data();
      const double* __restrict gy = gy_[j].data();
#pragma GCC ivdep
      for (int p = begin; p < end; ++p) {
        // The middle's 2 sum(k c) n, the ends' -k c n of the hinges centred one offset away,
        // and the normal's derivative on the tangents' nodes.
        const double ends = c0[p - o0] * n[p - o0] + c0[p + o0] * n[p + o0] +
                            c1[p - o1] * n[p - o1] + c1[p + o1] * n[p + o1] +
                            c2[p - o2] * n[p - o2] + c2[p + o2] * n[p + o2] +
                            c3[p - o3] * n[p - o3] + c3[p + o3] * n[p + o3];
        f[p] = bs[p] * n[p] - ends + (gx[p + 1] - gx[p - 1]) + (gy[p + w] - gy[p - w]);
      }
    } else {
      std::fill(f + begin, f + end, 0.0);
    }
    for (int c = 0; c < links; ++c) {
      const int off = links_[c].offset;
      const double* __restrict t = t_[c][j].data();
#pragma GCC ivdep
      for (int p = begin; p < end; ++p) f[p] += t[p] - t[p - off];
    }
  }
}

void SheetForces::FoldGhosts(std::vector<double>* f3) const {
  const int w = w_;
  for (int j = 0; j < 3; ++j) {
    double* f = f3[j].data();
    for (int iy = 0; iy < ny_; ++iy) {
      const int row = pad_ + (iy + 1) * w;
      f[row + 1] += f[row];
      f[row + nx_] += f[row + nx_ + 1];
    }
    const int bottom = pad_ + w, top = pad_ + ny_ * w;
    for (int ix = 1; ix <= nx_; ++ix) {
      f[bottom + ix] += f[bottom - w + ix];
      f[top + ix] += f[top + w + ix];
    }
  }
}

// Penalty contact of one node against the kidney ellipsoid and the tumour sphere. The elastic part
// is the exact gradient of 0.5*k*delta^2 (delta = offset - distance), so the potential energy and
// the force agree and LocalEnergyMinimizer converges. The ellipsoid distance is Quilez's
// first-order estimate k0*(k0-1)/k1 (k0 = |p/a|, k1 = |p/a^2|), exact on the surface and within
// microns at the millimetre offsets used here. Adds the force on the node to *f and returns the
// elastic energy.
double SheetForces::Contact(int node, const Eigen::Vector3d& x, const Eigen::Vector3d& v,
                            Eigen::Vector3d* f) const {
  double energy = 0;
  // Penalty per unit area: a node carrying half a cell of flap presses with half the stiffness.
  const double kc = o_.contact_stiffness * area_[node], cc = o_.contact_damping * area_[node];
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
        std::min(o_.friction * fn / std::sqrt(vt.squaredNorm() + o_.slip_speed * o_.slip_speed),
                 o_.max_friction_rate * mass_[node]);
    *f += fn * n - c_t * vt;
    energy += 0.5 * kc * delta * delta;
  };
  {
    const Eigen::Vector3d p = x - kidney_.centre;
    // Multiplications by precomputed 1/a, 1/a^2: nine divisions per node were a fifth of this.
    const Eigen::Vector3d w = p.cwiseProduct(inv_a_);
    const double k0 = w.norm();
    // The level-k0 ellipsoid lies at least (k0 - 1) * min(a) outside the kidney: cheap rejection.
    if (k0 > 1e-9 && (k0 - 1) * a_min_ < o_.contact_offset) {
      const Eigen::Vector3d w1 = w.cwiseProduct(inv_a_);   // p / a^2
      // p / a^4. (Until 2026-12-16 this was p / a^3, so the contact force was not the gradient
      // of its energy: about 5% off in direction near the surface, found by this file's test.)
      const Eigen::Vector3d w2 = w1.cwiseProduct(inv_a2_);
      const double k1 = w1.norm();
      const double inv_k1 = 1.0 / k1;
      const double d = k0 * (k0 - 1) * inv_k1;
      const double delta = o_.contact_offset - d;
      if (delta > 0) {
        const Eigen::Vector3d grad =
            ((2 * k0 - 1) * (k1 / k0) * w1 - k0 * (k0 - 1) * inv_k1 * w2) * (inv_k1 * inv_k1);
        respond(delta, grad);
      }
    }
  }
  {
    const Eigen::Vector3d p = x - tumour_.centre;
    const double reach = tumour_.radius + o_.contact_offset;
    const double r2 = p.squaredNorm();
    if (r2 < reach * reach && r2 > 1e-24) {
      const double r = std::sqrt(r2);
      respond(o_.contact_offset - (r - tumour_.radius), p / r);
    }
  }
  return energy;
}

void SheetForces::AddElasticForces(const double* q, const double* u, double* out) const {
  Gather(q, u);
  if (bending_) HingeTerms();
  const int links = int(links_.size());
  for (int c = 0; c < links; ++c) LinkForces(links_[c], t_[c].data());
  SumForces(links);
  FoldGhosts(f_);
  for (size_t i = 0; i < index_.size(); ++i) {
    const int k = index_[i];
    if (k < 0) continue;
    const int p = padded_[i];
    double* o = out + k;
    o[0] += f_[0][p];
    o[1] += f_[1][p];
    o[2] += f_[2][p];
  }
}

void SheetForces::AddContactForces(const double* q, const double* u, double* out) const {
  for (size_t i = 0; i < index_.size(); ++i) {
    const int k = index_[i];
    if (k < 0) continue;
    const Eigen::Vector3d x(q[k], q[k + 1], q[k + 2]);
    const Eigen::Vector3d v = u ? Eigen::Vector3d(u[k], u[k + 1], u[k + 2]) : Eigen::Vector3d::Zero();
    Eigen::Vector3d f = Eigen::Vector3d::Zero();
    Contact(int(i), x, v, &f);
    double* o = out + k;
    o[0] += f.x();
    o[1] += f.y();
    o[2] += f.z();
  }
}

double SheetForces::ElasticEnergy(const double* q) const {
  const int begin = begin_, end = end_;
  Gather(q, nullptr);
  double e = 0;
  for (const LinkClass& l : links_) {
    for (int p = begin; p < end; ++p) {
      if (l.k[p] == 0) continue;
      const Eigen::Vector3d d(x_[0][p + l.offset] - x_[0][p], x_[1][p + l.offset] - x_[1][p],
                              x_[2][p + l.offset] - x_[2][p]);
      const double stretch = d.norm() - l.rest[p];
      const double yield = l.yield_rest[p];
      e += stretch < yield ? 0.5 * l.k[p] * stretch * stretch
                           : l.k[p] * yield * (stretch - 0.5 * yield);
    }
  }
  if (bending_) {
    const int w = w_;
    for (int p = begin; p < end; ++p) {
      const Eigen::Vector3d tx(x_[0][p + 1] - x_[0][p - 1], x_[1][p + 1] - x_[1][p - 1],
                               x_[2][p + 1] - x_[2][p - 1]);
      const Eigen::Vector3d ty(x_[0][p + w] - x_[0][p - w], x_[1][p + w] - x_[1][p - w],
                               x_[2][p + w] - x_[2][p - w]);
      const Eigen::Vector3d m = tx.cross(ty);
      const Eigen::Vector3d n = m / std::sqrt((m.squaredNorm() + eps2_[p]) / kFadeFactor);
      for (int d = 0; d < kDirections; ++d) {
        const double k = hinge_k_[d][p];
        if (k == 0) continue;
        const int o = hinge_offset_[d];
        const Eigen::Vector3d kappa(x_[0][p - o] - 2 * x_[0][p] + x_[0][p + o],
                                    x_[1][p - o] - 2 * x_[1][p] + x_[1][p + o],
                                    x_[2][p - o] - 2 * x_[2][p] + x_[2][p + o]);
        const double c = n.dot(kappa) - hinge_rest_[d][p];
        e += 0.5 * k * c * c;
      }
    }
  }
  return e;
}

double SheetForces::ContactEnergy(const double* q) const {
  double e = 0;
  Eigen::Vector3d unused = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < index_.size(); ++i) {
    const int k = index_[i];
    if (k < 0) continue;
    e += Contact(int(i), Eigen::Vector3d(q[k], q[k + 1], q[k + 2]), Eigen::Vector3d::Zero(), &unused);
  }
  return e;
}

double SheetForces::MaxOmegaSquaredBound() const {
  const int begin = begin_, end = end_;
  // Gershgorin: twice the summed stiffness of a node's links, its hinges' Gauss-Newton rows
  // (D w g g^T with g = (1, -2, 1) along n: rows 4k, 8k, 4k) and its contact stiffness, over its
  // mass.
  const int total = int(x_[0].size());
  std::vector<double> k_sum(total, 0.0);
  for (const LinkClass& l : links_) {
    for (int p = begin; p < end; ++p) {
      k_sum[p] += 2 * l.k[p];
      k_sum[p + l.offset] += 2 * l.k[p];
    }
  }
  if (bending_) {
    for (int d = 0; d < kDirections; ++d) {
      const int o = hinge_offset_[d];
      for (int p = begin; p < end; ++p) {
        const double k = hinge_k_[d][p];
        k_sum[p - o] += 4 * k;
        k_sum[p] += 8 * k;
        k_sum[p + o] += 4 * k;
      }
    }
  }
  double w2 = 0;
  for (size_t i = 0; i < index_.size(); ++i) {
    if (pinned_[i]) continue;
    w2 = std::max(w2, (k_sum[padded_[i]] + o_.contact_stiffness * area_[i]) / mass_[i]);
  }
  return w2;
}

double SheetForces::MaxDampingRate(double mass_damping) const {
  const int begin = begin_, end = end_;
  const int total = int(x_[0].size());
  std::vector<double> c_sum(total, 0.0);
  for (const LinkClass& l : links_) {
    for (int p = begin; p < end; ++p) {
      c_sum[p] += 2 * l.c[p];
      c_sum[p + l.offset] += 2 * l.c[p];
    }
  }
  double gamma = 0;
  for (size_t i = 0; i < index_.size(); ++i) {
    if (pinned_[i]) continue;
    // Friction adds at most max_friction_rate (see Contact) on top of the linear dampers.
    gamma = std::max(gamma, (c_sum[padded_[i]] + o_.contact_damping * area_[i]) / mass_[i] +
                                mass_damping + o_.max_friction_rate);
  }
  return gamma;
}

}  // namespace rb
