#include "retractbench/backends/sheet_elasticity.h"

#include <Eigen/Geometry>

namespace rb {

double LinkShare(const FlapLattice& L, const FlapLink& l) {
  const int ax = l.a % L.nx, ay = l.a / L.nx, bx = l.b % L.nx, by = l.b / L.nx;
  const bool border = (ax == bx && (ax == 0 || ax == L.nx - 1)) || (ay == by && (ay == 0 || ay == L.ny - 1));
  return border ? 0.5 : 1.0;
}

std::vector<SheetSpring> MakeSheetSprings(const FlapLattice& L, double stretch_k, double shear_k) {
  std::vector<SheetSpring> springs;
  for (const FlapLink& l : L.stretch) springs.push_back({l.a, l.b, l.rest, LinkShare(L, l) * stretch_k});
  for (const FlapLink& l : L.shear) springs.push_back({l.a, l.b, l.rest, LinkShare(L, l) * shear_k});
  return springs;
}

void ProjectSprings(const std::vector<SheetSpring>& springs, double dt,
                    const std::vector<double>& inv_mass, std::vector<double>* lambda_per_spring,
                    std::vector<Eigen::Vector3d>* x, bool reverse) {
  std::vector<double>& lambda = *lambda_per_spring;
  lambda.resize(springs.size(), 0.0);
  const double inv_dt2 = 1.0 / (dt * dt);
  const size_t count = springs.size();
  for (size_t k = 0; k < count; ++k) {
    const size_t i = reverse ? count - 1 - k : k;
    const SheetSpring& s = springs[i];
    const double wa = inv_mass[s.a], wb = inv_mass[s.b];
    if (wa + wb <= 0 || s.k <= 0) continue;
    Eigen::Vector3d d = (*x)[s.a] - (*x)[s.b];
    const double len = d.norm();
    if (len < 1e-12) continue;
    d /= len;
    const double alpha = inv_dt2 / s.k;
    const double dl = (s.rest - len - alpha * lambda[i]) / (wa + wb + alpha);
    lambda[i] += dl;
    (*x)[s.a] += (wa * dl) * d;
    (*x)[s.b] -= (wb * dl) * d;
  }
}

namespace {
// The normal is m / len with len = sqrt((|m|^2 + eps2) / (1 + fade^2)), eps2 = (fade m_flat)^2:
// unit length where |m| is the flat sheet's m_flat, fading to zero as the sheet folds flat, at
// most sqrt(1 + fade^2) under stretch. fade 0.5: with 0.1 a dragged and released flap still rang
// at 10 substeps of Simbody's explicit integrator (the normal's gradient ~ 1 / len grows stiff).
constexpr double kNormalFade = 0.5;

double HingeNormalLength(const BendingHinge& h, const Eigen::Vector3d& m) {
  return std::sqrt((m.squaredNorm() + h.eps2) / (1 + kNormalFade * kNormalFade));
}
}  // namespace

std::vector<BendingHinge> MakeBendingHinges(const FlapLattice& L) {
  const double hx = L.material[L.Index(1, 0)].x() - L.material[0].x();
  const double hy = L.material[L.Index(0, 1)].y() - L.material[0].y();
  const double cell = hx * hy;
  std::vector<BendingHinge> hinges;
  // Directions (dx, dy) in lattice steps: x, y and the two cell diagonals.
  const int dirs[4][2] = {{1, 0}, {0, 1}, {1, 1}, {1, -1}};
  for (int iy = 0; iy < L.ny; ++iy) {
    for (int ix = 0; ix < L.nx; ++ix) {
      const int b = L.Index(ix, iy);
      // The node's share of a full cell, as its lumped mass: 1 inside, 1/2 on an edge, 1/4 corner.
      const double wx = (ix == 0 || ix == L.nx - 1) ? 0.5 : 1.0;
      const double wy = (iy == 0 || iy == L.ny - 1) ? 0.5 : 1.0;
      for (const auto& d : dirs) {
        const int ax = ix - d[0], ay = iy - d[1], cx = ix + d[0], cy = iy + d[1];
        if (ax < 0 || ax >= L.nx || cx < 0 || cx >= L.nx || ay < 0 || ay >= L.ny || cy < 0 ||
            cy >= L.ny) {
          continue;
        }
        BendingHinge h;
        h.a = L.Index(ax, ay);
        h.b = b;
        h.c = L.Index(cx, cy);
        if (L.is_pinned[h.a] && L.is_pinned[h.b] && L.is_pinned[h.c]) continue;
        // Tangents through the neighbours, not the node itself: with its own triangles' normal a
        // node could pop out of the sheet along a direction its tilted normal no longer sees.
        h.xl = L.Index(std::max(ix - 1, 0), iy);
        h.xr = L.Index(std::min(ix + 1, L.nx - 1), iy);
        h.yd = L.Index(ix, std::max(iy - 1, 0));
        h.yu = L.Index(ix, std::min(iy + 1, L.ny - 1));
        // The normal fades out where the sheet folds onto itself (|m| -> 0) instead of flipping:
        // a unit normal there makes the energy jump and its gradient unbounded, and a flap
        // dragged over its attachment and released kept ringing. Scaled to unit length at the
        // flat sheet's spacing (see HingeNormalLength).
        const double m_flat = (h.xr - h.xl) * hx * ((h.yu - h.yd) / L.nx) * hy;
        h.eps2 = kNormalFade * kNormalFade * m_flat * m_flat;
        const double spacing2 = d[0] * d[0] * hx * hx + d[1] * d[1] * hy * hy;
        h.weight = wx * wy * cell / (1.5 * spacing2 * spacing2);
        h.rest = HingeValue(h, L.draped);
        hinges.push_back(h);
      }
    }
  }
  return hinges;
}

double HingeValue(const BendingHinge& h, const std::vector<Eigen::Vector3d>& x) {
  const Eigen::Vector3d m = (x[h.xr] - x[h.xl]).cross(x[h.yu] - x[h.yd]);
  const Eigen::Vector3d n = m / HingeNormalLength(h, m);
  return n.dot(x[h.a] - 2 * x[h.b] + x[h.c]) - h.rest;
}

namespace {
void AddTo(HingeGradient* g, int node, const Eigen::Vector3d& v) {
  for (int i = 0; i < g->count; ++i) {
    if (g->node[i] == node) {
      g->g[i] += v;
      return;
    }
  }
  g->node[g->count] = node;
  g->g[g->count] = v;
  ++g->count;
}
}  // namespace

double HingeValueAndGradient(const BendingHinge& h, const std::vector<Eigen::Vector3d>& x,
                             HingeGradient* gradient) {
  const Eigen::Vector3d tx = x[h.xr] - x[h.xl], ty = x[h.yu] - x[h.yd];
  const Eigen::Vector3d m = tx.cross(ty);
  const double len = HingeNormalLength(h, m);
  const Eigen::Vector3d n = m / len;
  const Eigen::Vector3d kappa = x[h.a] - 2 * x[h.b] + x[h.c];
  const double c = n.dot(kappa) - h.rest;
  gradient->count = 0;
  AddTo(gradient, h.a, n);
  AddTo(gradient, h.b, -2 * n);
  AddTo(gradient, h.c, n);
  if (len > 0) {
    // d(n . kappa) through n = m / len, len^2 = (|m|^2 + eps2) / (1 + fade^2): u . dm with
    // u = (I - n n^T / (1 + fade^2)) kappa / len, and
    // u . (dtx x ty + tx x dty) = dtx . (ty x u) + dty . (u x tx).
    const Eigen::Vector3d u = (kappa - n.dot(kappa) / (1 + kNormalFade * kNormalFade) * n) / len;
    const Eigen::Vector3d gx = ty.cross(u), gy = u.cross(tx);
    AddTo(gradient, h.xr, gx);
    AddTo(gradient, h.xl, -gx);
    AddTo(gradient, h.yu, gy);
    AddTo(gradient, h.yd, -gy);
  }
  return c;
}

namespace {
// Hinges centred on the same node share its normal: MakeBendingHinges emits them consecutively
// (up to four per node), and xl, xr, yd, yu and eps2 are functions of b alone. The end of the
// run of hinges from `first` that share hinges[first]'s normal.
size_t NormalRunEnd(const std::vector<BendingHinge>& hinges, size_t first) {
  const BendingHinge& h0 = hinges[first];
  size_t end = first + 1;
  while (end < hinges.size()) {
    const BendingHinge& h = hinges[end];
    if (h.b != h0.b || h.xl != h0.xl || h.xr != h0.xr || h.yd != h0.yd || h.yu != h0.yu ||
        h.eps2 != h0.eps2) {
      break;
    }
    ++end;
  }
  return end;
}
}  // namespace

double BendingEnergy(const std::vector<BendingHinge>& hinges, double rigidity,
                     const std::vector<Eigen::Vector3d>& x) {
  double energy = 0;
  for (size_t first = 0; first < hinges.size();) {
    const size_t end = NormalRunEnd(hinges, first);
    const BendingHinge& h0 = hinges[first];
    const Eigen::Vector3d m = (x[h0.xr] - x[h0.xl]).cross(x[h0.yu] - x[h0.yd]);
    const Eigen::Vector3d n = m / HingeNormalLength(h0, m);
    for (size_t i = first; i < end; ++i) {
      const BendingHinge& h = hinges[i];
      const double c = n.dot(x[h.a] - 2 * x[h.b] + x[h.c]) - h.rest;
      energy += 0.5 * rigidity * h.weight * c * c;
    }
    first = end;
  }
  return energy;
}

double AddBendingForces(const std::vector<BendingHinge>& hinges, double rigidity,
                        const std::vector<Eigen::Vector3d>& x, std::vector<Eigen::Vector3d>* f) {
  // The sum over hinges of HingeValueAndGradient's forces, grouped by shared normal: the
  // derivative through the normal is linear in each hinge's u (see there), so the run's hinges
  // sum k c u into one vector U and the normal, its length and the cross products ty x U,
  // U x tx are computed once per node instead of once per hinge (3 instead of 9 cross products
  // for an interior node).
  constexpr double kInvFade = 1.0 / (1 + kNormalFade * kNormalFade);
  std::vector<Eigen::Vector3d>& out = *f;
  double energy = 0;
  for (size_t first = 0; first < hinges.size();) {
    const size_t end = NormalRunEnd(hinges, first);
    const BendingHinge& h0 = hinges[first];
    const Eigen::Vector3d tx = x[h0.xr] - x[h0.xl], ty = x[h0.yu] - x[h0.yd];
    const Eigen::Vector3d m = tx.cross(ty);
    const double len = HingeNormalLength(h0, m);
    const Eigen::Vector3d n = m / len;
    double kc_sum = 0;                                   // sum of k c over the run
    Eigen::Vector3d kc_kappa = Eigen::Vector3d::Zero();  // sum of k c kappa
    for (size_t i = first; i < end; ++i) {
      const BendingHinge& h = hinges[i];
      const double k = rigidity * h.weight;
      const Eigen::Vector3d kappa = x[h.a] - 2 * x[h.b] + x[h.c];
      const double c = n.dot(kappa) - h.rest;
      const double kc = k * c;
      out[h.a] -= kc * n;
      out[h.c] -= kc * n;
      kc_sum += kc;
      kc_kappa += kc * kappa;
      energy += 0.5 * k * c * c;
    }
    out[h0.b] += (2 * kc_sum) * n;
    if (len > 0) {
      const Eigen::Vector3d u = (kc_kappa - (n.dot(kc_kappa) * kInvFade) * n) / len;
      const Eigen::Vector3d gx = ty.cross(u), gy = u.cross(tx);
      out[h0.xr] -= gx;
      out[h0.xl] += gx;
      out[h0.yu] -= gy;
      out[h0.yd] += gy;
    }
    first = end;
  }
  return energy;
}

Eigen::Vector3d HingeNormal(const BendingHinge& h, const std::vector<Eigen::Vector3d>& x) {
  const Eigen::Vector3d m = (x[h.xr] - x[h.xl]).cross(x[h.yu] - x[h.yd]);
  return m / HingeNormalLength(h, m);
}

void HingeNormals(const std::vector<BendingHinge>& hinges, const std::vector<Eigen::Vector3d>& x,
                  std::vector<Eigen::Vector3d>* normals) {
  normals->resize(hinges.size());
  for (size_t i = 0; i < hinges.size(); ++i) {
    // Hinges at the same node are consecutive and share its normal.
    (*normals)[i] = i > 0 && hinges[i].b == hinges[i - 1].b ? (*normals)[i - 1] : HingeNormal(hinges[i], x);
  }
}

void ProjectBending(const std::vector<BendingHinge>& hinges, double rigidity, double dt,
                    const std::vector<double>& inv_mass, const std::vector<Eigen::Vector3d>& normals,
                    std::vector<double>* lambda_per_hinge, std::vector<Eigen::Vector3d>* x,
                    bool reverse) {
  if (rigidity <= 0 || hinges.empty()) return;
  std::vector<double>& lambda = *lambda_per_hinge;
  lambda.resize(hinges.size(), 0.0);
  const double inv_dt2 = 1.0 / (dt * dt);
  const size_t count = hinges.size();
  for (size_t k = 0; k < count; ++k) {
    const size_t i = reverse ? count - 1 - k : k;
    const BendingHinge& h = hinges[i];
    const Eigen::Vector3d& n = normals[i];
    const double wa = inv_mass[h.a], wb = inv_mass[h.b], wc = inv_mass[h.c];
    const double wsum = (wa + 4 * wb + wc) * n.squaredNorm();  // |grad C|^2 weighted by 1/mass
    if (wsum <= 0) continue;
    const double c = n.dot((*x)[h.a] - 2 * (*x)[h.b] + (*x)[h.c]) - h.rest;
    const double alpha = inv_dt2 / (rigidity * h.weight);
    const double dl = (-c - alpha * lambda[i]) / (wsum + alpha);
    lambda[i] += dl;
    const Eigen::Vector3d d = dl * n;
    (*x)[h.a] += wa * d;
    (*x)[h.b] -= 2 * wb * d;
    (*x)[h.c] += wc * d;
  }
}

}  // namespace rb
