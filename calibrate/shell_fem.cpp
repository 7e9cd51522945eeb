#include "retractbench/calibrate/shell_fem.h"

#include <ceres/jet.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#include <cmath>
#include <limits>

#include "retractbench/common/error.h"
#include "retractbench/common/validate.h"

namespace rb {

bool ShellFemOptions::IsValid(std::string* why) const {
  return valid::InRange(why, "gravity", gravity, 0.0, 1000.0) &&
         valid::Positive(why, "contact_stiffness", contact_stiffness, 1e15) &&
         valid::InRange(why, "max_iterations", max_iterations, 1, 1'000'000) &&
         valid::Positive(why, "step_tolerance", step_tolerance, 1.0) &&
         valid::Positive(why, "relative_force_tolerance", relative_force_tolerance, 1.0) &&
         valid::That(why, min_stencil_ratio >= 0 && min_stencil_ratio < 1, "min_stencil_ratio",
                     "a number in [0, 1), got " + valid::Shown(min_stencil_ratio));
}

bool ShellMaterial::IsValid(std::string* why) const {
  return valid::Positive(why, "youngs_modulus", youngs_modulus, 1e12) &&
         valid::That(why, poisson_ratio >= 0 && poisson_ratio < 0.5, "poisson_ratio",
                     "a number in [0, 0.5), got " + valid::Shown(poisson_ratio)) &&
         valid::Positive(why, "density", density, 1e5) &&
         valid::Positive(why, "thickness", thickness, 1.0);
}
namespace {

template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;

// Membrane energy of one triangle, J (thickness * area * W). Returns false if inverted.
template <typename T>
bool MembraneEnergy(const Vec3<T>& x0, const Vec3<T>& x1, const Vec3<T>& x2,
                    const Eigen::Matrix2d& dm_inv, double t_area, double mu, double lam, T* e) {
  Eigen::Matrix<T, 3, 2> ds;
  ds.col(0) = x1 - x0;
  ds.col(1) = x2 - x0;
  const Eigen::Matrix<T, 3, 2> f = ds * dm_inv.cast<T>();
  const Eigen::Matrix<T, 2, 2> c = f.transpose() * f;
  const T det = c(0, 0) * c(1, 1) - c(0, 1) * c(1, 0);
  if (!(det > T(1e-12))) return false;
  using std::log;
  const T ln_j = T(0.5) * log(det);
  *e = T(t_area) * (T(0.5 * mu) * (c(0, 0) + c(1, 1) - T(2) - T(2) * ln_j) + T(0.5 * lam) * ln_j * ln_j);
  return true;
}

// Second fundamental form (b_uu, b_vv, b_uv) at a grid node from its 3x3 neighbourhood
// p[(dv + 1) * 3 + (du + 1)].
template <typename T>
Vec3<T> FundamentalForm(const Vec3<T>* p, double hu, double hv) {
  const Vec3<T> xu = (p[5] - p[3]) / T(2 * hu);
  const Vec3<T> xv = (p[7] - p[1]) / T(2 * hv);
  Vec3<T> n = xu.cross(xv);
  n /= n.norm();
  const Vec3<T> xuu = (p[5] - T(2) * p[4] + p[3]) / T(hu * hu);
  const Vec3<T> xvv = (p[7] - T(2) * p[4] + p[1]) / T(hv * hv);
  const Vec3<T> xuv = (p[8] - p[6] - p[2] + p[0]) / T(4 * hu * hv);
  return {n.dot(xuu), n.dot(xvv), n.dot(xuv)};
}

// Distance to an obstacle, smooth enough to differentiate: for an ellipsoid the Newton-step
// estimate (L - 1) / |grad L| of L(p) = |(p - c) / a|^2, exact on the surface and within
// ~d^2 / R (< 0.05 mm at the 1.5 mm contact offset) near it; exact for a sphere. The exact
// geometry.h distance is a bisection, and differencing it gave gradients too noisy (~1e-7 N)
// for Newton's last digits.
template <typename T>
T ObstacleDistance(const Ellipsoid& e, const Vec3<T>& p) {
  const Vec3<T> q = p - e.centre.cast<T>();
  const Vec3<T> a2 = e.semi_axes.cwiseProduct(e.semi_axes).cast<T>();
  const T level = q.cwiseQuotient(a2).dot(q);
  const T grad = (T(2) * q.cwiseQuotient(a2)).norm();
  return (level - T(1)) / grad;
}
template <typename T>
T ObstacleDistance(const Sphere& s, const Vec3<T>& p) {
  return (p - s.centre.cast<T>()).norm() - T(s.radius);
}

}  // namespace

ShellFem::ShellFem(int nu, int nv, Eigen::Vector2d material_min, Eigen::Vector2d material_max,
                   std::vector<Eigen::Vector3d> reference, ShellMaterial material,
                   ShellFemOptions options)
    : nu_(nu), nv_(nv), min_(material_min), ref_(std::move(reference)), material_(material),
      options_(CheckValid(options, "shell FEM")) {
  CheckValid(material_, "shell FEM: material");
  if (nu < 3 || nv < 3) throw Error("shell FEM: the grid needs at least 3 x 3 nodes");
  if (static_cast<int>(ref_.size()) != nu * nv) throw Error("shell FEM: reference size mismatch");
  hu_ = (material_max.x() - material_min.x()) / (nu - 1);
  hv_ = (material_max.y() - material_min.y()) / (nv - 1);
  x_ = ref_;
  fixed_.assign(size(), 0);
  area_.assign(size(), 0);
  // Triangles: the reference edge matrix in an orthonormal frame of the triangle's own plane.
  for (int iv = 0; iv + 1 < nv; ++iv) {
    for (int iu = 0; iu + 1 < nu; ++iu) {
      const int a = Index(iu, iv), b = Index(iu + 1, iv), c = Index(iu + 1, iv + 1), d = Index(iu, iv + 1);
      for (const std::array<int, 3>& tri : {std::array<int, 3>{a, b, c}, std::array<int, 3>{a, c, d}}) {
        const Eigen::Vector3d e1 = ref_[tri[1]] - ref_[tri[0]], e2 = ref_[tri[2]] - ref_[tri[0]];
        const Eigen::Vector3d t1 = e1.normalized();
        const Eigen::Vector3d t2 = (e2 - e2.dot(t1) * t1).normalized();
        Eigen::Matrix2d dm;
        dm << e1.dot(t1), e2.dot(t1), 0, e2.dot(t2);
        const double area = 0.5 * e1.cross(e2).norm();
        triangles_.push_back({tri, dm.inverse(), area});
        for (int k : tri) area_[k] += area / 3;
      }
    }
  }
  // Bending stencils at interior nodes; each node's share of the sheet (trapezoid weights in
  // material coordinates) goes to its nearest interior node, so the free edges carry bending.
  const double e = material_.youngs_modulus, nu_p = material_.poisson_ratio, t = material_.thickness;
  const double bending = e * t * t * t / (12 * (1 - nu_p * nu_p));
  std::vector<double> weight(size(), 0);
  for (int iv = 0; iv < nv; ++iv) {
    for (int iu = 0; iu < nu; ++iu) {
      const double w = (iu == 0 || iu == nu - 1 ? 0.5 : 1) * (iv == 0 || iv == nv - 1 ? 0.5 : 1);
      weight[Index(std::clamp(iu, 1, nu - 2), std::clamp(iv, 1, nv - 2))] += w * hu_ * hv_;
    }
  }
  for (int iv = 1; iv + 1 < nv; ++iv) {
    for (int iu = 1; iu + 1 < nu; ++iu) {
      Eigen::Vector3d p[9];
      for (int dv = -1; dv <= 1; ++dv)
        for (int du = -1; du <= 1; ++du) p[(dv + 1) * 3 + du + 1] = ref_[Index(iu + du, iv + dv)];
      const Eigen::Vector3d xu = (p[5] - p[3]) / (2 * hu_), xv = (p[7] - p[1]) / (2 * hv_);
      Eigen::Matrix2d metric;
      metric << xu.dot(xu), xu.dot(xv), xu.dot(xv), xv.dot(xv);
      const Eigen::Matrix2d a_inv = metric.inverse();
      const double area = weight[Index(iu, iv)] * std::sqrt(metric.determinant());
      // The energy is a quadratic form in k = (k_uu, k_vv, k_uv); M from its bilinear form.
      const Eigen::Matrix2d basis[3] = {(Eigen::Matrix2d() << 1, 0, 0, 0).finished(),
                                        (Eigen::Matrix2d() << 0, 0, 0, 1).finished(),
                                        (Eigen::Matrix2d() << 0, 1, 1, 0).finished()};
      Eigen::Matrix3d m;
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
          const Eigen::Matrix2d pi = a_inv * basis[i], pj = a_inv * basis[j];
          m(i, j) = bending * area * (nu_p * pi.trace() * pj.trace() + (1 - nu_p) * (pi * pj).trace());
        }
      }
      const Eigen::LLT<Eigen::Matrix3d> llt(m);
      stencils_.push_back({Index(iu, iv), FundamentalForm<double>(p, hu_, hv_), Eigen::Matrix3d(llt.matrixU()),
                           (p[5] - p[3]).norm(), (p[7] - p[1]).norm(), xu.cross(xv).norm() / (xu.norm() * xv.norm())});
    }
  }
}

bool ShellFem::Folded(const Stencil& s, const Eigen::Vector3d* p) const {
  const double r = options_.min_stencil_ratio;
  const Eigen::Vector3d du = p[5] - p[3], dv = p[7] - p[1];
  const double lu = du.norm(), lv = dv.norm();
  return lu < r * s.chord_u || lv < r * s.chord_v || du.cross(dv).norm() < r * s.sine * lu * lv;
}

Eigen::Vector2d ShellFem::Material(int node) const {
  return min_ + Eigen::Vector2d((node % nu_) * hu_, (node / nu_) * hv_);
}

void ShellFem::Fix(int node, const Eigen::Vector3d& x) {
  fixed_.at(node) = 1;
  x_[node] = x;
}
void ShellFem::Free(int node) { fixed_.at(node) = 0; }

void ShellFem::set_positions(std::vector<Eigen::Vector3d> x) {
  if (x.size() != x_.size()) throw Error("shell FEM: positions of the wrong size");
  x_ = std::move(x);
}

Eigen::Vector3d ShellFem::Interpolate(const Eigen::Vector2d& material) const {
  const double fu = std::clamp((material.x() - min_.x()) / hu_, 0.0, nu_ - 1.0);
  const double fv = std::clamp((material.y() - min_.y()) / hv_, 0.0, nv_ - 1.0);
  const int iu = std::min(static_cast<int>(fu), nu_ - 2), iv = std::min(static_cast<int>(fv), nv_ - 2);
  const double s = fu - iu, t = fv - iv;
  return (1 - s) * (1 - t) * x_[Index(iu, iv)] + s * (1 - t) * x_[Index(iu + 1, iv)] +
         (1 - s) * t * x_[Index(iu, iv + 1)] + s * t * x_[Index(iu + 1, iv + 1)];
}

double ShellFem::Energy(const std::vector<Eigen::Vector3d>& x) const { return Gradient(x, nullptr, nullptr, false, false); }

double ShellFem::Gradient(const std::vector<Eigen::Vector3d>& x, std::vector<double>* g,
                          std::vector<Eigen::Triplet<double>>* h, bool project, bool exact_bending) const {
  const double inf = std::numeric_limits<double>::infinity();
  const double e = material_.youngs_modulus, nu_p = material_.poisson_ratio, t = material_.thickness;
  const double mu = e / (2 * (1 + nu_p)), lam3 = e * nu_p / ((1 + nu_p) * (1 - 2 * nu_p));
  const double lam = 2 * mu * lam3 / (lam3 + 2 * mu);
  if (g) g->assign(3 * size(), 0.0);
  double energy = 0;
  // Membrane: gradient by forward-mode autodiff, exact Hessian.
  using Jet9 = ceres::Jet<double, 9>;
  auto element_gradient = [&](const Triangle& tri, const Eigen::Matrix<double, 9, 1>& q,
                              Eigen::Matrix<double, 9, 1>* grad) {
    Vec3<Jet9> p[3];
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) p[k][c] = Jet9(q[3 * k + c], 3 * k + c);
    Jet9 en;
    if (!MembraneEnergy(p[0], p[1], p[2], tri.dm_inv, t * tri.area, mu, lam, &en)) return inf;
    if (grad) *grad = en.v;
    return en.a;
  };
  for (const Triangle& tri : triangles_) {
    Eigen::Matrix<double, 9, 1> q;
    for (int k = 0; k < 3; ++k) q.segment<3>(3 * k) = x[tri.node[k]];
    if (!g) {
      double en = 0;
      if (!MembraneEnergy<double>(q.segment<3>(0), q.segment<3>(3), q.segment<3>(6), tri.dm_inv,
                                  t * tri.area, mu, lam, &en))
        return inf;
      energy += en;
      continue;
    }
    Eigen::Matrix<double, 9, 1> grad;
    const double en = element_gradient(tri, q, &grad);
    if (!std::isfinite(en)) return inf;
    energy += en;
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) (*g)[3 * tri.node[k] + c] += grad[3 * k + c];
    if (h) {
      // Exact Hessian, column by column: the directional derivative of the gradient
      // t A (F S) G^T. Finite differences of the gradient were not enough: a thin sheet's
      // bending modes are ~1e-9 of its membrane stiffness, below their truncation error.
      const Eigen::Matrix2d& gm = tri.dm_inv;
      Eigen::Matrix<double, 3, 2> ds;
      ds.col(0) = x[tri.node[1]] - x[tri.node[0]];
      ds.col(1) = x[tri.node[2]] - x[tri.node[0]];
      const Eigen::Matrix<double, 3, 2> f = ds * gm;
      const Eigen::Matrix2d c = f.transpose() * f, c_inv = c.inverse();
      const double ln_j = 0.5 * std::log(c.determinant());
      const Eigen::Matrix2d sk = mu * (Eigen::Matrix2d::Identity() - c_inv) + lam * ln_j * c_inv;
      Eigen::Matrix<double, 9, 9> hess;
      for (int j = 0; j < 9; ++j) {
        Eigen::Matrix<double, 3, 2> d_ds = Eigen::Matrix<double, 3, 2>::Zero();
        const int node = j / 3, comp = j % 3;
        if (node == 0) d_ds.row(comp).setConstant(-1);
        else d_ds(comp, node - 1) = 1;
        const Eigen::Matrix<double, 3, 2> df = d_ds * gm;
        const Eigen::Matrix2d dc = df.transpose() * f + f.transpose() * df;
        const Eigen::Matrix2d ds_k = (mu - lam * ln_j) * (c_inv * dc * c_inv) + 0.5 * lam * (c_inv * dc).trace() * c_inv;
        const Eigen::Matrix<double, 3, 2> dg = t * tri.area * (df * sk + f * ds_k) * gm.transpose();
        hess.block<3, 1>(3, j) = dg.col(0);
        hess.block<3, 1>(6, j) = dg.col(1);
        hess.block<3, 1>(0, j) = -dg.col(0) - dg.col(1);
      }
      // Projected onto the PSD cone only on request: clipping a compressed (folding) triangle's
      // negative geometric stiffness keeps Newton descending far from equilibrium, but near it
      // costs the quadratic convergence, so Solve() asks for it only when the exact assembled
      // Hessian is not positive definite.
      hess = 0.5 * (hess + hess.transpose()).eval();
      if (project) {
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>> eig(hess);
        hess = eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).asDiagonal() * eig.eigenvectors().transpose();
      }
      for (int a = 0; a < 9; ++a)
        for (int b = 0; b < 9; ++b)
          h->emplace_back(3 * tri.node[a / 3] + a % 3, 3 * tri.node[b / 3] + b % 3, hess(a, b));
    }
  }
  // Bending: 0.5 |r|^2 with r = L^T (b - b_ref); gradient J^T r by forward-mode autodiff.
  using Jet27 = ceres::Jet<double, 27>;
  for (const Stencil& s : stencils_) {
    const int iu = s.centre % nu_, iv = s.centre / nu_;
    int nodes[9];
    for (int dv = -1; dv <= 1; ++dv)
      for (int du = -1; du <= 1; ++du) nodes[(dv + 1) * 3 + du + 1] = Index(iu + du, iv + dv);
    Eigen::Vector3d p[9];
    for (int k = 0; k < 9; ++k) p[k] = x[nodes[k]];
    // Folded back at the node: the stencil no longer sees the bend (n . x_uu of a hairpin is
    // ~0, and its normal flips), so without this the sheet could crease there for free.
    if (Folded(s, p)) return inf;
    if (!g) {
      const Eigen::Vector3d r = s.l_t * (FundamentalForm<double>(p, hu_, hv_) - s.b_ref);
      if (!r.allFinite()) return inf;
      energy += 0.5 * r.squaredNorm();
      continue;
    }
    Vec3<Jet27> pj[9];
    for (int k = 0; k < 9; ++k)
      for (int c = 0; c < 3; ++c) pj[k][c] = Jet27(x[nodes[k]][c], 3 * k + c);
    const Vec3<Jet27> r = s.l_t.cast<Jet27>() * (FundamentalForm<Jet27>(pj, hu_, hv_) - s.b_ref.cast<Jet27>());
    Eigen::Matrix<double, 3, 27> jac;
    Eigen::Vector3d rv;
    for (int i = 0; i < 3; ++i) {
      rv[i] = r[i].a;
      jac.row(i) = r[i].v.transpose();
    }
    if (!rv.allFinite()) return inf;
    energy += 0.5 * rv.squaredNorm();
    const Eigen::Matrix<double, 27, 1> grad = jac.transpose() * rv;
    for (int k = 0; k < 27; ++k) (*g)[3 * nodes[k / 3] + k % 3] += grad[k];
    if (h && !exact_bending) {
      // Gauss-Newton: J^T J. The dropped term (r . d2r) is second order in the curvature change;
      // Solve() asks for the exact Hessian when Gauss-Newton stalls (a sharp fold).
      const Eigen::Matrix<double, 27, 27> gn = jac.transpose() * jac;
      for (int a = 0; a < 27; ++a)
        for (int b = 0; b < 27; ++b)
          h->emplace_back(3 * nodes[a / 3] + a % 3, 3 * nodes[b / 3] + b % 3, gn(a, b));
    } else if (h) {
      // The exact Hessian: central differences of the exact (autodiff) gradient.
      auto stencil_gradient = [&](const Eigen::Matrix<double, 27, 1>& q) {
        Vec3<Jet27> pq[9];
        for (int k = 0; k < 9; ++k)
          for (int c = 0; c < 3; ++c) pq[k][c] = Jet27(q[3 * k + c], 3 * k + c);
        const Vec3<Jet27> rq = s.l_t.cast<Jet27>() * (FundamentalForm<Jet27>(pq, hu_, hv_) - s.b_ref.cast<Jet27>());
        Eigen::Matrix<double, 27, 1> out = Eigen::Matrix<double, 27, 1>::Zero();
        for (int i = 0; i < 3; ++i) out += rq[i].a * rq[i].v;
        return out;
      };
      Eigen::Matrix<double, 27, 1> q;
      for (int k = 0; k < 9; ++k) q.segment<3>(3 * k) = x[nodes[k]];
      Eigen::Matrix<double, 27, 27> hess;
      const double step = 1e-4 * std::min(hu_, hv_);
      for (int j = 0; j < 27; ++j) {
        Eigen::Matrix<double, 27, 1> qp = q, qm = q;
        qp[j] += step;
        qm[j] -= step;
        hess.col(j) = (stencil_gradient(qp) - stencil_gradient(qm)) / (2 * step);
      }
      for (int a = 0; a < 27; ++a)
        for (int b = 0; b < 27; ++b)
          h->emplace_back(3 * nodes[a / 3] + a % 3, 3 * nodes[b / 3] + b % 3, 0.5 * (hess(a, b) + hess(b, a)));
    }
  }
  // Gravity and contact, per node.
  const double offset = 0.5 * t;
  for (int i = 0; i < size(); ++i) {
    const double mass = material_.density * t * area_[i];
    energy += mass * options_.gravity * x[i].z();
    if (g) (*g)[3 * i + 2] += mass * options_.gravity;
    if (ellipsoids_.empty() && spheres_.empty()) continue;
    using Jet3 = ceres::Jet<double, 3>;
    const Vec3<Jet3> p(Jet3(x[i].x(), 0), Jet3(x[i].y(), 1), Jet3(x[i].z(), 2));
    // One penalty per obstacle, summed: a penalty on the distance to the nearest one has a kink
    // where two are equally near (the groove round the tumour's base), and a node caught there
    // kept Newton cycling between the two normals (the 0.83 mm grid's rest state).
    const double k = options_.contact_stiffness * area_[i];
    auto penalise = [&](const Jet3& d) {
      if (d.a >= offset) return;
      const double depth = offset - d.a;
      energy += 0.5 * k * depth * depth;
      if (!g) return;
      const Eigen::Vector3d grad_d = d.v;
      for (int c = 0; c < 3; ++c) (*g)[3 * i + c] -= k * depth * grad_d[c];
      if (h)
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) h->emplace_back(3 * i + a, 3 * i + b, k * grad_d[a] * grad_d[b]);
    };
    for (const Ellipsoid& e : ellipsoids_) penalise(ObstacleDistance(e, p));
    for (const Sphere& sp : spheres_) penalise(ObstacleDistance(sp, p));
  }
  return energy;
}

ShellSolveReport ShellFem::Solve() {
  // Gauss-Newton bending converges linearly across a sharp fold; past this many iterations the
  // (5x costlier) exact bending Hessian takes over.
  constexpr int kExactBendingAfter = 25;
  // Free DOFs numbered densely.
  std::vector<int> dof(3 * size(), -1);
  int n = 0;
  for (int i = 0; i < size(); ++i)
    if (!fixed_[i])
      for (int c = 0; c < 3; ++c) dof[3 * i + c] = n++;
  ShellSolveReport report;
  std::vector<double> g;
  std::vector<Eigen::Triplet<double>> triplets, reduced;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
  double regularisation = 0;
  double heaviest = 0;
  for (int i = 0; i < size(); ++i) heaviest = std::max(heaviest, material_.density * material_.thickness * area_[i] * options_.gravity);
  const double force_tolerance = options_.relative_force_tolerance * heaviest;
  for (report.iterations = 0; report.iterations < options_.max_iterations; ++report.iterations) {
    triplets.clear();
    const bool exact_bending = report.iterations >= kExactBendingAfter;
    report.energy = Gradient(x_, &g, &triplets, false, exact_bending);
    if (!std::isfinite(report.energy)) {
      report.failure = "the start state has an inverted triangle or a folded bending stencil";
      break;
    }
    Eigen::VectorXd gr(n);
    for (int k = 0; k < 3 * size(); ++k)
      if (dof[k] >= 0) gr[dof[k]] = g[k];
    report.max_force = n ? gr.cwiseAbs().maxCoeff() : 0;
    if (report.max_force < force_tolerance) {
      report.converged = true;
      break;
    }
    // Newton direction from the exact Hessian if it is positive definite (up to a tiny shift),
    // else from the element-wise projected one, shifted until it factorises.
    Eigen::VectorXd step;
    double scale = 0;
    for (bool project : {false, true}) {
      if (project) {
        triplets.clear();
        Gradient(x_, &g, &triplets, true, exact_bending);
      }
      reduced.clear();
      for (const auto& tr : triplets)
        if (dof[tr.row()] >= 0 && dof[tr.col()] >= 0) reduced.emplace_back(dof[tr.row()], dof[tr.col()], tr.value());
      Eigen::SparseMatrix<double> hess(n, n);
      hess.setFromTriplets(reduced.begin(), reduced.end());
      // No shift unless needed: a thin sheet's bending modes are ~1e-9 of its membrane
      // stiffness, so even a 1e-10 relative shift turned Newton into a slow linear iteration.
      scale = hess.diagonal().cwiseAbs().maxCoeff();
      const double limit = project ? scale : 1e-10 * scale;
      // (The carried-over shift is capped at this iteration's limit: the scale can shrink.)
      for (double shift = project ? std::min(regularisation, limit) : 0; shift <= limit; shift = std::max(shift * 100, 1e-14 * scale)) {
        Eigen::SparseMatrix<double> shifted = hess;
        for (int k = 0; k < n; ++k) shifted.coeffRef(k, k) += shift;
        solver.compute(shifted);
        if (solver.info() == Eigen::Success && solver.vectorD().minCoeff() > 0) {
          step = solver.solve(-gr);
          if (step.allFinite() && step.dot(gr) < 0) break;
        }
        step.resize(0);
      }
      if (step.size() == n) break;
    }
    if (step.size() != n) {
      report.failure = "no descent direction";
      break;
    }
    // Backtracking (Armijo) line search on the exact energy.
    const double slope = step.dot(gr);
    double alpha = 1;
    std::vector<Eigen::Vector3d> trial = x_;
    double e_trial = 0;
    for (int ls = 0;; ++ls) {
      for (int i = 0; i < size(); ++i)
        for (int c = 0; c < 3; ++c)
          if (dof[3 * i + c] >= 0) trial[i][c] = x_[i][c] + alpha * step[dof[3 * i + c]];
      e_trial = Energy(trial);
      if (e_trial <= report.energy + 1e-4 * alpha * slope) break;
      if (ls > 20) { alpha = 0; break; }
      alpha *= 0.5;
    }
    // The energy's round-off (~1e-16 of a ~1e-2 J total) hides decreases of force * step below
    // ~1e-18 J: with a Newton step under 10 nm, or net forces under 1% of a node's weight, that
    // is equilibrium for every purpose here.
    const bool round_off = step.cwiseAbs().maxCoeff() < 100 * options_.step_tolerance;
    if (alpha == 0 || (alpha < 1e-3 && round_off)) {
      report.converged = round_off || report.max_force < 1e3 * force_tolerance;
      break;
    }
    x_ = trial;
    // Line searches that cut the step hard mean the quadratic model is poor: shift more.
    regularisation = alpha < 0.1 ? std::min(scale, std::max(regularisation * 10, 1e-12 * scale)) : regularisation * 0.1;
    if (alpha == 1 && step.cwiseAbs().maxCoeff() < options_.step_tolerance) {
      report.energy = e_trial;
      report.converged = true;
      ++report.iterations;
      break;
    }
  }
  if (!report.converged && report.failure.empty())
    report.failure = report.iterations >= options_.max_iterations ? "iteration limit" : "the line search stalled";
  return report;
}

}  // namespace rb
