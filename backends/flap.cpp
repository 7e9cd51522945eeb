#include "retractbench/backends/flap.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "retractbench/backends/tissue.h"
#include "retractbench/common/error.h"

namespace rb {
namespace {

// Height of the mid-surface laid over kidney and tumour at (x, y): the top of each body grown by
// `clearance` (half the flap thickness). Beyond the kidney's top-view outline the guess keeps
// falling, so the overhang hangs down the sides instead of cutting through the kidney.
double DrapeHeight(const Scene& s, double x, double y, double clearance) {
  const Eigen::Vector3d& c = s.kidney.centre;
  const Eigen::Vector3d r = s.kidney.semi_axes.array() + clearance;
  const double u = (x - c.x()) / r.x(), v = (y - c.y()) / r.y();
  const double rho = std::sqrt(u * u + v * v);
  double z;
  if (rho < 1) {
    z = c.z() + r.z() * std::sqrt(1 - rho * rho);
  } else {
    z = c.z() - 1.5 * (rho - 1) * r.head<2>().minCoeff();  // slope 1.5 below the outline
  }
  const double dx = x - s.tumour.centre.x(), dy = y - s.tumour.centre.y();
  const double rt = s.tumour.radius + clearance, d2 = dx * dx + dy * dy;
  if (d2 < rt * rt) z = std::max(z, s.tumour.centre.z() + std::sqrt(rt * rt - d2));
  return z;
}

bool OnAttachment(Edge e, int ix, int iy, int nx, int ny) {
  switch (e) {
    case Edge::kXMin: return ix == 0;
    case Edge::kXMax: return ix == nx - 1;
    case Edge::kYMin: return iy == 0;
    case Edge::kYMax: return iy == ny - 1;
  }
  return false;
}

}  // namespace

FlapLattice MakeFlapLattice(const Scene& s, int nx, int ny) {
  if (nx < 2 || ny < 2 || nx > 400 || ny > 400) {
    throw Error("flap lattice: expected 2..400 nodes along each side, got " + std::to_string(nx) +
                " x " + std::to_string(ny));
  }
  FlapLattice L;
  L.nx = nx;
  L.ny = ny;
  const int n = nx * ny;
  const double dx = (s.fat.x_max - s.fat.x_min) / (nx - 1);
  const double dy = (s.fat.y_max - s.fat.y_min) / (ny - 1);
  const double clearance = 0.5 * s.fat.thickness;
  L.material.resize(n);
  L.draped.resize(n);
  L.mass.resize(n);
  L.is_pinned.assign(n, 0);
  for (int iy = 0; iy < ny; ++iy) {
    for (int ix = 0; ix < nx; ++ix) {
      const int i = L.Index(ix, iy);
      const double x = s.fat.x_min + ix * dx, y = s.fat.y_min + iy * dy;
      L.material[i] = {x, y, 0};
      L.draped[i] = {x, y, DrapeHeight(s, x, y, clearance)};
      // Lumped mass: each node carries the area of its Voronoi cell on the grid.
      const double wx = (ix == 0 || ix == nx - 1) ? 0.5 : 1.0;
      const double wy = (iy == 0 || iy == ny - 1) ? 0.5 : 1.0;
      L.mass[i] = s.fat.density * s.fat.thickness * dx * dy * wx * wy;
      if (OnAttachment(s.fat.attachment, ix, iy, nx, ny)) {
        L.is_pinned[i] = 1;
        L.pinned.push_back(i);
      }
    }
  }
  auto add = [&](std::vector<FlapLink>& to, int a, int b) {
    if (L.is_pinned[a] && L.is_pinned[b]) return;  // never moves; would only distort strain
    to.push_back({a, b, (L.draped[a] - L.draped[b]).norm()});
  };
  for (int iy = 0; iy < ny; ++iy) {
    for (int ix = 0; ix < nx; ++ix) {
      const int i = L.Index(ix, iy);
      if (ix + 1 < nx) add(L.stretch, i, L.Index(ix + 1, iy));
      if (iy + 1 < ny) add(L.stretch, i, L.Index(ix, iy + 1));
      if (ix + 1 < nx && iy + 1 < ny) {
        add(L.shear, i, L.Index(ix + 1, iy + 1));
        add(L.shear, L.Index(ix + 1, iy), L.Index(ix, iy + 1));
        L.triangles.push_back({i, L.Index(ix + 1, iy), L.Index(ix + 1, iy + 1)});
        L.triangles.push_back({i, L.Index(ix + 1, iy + 1), L.Index(ix, iy + 1)});
      }
      if (ix + 2 < nx) add(L.bend, i, L.Index(ix + 2, iy));
      if (iy + 2 < ny) add(L.bend, i, L.Index(ix, iy + 2));
    }
  }
  return L;
}

void CheckRestorable(const TissueState& s, const FlapLattice& lattice, const std::string& backend) {
  if (static_cast<int>(s.x.size()) != lattice.size() || s.v.size() != s.x.size() ||
      s.offsets.size() != s.grasped.size()) {
    throw Error(backend + ": cannot restore a state of " + std::to_string(s.x.size()) +
                " nodes into a flap of " + std::to_string(lattice.size()));
  }
  for (int i : s.grasped) {
    if (i < 0 || i >= lattice.size() || lattice.is_pinned[i]) {
      throw Error(backend + ": cannot restore a state grasping node " + std::to_string(i) +
                  " (out of range or pinned)");
    }
  }
}

double RestKineticEnergyBound(const FlapLattice& L) {
  double free_mass = 0;
  for (int i = 0; i < L.size(); ++i) free_mass += L.is_pinned[i] ? 0 : L.mass[i];
  return 0.5 * free_mass * kRestSpeed * kRestSpeed;
}

double MaxStrain(const FlapLattice& L, const std::vector<Eigen::Vector3d>& x) {
  double m = 0;
  for (const auto* links : {&L.stretch, &L.shear}) {
    for (const FlapLink& l : *links) m = std::max(m, (x[l.a] - x[l.b]).norm() / l.rest - 1.0);
  }
  return m;
}

std::vector<double> NodeStrain(const FlapLattice& L, const std::vector<Eigen::Vector3d>& x) {
  std::vector<double> s(L.size(), 0.0);
  for (const auto* links : {&L.stretch, &L.shear}) {
    for (const FlapLink& l : *links) {
      const double e = std::max(0.0, (x[l.a] - x[l.b]).norm() / l.rest - 1.0);
      s[l.a] = std::max(s[l.a], e);
      s[l.b] = std::max(s[l.b], e);
    }
  }
  return s;
}

Eigen::Vector3d ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  }
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

SurfaceDistance::SurfaceDistance(const FlapLattice& lattice, const std::vector<Eigen::Vector3d>& x,
                                 double max_distance)
    : lattice_(&lattice), x_(&x), max_distance_(max_distance) {
  Eigen::Vector3d lo = x[0], hi = x[0];
  for (const auto& p : x) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  // Cells a little larger than the query radius: a query visits at most 2x2x2 neighbours' worth.
  cell_ = std::max(2.0 * max_distance, 1e-3);
  origin_ = lo - Eigen::Vector3d::Constant(max_distance + 1e-9);
  const Eigen::Vector3d extent = hi - lo + Eigen::Vector3d::Constant(2 * max_distance + 2e-9);
  dims_ = (extent / cell_).array().ceil().cast<int>().max(1).matrix();
  const long cells = long(dims_.x()) * dims_.y() * dims_.z();
  if (cells > 4'000'000) {  // a torn-apart mesh: fall back to coarser cells
    cell_ = std::cbrt(extent.prod() / 4e6) * 1.01;
    dims_ = (extent / cell_).array().ceil().cast<int>().max(1).matrix();
  }
  const int ncell = dims_.x() * dims_.y() * dims_.z();
  std::vector<int> count(ncell + 1, 0);
  auto for_cells = [&](int t, auto&& fn) {
    const auto& tri = lattice.triangles[t];
    Eigen::Vector3d tlo = x[tri[0]].cwiseMin(x[tri[1]]).cwiseMin(x[tri[2]]);
    Eigen::Vector3d thi = x[tri[0]].cwiseMax(x[tri[1]]).cwiseMax(x[tri[2]]);
    const Eigen::Vector3i a = ((tlo - origin_) / cell_).array().floor().cast<int>().max(0).matrix();
    const Eigen::Vector3i b = ((thi - origin_) / cell_).array().floor().cast<int>().matrix()
                                  .cwiseMin(dims_ - Eigen::Vector3i::Ones());
    for (int k = a.z(); k <= b.z(); ++k)
      for (int j = a.y(); j <= b.y(); ++j)
        for (int i = a.x(); i <= b.x(); ++i) fn((k * dims_.y() + j) * dims_.x() + i);
  };
  const int nt = static_cast<int>(lattice.triangles.size());
  for (int t = 0; t < nt; ++t) for_cells(t, [&](int c) { ++count[c + 1]; });
  for (int c = 0; c < ncell; ++c) count[c + 1] += count[c];
  cell_start_ = count;
  items_.resize(count[ncell]);
  std::vector<int> fill(count.begin(), count.end() - 1);
  for (int t = 0; t < nt; ++t) for_cells(t, [&](int c) { items_[fill[c]++] = t; });
}

double SurfaceDistance::Query(const Eigen::Vector3d& p, Eigen::Vector3d* closest) const {
  const double inf = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d q = (p - origin_) / cell_;
  const Eigen::Vector3d r = Eigen::Vector3d::Constant(max_distance_ / cell_);
  const Eigen::Vector3i a = (q - r).array().floor().cast<int>().max(0).matrix();
  const Eigen::Vector3i b = (q + r).array().floor().cast<int>().matrix()
                                .cwiseMin(dims_ - Eigen::Vector3i::Ones());
  if ((a.array() > b.array()).any()) return inf;
  double best2 = max_distance_ * max_distance_;
  bool found = false;
  const auto& x = *x_;
  // Ascending cells and triangles with a strict '<' keep ties deterministic.
  for (int k = a.z(); k <= b.z(); ++k) {
    for (int j = a.y(); j <= b.y(); ++j) {
      for (int i = a.x(); i <= b.x(); ++i) {
        const int c = (k * dims_.y() + j) * dims_.x() + i;
        for (int s = cell_start_[c]; s < cell_start_[c + 1]; ++s) {
          const auto& tri = lattice_->triangles[items_[s]];
          const Eigen::Vector3d cp = ClosestPointOnTriangle(p, x[tri[0]], x[tri[1]], x[tri[2]]);
          const double d2 = (cp - p).squaredNorm();
          if (d2 < best2 || (!found && d2 <= best2)) {
            best2 = d2;
            found = true;
            if (closest) *closest = cp;
          }
        }
      }
    }
  }
  return found ? std::sqrt(best2) : inf;
}

}  // namespace rb
