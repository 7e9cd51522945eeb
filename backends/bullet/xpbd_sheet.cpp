#include "bullet/xpbd_sheet.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace rb {

static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double), "the sweeps index positions as a flat array");

namespace {

// Greedy colouring: each constraint gets the smallest colour that none of the constraints before
// it sharing a node has. Returns the constraints' order sorted by colour (stably) and each
// colour's first position (plus the end).
template <size_t K>
std::vector<size_t> ColourOrder(const std::vector<std::array<int, K>>& nodes_of, int nodes,
                                std::vector<int>* colour_begin) {
  std::vector<uint64_t> used(nodes, 0);  // bit c: a constraint of colour c touches the node
  std::vector<int> colour(nodes_of.size());
  int colours = 0;
  for (size_t i = 0; i < nodes_of.size(); ++i) {
    uint64_t taken = 0;
    for (int node : nodes_of[i]) taken |= used[node];
    int c = 0;
    while (taken >> c & 1) ++c;  // a lattice node meets at most ~12 constraints: c < 64
    for (int node : nodes_of[i]) used[node] |= uint64_t{1} << c;
    colour[i] = c;
    colours = std::max(colours, c + 1);
  }
  std::vector<size_t> order(nodes_of.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t p, size_t q) { return colour[p] < colour[q]; });
  colour_begin->assign(colours + 1, 0);
  for (size_t i = 0; i < order.size(); ++i) (*colour_begin)[colour[order[i]] + 1] = int(i + 1);
  for (int c = 1; c <= colours; ++c) (*colour_begin)[c] = std::max((*colour_begin)[c], (*colour_begin)[c - 1]);
  return order;
}

}  // namespace

XpbdSheet::XpbdSheet(const std::vector<SheetSpring>& springs, const std::vector<BendingHinge>& hinges,
                     int nodes, double rigidity)
    : normal_(nodes, Eigen::Vector3d::Zero()), normal2_(nodes, 0.0) {
  std::vector<SheetSpring> live;
  for (const SheetSpring& s : springs) {
    if (s.k > 0) live.push_back(s);
  }
  std::vector<std::array<int, 2>> spring_nodes;
  for (const SheetSpring& s : live) spring_nodes.push_back({s.a, s.b});
  for (size_t i : ColourOrder(spring_nodes, nodes, &springs_.colour_begin)) {
    springs_.a.push_back(live[i].a);
    springs_.b.push_back(live[i].b);
    springs_.rest.push_back(live[i].rest);
    springs_.compliance.push_back(1 / live[i].k);
  }
  const size_t ns = springs_.a.size();
  for (auto* v : {&springs_.alpha, &springs_.wa, &springs_.wb, &springs_.inv_den, &springs_.lambda}) v->assign(ns, 0.0);

  bending_ = rigidity > 0 && !hinges.empty();
  if (bending_) {
    std::vector<std::array<int, 3>> hinge_nodes;
    for (const BendingHinge& h : hinges) {
      hinge_nodes.push_back({h.a, h.b, h.c});
      if (frames_.empty() || frames_.back().node != h.b) frames_.push_back({h.b, h.xl, h.xr, h.yd, h.yu, h.eps2});
    }
    for (size_t i : ColourOrder(hinge_nodes, nodes, &hinges_.colour_begin)) {
      hinges_.a.push_back(hinges[i].a);
      hinges_.b.push_back(hinges[i].b);
      hinges_.c.push_back(hinges[i].c);
      hinges_.rest.push_back(hinges[i].rest);
      hinges_.compliance.push_back(1 / (rigidity * hinges[i].weight));
    }
    const size_t nh = hinges_.a.size();
    for (auto* v : {&hinges_.alpha, &hinges_.wa, &hinges_.wb2, &hinges_.wc, &hinges_.wsum, &hinges_.lambda}) v->assign(nh, 0.0);
  }
}

void XpbdSheet::Prepare(double h, const std::vector<double>& w) {
  const double inv_h2 = 1 / (h * h);
  Springs& s = springs_;
  for (size_t i = 0; i < s.a.size(); ++i) {
    s.alpha[i] = s.compliance[i] * inv_h2;
    s.wa[i] = w[s.a[i]];
    s.wb[i] = w[s.b[i]];
    // A spring between two kinematic nodes moves nothing (inv_den 0).
    s.inv_den[i] = s.wa[i] + s.wb[i] > 0 ? 1 / (s.wa[i] + s.wb[i] + s.alpha[i]) : 0;
  }
  Hinges& g = hinges_;
  for (size_t i = 0; i < g.a.size(); ++i) {
    g.alpha[i] = g.compliance[i] * inv_h2;
    g.wa[i] = w[g.a[i]];
    g.wb2[i] = 2 * w[g.b[i]];
    g.wc[i] = w[g.c[i]];
    g.wsum[i] = w[g.a[i]] + 4 * w[g.b[i]] + w[g.c[i]];
  }
}

void XpbdSheet::BeginStep() {
  std::fill(springs_.lambda.begin(), springs_.lambda.end(), 0.0);
  std::fill(hinges_.lambda.begin(), hinges_.lambda.end(), 0.0);
}

void XpbdSheet::UpdateNormals(const std::vector<Eigen::Vector3d>& x) {
  // HingeNormal's formula (sheet_elasticity.cpp): m / sqrt((|m|^2 + eps2) / (1 + fade^2)).
  constexpr double kFade2 = 0.25;
  for (const NodeFrame& f : frames_) {
    const Eigen::Vector3d m = (x[f.xr] - x[f.xl]).cross(x[f.yu] - x[f.yd]);
    const Eigen::Vector3d n = m / std::sqrt((m.squaredNorm() + f.eps2) / (1 + kFade2));
    normal_[f.node] = n;
    normal2_[f.node] = n.squaredNorm();
  }
}

// The projections, one constraint (scalar) or two (SSE2) at a time. Both do the same IEEE
// operations in the same order (no fused multiply-add: the build does not enable FMA), so the
// two paths give the same bits.
namespace {

// Spring: d = xa - xb, len = |d|, dl = (rest - len - alpha lambda) / (wa + wb + alpha);
// xa += wa dl d / len, xb -= wb dl d / len. Skipped (dl = 0) when len < 1e-12.
inline void SpringOne(double* xa, double* xb, double rest, double alpha, double wa, double wb,
                      double inv_den, double* lambda) {
  const double dx = xa[0] - xb[0], dy = xa[1] - xb[1], dz = xa[2] - xb[2];
  const double len = std::sqrt(dx * dx + dy * dy + dz * dz);
  const double dl = len >= 1e-12 ? (rest - len - alpha * *lambda) * inv_den : 0.0;
  *lambda += dl;
  const double t = dl / std::max(len, 1e-12);
  const double ta = wa * t, tb = wb * t;
  xa[0] += ta * dx;
  xa[1] += ta * dy;
  xa[2] += ta * dz;
  xb[0] -= tb * dx;
  xb[1] -= tb * dy;
  xb[2] -= tb * dz;
}

// Hinge: c = n . (xa - 2 xb + xc) - rest, dl = (-c - alpha lambda) / ((wa + 4 wb + wc) |n|^2 +
// alpha); xa += wa dl n, xb -= 2 wb dl n, xc += wc dl n.
inline void HingeOne(double* xa, double* xb, double* xc, const double* n, double n2, double rest,
                     double alpha, double wa, double wb2, double wc, double wsum, double* lambda) {
  const double kx = xa[0] - 2 * xb[0] + xc[0], ky = xa[1] - 2 * xb[1] + xc[1],
               kz = xa[2] - 2 * xb[2] + xc[2];
  const double c = n[0] * kx + n[1] * ky + n[2] * kz - rest;
  const double dl = (-c - alpha * *lambda) / (wsum * n2 + alpha);
  *lambda += dl;
  const double dx = dl * n[0], dy = dl * n[1], dz = dl * n[2];
  xa[0] += wa * dx;
  xa[1] += wa * dy;
  xa[2] += wa * dz;
  xb[0] -= wb2 * dx;
  xb[1] -= wb2 * dy;
  xb[2] -= wb2 * dz;
  xc[0] += wc * dx;
  xc[1] += wc * dy;
  xc[2] += wc * dz;
}

#if defined(__SSE2__)
inline __m128d Gather(const double* p, const double* q) { return _mm_loadh_pd(_mm_load_sd(p), q); }
inline void Scatter(__m128d v, double* p, double* q) {
  _mm_storel_pd(p, v);
  _mm_storeh_pd(q, v);
}

inline void SpringTwo(double* a0, double* a1, double* b0, double* b1, const double* rest,
                      const double* alpha, const double* wa, const double* wb, const double* inv_den,
                      double* lambda) {
  __m128d ax = Gather(a0, a1), ay = Gather(a0 + 1, a1 + 1), az = Gather(a0 + 2, a1 + 2);
  __m128d bx = Gather(b0, b1), by = Gather(b0 + 1, b1 + 1), bz = Gather(b0 + 2, b1 + 2);
  const __m128d dx = _mm_sub_pd(ax, bx), dy = _mm_sub_pd(ay, by), dz = _mm_sub_pd(az, bz);
  const __m128d len = _mm_sqrt_pd(
      _mm_add_pd(_mm_add_pd(_mm_mul_pd(dx, dx), _mm_mul_pd(dy, dy)), _mm_mul_pd(dz, dz)));
  const __m128d tiny = _mm_set1_pd(1e-12);
  const __m128d lam = _mm_loadu_pd(lambda);
  __m128d dl = _mm_mul_pd(_mm_sub_pd(_mm_sub_pd(_mm_loadu_pd(rest), len), _mm_mul_pd(_mm_loadu_pd(alpha), lam)),
                          _mm_loadu_pd(inv_den));
  dl = _mm_and_pd(dl, _mm_cmpge_pd(len, tiny));
  _mm_storeu_pd(lambda, _mm_add_pd(lam, dl));
  const __m128d t = _mm_div_pd(dl, _mm_max_pd(len, tiny));
  const __m128d ta = _mm_mul_pd(_mm_loadu_pd(wa), t), tb = _mm_mul_pd(_mm_loadu_pd(wb), t);
  Scatter(_mm_add_pd(ax, _mm_mul_pd(ta, dx)), a0, a1);
  Scatter(_mm_add_pd(ay, _mm_mul_pd(ta, dy)), a0 + 1, a1 + 1);
  Scatter(_mm_add_pd(az, _mm_mul_pd(ta, dz)), a0 + 2, a1 + 2);
  Scatter(_mm_sub_pd(bx, _mm_mul_pd(tb, dx)), b0, b1);
  Scatter(_mm_sub_pd(by, _mm_mul_pd(tb, dy)), b0 + 1, b1 + 1);
  Scatter(_mm_sub_pd(bz, _mm_mul_pd(tb, dz)), b0 + 2, b1 + 2);
}

inline void HingeTwo(double* a0, double* a1, double* b0, double* b1, double* c0, double* c1,
                     const double* n0, const double* n1, __m128d n2, const double* rest,
                     const double* alpha, const double* wa, const double* wb2, const double* wc,
                     const double* wsum, double* lambda) {
  const __m128d two = _mm_set1_pd(2.0);
  __m128d ax = Gather(a0, a1), ay = Gather(a0 + 1, a1 + 1), az = Gather(a0 + 2, a1 + 2);
  __m128d bx = Gather(b0, b1), by = Gather(b0 + 1, b1 + 1), bz = Gather(b0 + 2, b1 + 2);
  __m128d cx = Gather(c0, c1), cy = Gather(c0 + 1, c1 + 1), cz = Gather(c0 + 2, c1 + 2);
  const __m128d nx = Gather(n0, n1), ny = Gather(n0 + 1, n1 + 1), nz = Gather(n0 + 2, n1 + 2);
  const __m128d kx = _mm_add_pd(_mm_sub_pd(ax, _mm_mul_pd(two, bx)), cx);
  const __m128d ky = _mm_add_pd(_mm_sub_pd(ay, _mm_mul_pd(two, by)), cy);
  const __m128d kz = _mm_add_pd(_mm_sub_pd(az, _mm_mul_pd(two, bz)), cz);
  const __m128d c = _mm_sub_pd(
      _mm_add_pd(_mm_add_pd(_mm_mul_pd(nx, kx), _mm_mul_pd(ny, ky)), _mm_mul_pd(nz, kz)), _mm_loadu_pd(rest));
  const __m128d al = _mm_loadu_pd(alpha), lam = _mm_loadu_pd(lambda);
  const __m128d dl = _mm_div_pd(_mm_sub_pd(_mm_sub_pd(_mm_setzero_pd(), c), _mm_mul_pd(al, lam)),
                                _mm_add_pd(_mm_mul_pd(_mm_loadu_pd(wsum), n2), al));
  _mm_storeu_pd(lambda, _mm_add_pd(lam, dl));
  const __m128d dx = _mm_mul_pd(dl, nx), dy = _mm_mul_pd(dl, ny), dz = _mm_mul_pd(dl, nz);
  const __m128d va = _mm_loadu_pd(wa), vb = _mm_loadu_pd(wb2), vc = _mm_loadu_pd(wc);
  Scatter(_mm_add_pd(ax, _mm_mul_pd(va, dx)), a0, a1);
  Scatter(_mm_add_pd(ay, _mm_mul_pd(va, dy)), a0 + 1, a1 + 1);
  Scatter(_mm_add_pd(az, _mm_mul_pd(va, dz)), a0 + 2, a1 + 2);
  Scatter(_mm_sub_pd(bx, _mm_mul_pd(vb, dx)), b0, b1);
  Scatter(_mm_sub_pd(by, _mm_mul_pd(vb, dy)), b0 + 1, b1 + 1);
  Scatter(_mm_sub_pd(bz, _mm_mul_pd(vb, dz)), b0 + 2, b1 + 2);
  Scatter(_mm_add_pd(cx, _mm_mul_pd(vc, dx)), c0, c1);
  Scatter(_mm_add_pd(cy, _mm_mul_pd(vc, dy)), c0 + 1, c1 + 1);
  Scatter(_mm_add_pd(cz, _mm_mul_pd(vc, dz)), c0 + 2, c1 + 2);
}
#endif

}  // namespace

void XpbdSheet::SpringSweep(std::vector<Eigen::Vector3d>& x, bool reverse) {
  Springs& s = springs_;
  double* p = x.data()->data();
  const int colours = int(s.colour_begin.size()) - 1;
  for (int k = 0; k < colours; ++k) {
    // Within a colour the order does not matter; reversing the sweep reverses the colours.
    const int c = reverse ? colours - 1 - k : k;
    int i = s.colour_begin[c];
    const int end = s.colour_begin[c + 1];
#if defined(__SSE2__)
    for (; i + 1 < end; i += 2) {
      SpringTwo(p + 3 * s.a[i], p + 3 * s.a[i + 1], p + 3 * s.b[i], p + 3 * s.b[i + 1], &s.rest[i],
                &s.alpha[i], &s.wa[i], &s.wb[i], &s.inv_den[i], &s.lambda[i]);
    }
#endif
    for (; i < end; ++i) {
      SpringOne(p + 3 * s.a[i], p + 3 * s.b[i], s.rest[i], s.alpha[i], s.wa[i], s.wb[i], s.inv_den[i],
                &s.lambda[i]);
    }
  }
}

void XpbdSheet::HingeSweep(std::vector<Eigen::Vector3d>& x, bool reverse) {
  Hinges& g = hinges_;
  double* p = x.data()->data();
  const double* n = normal_.data()->data();
  const int colours = int(g.colour_begin.size()) - 1;
  for (int k = 0; k < colours; ++k) {
    const int c = reverse ? colours - 1 - k : k;
    int i = g.colour_begin[c];
    const int end = g.colour_begin[c + 1];
#if defined(__SSE2__)
    for (; i + 1 < end; i += 2) {
      const int b0 = g.b[i], b1 = g.b[i + 1];
      HingeTwo(p + 3 * g.a[i], p + 3 * g.a[i + 1], p + 3 * b0, p + 3 * b1, p + 3 * g.c[i],
               p + 3 * g.c[i + 1], n + 3 * b0, n + 3 * b1, _mm_set_pd(normal2_[b1], normal2_[b0]),
               &g.rest[i], &g.alpha[i], &g.wa[i], &g.wb2[i], &g.wc[i], &g.wsum[i], &g.lambda[i]);
    }
#endif
    for (; i < end; ++i) {
      const int b = g.b[i];
      HingeOne(p + 3 * g.a[i], p + 3 * b, p + 3 * g.c[i], n + 3 * b, normal2_[b], g.rest[i], g.alpha[i],
               g.wa[i], g.wb2[i], g.wc[i], g.wsum[i], &g.lambda[i]);
    }
  }
}

void XpbdSheet::Sweep(std::vector<Eigen::Vector3d>* x, bool reverse) {
  SpringSweep(*x, reverse);
  if (bending_) HingeSweep(*x, reverse);
}

}  // namespace rb
