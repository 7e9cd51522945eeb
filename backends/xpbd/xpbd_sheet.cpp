#include "xpbd/xpbd_sheet.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define RB_XPBD_WIDE 1  // the AVX2 and AVX-512 kernels (GCC/Clang target attributes)
#endif

#include "retractbench/common/error.h"

namespace rb {

static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double), "the sweeps index positions as a flat array");

namespace {

constexpr double kNormalFade2 = 0.25;  // UpdateNormals: fade^2 of HingeNormal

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
                     int nodes, double rigidity, XpbdKernels kernels)
    : normal_(nodes, Eigen::Vector3d::Zero()), normal2_(nodes, 0.0) {
  if (!XpbdKernelsSupported(kernels)) {
    throw Error("XpbdSheet: kernels '" + XpbdKernelsName(kernels) + "' are not supported on this CPU or build");
  }
  kernels_ = kernels;
  if (kernels_ == XpbdKernels::kAuto) {
    // AVX2 before AVX-512: on the project's machine (AMD EPYC, AVX-512F) the AVX-512 gathers and
    // scatters made a grasped step 1.7-2.3x slower than AVX2's lane-by-lane loads
    // (docs/PERFORMANCE.md, rb_bench_backend --xpbd-kernels).
    for (XpbdKernels k : {XpbdKernels::kAvx2, XpbdKernels::kSse2, XpbdKernels::kScalar}) {
      if (XpbdKernelsSupported(k)) {
        kernels_ = k;
        break;
      }
    }
  }
  std::vector<SheetSpring> live;
  for (const SheetSpring& s : springs) {
    if (s.k > 0) live.push_back(s);
  }
  std::vector<std::array<int, 2>> spring_nodes;
  for (const SheetSpring& s : live) spring_nodes.push_back({s.a, s.b});
  for (size_t i : ColourOrder(spring_nodes, nodes, &springs_.colour_begin)) {
    springs_.a.push_back(live[i].a);
    springs_.b.push_back(live[i].b);
    springs_.a3.push_back(3 * live[i].a);
    springs_.b3.push_back(3 * live[i].b);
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
      hinges_.a3.push_back(3 * hinges[i].a);
      hinges_.b3.push_back(3 * hinges[i].b);
      hinges_.c3.push_back(3 * hinges[i].c);
      hinges_.rest.push_back(hinges[i].rest);
      hinges_.compliance.push_back(1 / (rigidity * hinges[i].weight));
    }
    for (const NodeFrame& f : frames_) {
      frame_soa_.node.push_back(f.node);
      frame_soa_.node3.push_back(3 * f.node);
      frame_soa_.xl3.push_back(3 * f.xl);
      frame_soa_.xr3.push_back(3 * f.xr);
      frame_soa_.yd3.push_back(3 * f.yd);
      frame_soa_.yu3.push_back(3 * f.yu);
      frame_soa_.eps2.push_back(f.eps2);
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

// The projections, one constraint (scalar) or two (SSE2) at a time. Both do the same IEEE
// operations in the same order (no fused multiply-add: this file is compiled with
// -ffp-contract=off, backends/CMakeLists.txt), so the two paths give the same bits.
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

#if defined(RB_XPBD_WIDE)
// The wide kernels: the SSE2 kernels' operations lane for lane (0 - c for -c, an and-mask for
// the len >= 1e-12 test), compiled for AVX2 or AVX-512F. AVX-512F lets GCC use FMA, and its
// default -ffp-contract=fast would turn a * b + c into fused multiply-adds and change the bits:
// hence -ffp-contract=off for this file (check: objdump -d shows no vfmadd).
#define RB_AVX2 __attribute__((target("avx2")))
#define RB_AVX512 __attribute__((target("avx512f")))

// Four doubles from four addresses and back (AVX2 has gathers but no scatters; lane by lane the
// loads and stores forward from the previous colour's stores).
RB_AVX2 inline __m256d Gather4(const double* p, const int* o, int d) {
  const __m128d lo = _mm_loadh_pd(_mm_load_sd(p + o[0] + d), p + o[1] + d);
  const __m128d hi = _mm_loadh_pd(_mm_load_sd(p + o[2] + d), p + o[3] + d);
  return _mm256_insertf128_pd(_mm256_castpd128_pd256(lo), hi, 1);
}
RB_AVX2 inline void Scatter4(__m256d v, double* p, const int* o, int d) {
  const __m128d lo = _mm256_castpd256_pd128(v), hi = _mm256_extractf128_pd(v, 1);
  _mm_storel_pd(p + o[0] + d, lo);
  _mm_storeh_pd(p + o[1] + d, lo);
  _mm_storel_pd(p + o[2] + d, hi);
  _mm_storeh_pd(p + o[3] + d, hi);
}

// Four nodes' x, y and z (each vector lane k: node o[k] / 3): (x, y) of each node in one 16-byte
// load and z alone, fewer loads and stores than three lane-by-lane gathers.
RB_AVX2 inline void GatherXyz4(const double* p, const int* o, __m256d* x, __m256d* y, __m256d* z) {
  const __m256d xy02 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(p + o[0])), _mm_loadu_pd(p + o[2]), 1);
  const __m256d xy13 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(p + o[1])), _mm_loadu_pd(p + o[3]), 1);
  *x = _mm256_unpacklo_pd(xy02, xy13);
  *y = _mm256_unpackhi_pd(xy02, xy13);
  *z = Gather4(p, o, 2);
}
RB_AVX2 inline void ScatterXyz4(__m256d x, __m256d y, __m256d z, double* p, const int* o) {
  const __m256d xy02 = _mm256_unpacklo_pd(x, y), xy13 = _mm256_unpackhi_pd(x, y);
  _mm_storeu_pd(p + o[0], _mm256_castpd256_pd128(xy02));
  _mm_storeu_pd(p + o[1], _mm256_castpd256_pd128(xy13));
  _mm_storeu_pd(p + o[2], _mm256_extractf128_pd(xy02, 1));
  _mm_storeu_pd(p + o[3], _mm256_extractf128_pd(xy13, 1));
  Scatter4(z, p, o, 2);
}

// Springs [i, end) of one colour, four at a time; returns where it stopped (end minus < 4).
RB_AVX2 int SpringsAvx2(double* p, const int* a3, const int* b3, const double* rest, const double* alpha,
                        const double* wa, const double* wb, const double* inv_den, double* lambda, int i,
                        int end) {
  const __m256d tiny = _mm256_set1_pd(1e-12);
  for (; i + 3 < end; i += 4) {
    const int* oa = a3 + i;
    const int* ob = b3 + i;
    __m256d ax, ay, az, bx, by, bz;
    GatherXyz4(p, oa, &ax, &ay, &az);
    GatherXyz4(p, ob, &bx, &by, &bz);
    const __m256d dx = _mm256_sub_pd(ax, bx), dy = _mm256_sub_pd(ay, by), dz = _mm256_sub_pd(az, bz);
    const __m256d len = _mm256_sqrt_pd(
        _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)), _mm256_mul_pd(dz, dz)));
    const __m256d lam = _mm256_loadu_pd(lambda + i);
    __m256d dl = _mm256_mul_pd(
        _mm256_sub_pd(_mm256_sub_pd(_mm256_loadu_pd(rest + i), len), _mm256_mul_pd(_mm256_loadu_pd(alpha + i), lam)),
        _mm256_loadu_pd(inv_den + i));
    dl = _mm256_and_pd(dl, _mm256_cmp_pd(len, tiny, _CMP_GE_OS));
    _mm256_storeu_pd(lambda + i, _mm256_add_pd(lam, dl));
    const __m256d t = _mm256_div_pd(dl, _mm256_max_pd(len, tiny));
    const __m256d ta = _mm256_mul_pd(_mm256_loadu_pd(wa + i), t), tb = _mm256_mul_pd(_mm256_loadu_pd(wb + i), t);
    ScatterXyz4(_mm256_add_pd(ax, _mm256_mul_pd(ta, dx)), _mm256_add_pd(ay, _mm256_mul_pd(ta, dy)),
                _mm256_add_pd(az, _mm256_mul_pd(ta, dz)), p, oa);
    ScatterXyz4(_mm256_sub_pd(bx, _mm256_mul_pd(tb, dx)), _mm256_sub_pd(by, _mm256_mul_pd(tb, dy)),
                _mm256_sub_pd(bz, _mm256_mul_pd(tb, dz)), p, ob);
  }
  return i;
}

RB_AVX2 int HingesAvx2(double* p, const double* n, const double* n2, const int* a3, const int* b3,
                       const int* c3, const int* b, const double* rest, const double* alpha, const double* wa,
                       const double* wb2, const double* wc, const double* wsum, double* lambda, int i, int end) {
  const __m256d two = _mm256_set1_pd(2.0);
  for (; i + 3 < end; i += 4) {
    const int* oa = a3 + i;
    const int* ob = b3 + i;
    const int* oc = c3 + i;
    __m256d ax, ay, az, bx, by, bz, cx, cy, cz, nx, ny, nz;
    GatherXyz4(p, oa, &ax, &ay, &az);
    GatherXyz4(p, ob, &bx, &by, &bz);
    GatherXyz4(p, oc, &cx, &cy, &cz);
    GatherXyz4(n, ob, &nx, &ny, &nz);
    const __m256d nn = _mm256_set_pd(n2[b[i + 3]], n2[b[i + 2]], n2[b[i + 1]], n2[b[i]]);
    const __m256d kx = _mm256_add_pd(_mm256_sub_pd(ax, _mm256_mul_pd(two, bx)), cx);
    const __m256d ky = _mm256_add_pd(_mm256_sub_pd(ay, _mm256_mul_pd(two, by)), cy);
    const __m256d kz = _mm256_add_pd(_mm256_sub_pd(az, _mm256_mul_pd(two, bz)), cz);
    const __m256d c = _mm256_sub_pd(
        _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(nx, kx), _mm256_mul_pd(ny, ky)), _mm256_mul_pd(nz, kz)),
        _mm256_loadu_pd(rest + i));
    const __m256d al = _mm256_loadu_pd(alpha + i), lam = _mm256_loadu_pd(lambda + i);
    const __m256d dl = _mm256_div_pd(_mm256_sub_pd(_mm256_sub_pd(_mm256_setzero_pd(), c), _mm256_mul_pd(al, lam)),
                                     _mm256_add_pd(_mm256_mul_pd(_mm256_loadu_pd(wsum + i), nn), al));
    _mm256_storeu_pd(lambda + i, _mm256_add_pd(lam, dl));
    const __m256d dx = _mm256_mul_pd(dl, nx), dy = _mm256_mul_pd(dl, ny), dz = _mm256_mul_pd(dl, nz);
    const __m256d va = _mm256_loadu_pd(wa + i), vb = _mm256_loadu_pd(wb2 + i), vc = _mm256_loadu_pd(wc + i);
    ScatterXyz4(_mm256_add_pd(ax, _mm256_mul_pd(va, dx)), _mm256_add_pd(ay, _mm256_mul_pd(va, dy)),
                _mm256_add_pd(az, _mm256_mul_pd(va, dz)), p, oa);
    ScatterXyz4(_mm256_sub_pd(bx, _mm256_mul_pd(vb, dx)), _mm256_sub_pd(by, _mm256_mul_pd(vb, dy)),
                _mm256_sub_pd(bz, _mm256_mul_pd(vb, dz)), p, ob);
    ScatterXyz4(_mm256_add_pd(cx, _mm256_mul_pd(vc, dx)), _mm256_add_pd(cy, _mm256_mul_pd(vc, dy)),
                _mm256_add_pd(cz, _mm256_mul_pd(vc, dz)), p, oc);
  }
  return i;
}

// Eight at a time with AVX-512F gathers and scatters (offsets in doubles). GCC 12's own
// intrinsics (gather, sqrt, max) start from _mm512_undefined_pd and warn about it.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
RB_AVX512 inline __m512d Gather8(const double* p, __m256i o) { return _mm512_i32gather_pd(o, p, 8); }
RB_AVX512 inline void Scatter8(__m512d v, double* p, __m256i o) { _mm512_i32scatter_pd(p, o, v, 8); }

RB_AVX512 int SpringsAvx512(double* p, const int* a3, const int* b3, const double* rest, const double* alpha,
                            const double* wa, const double* wb, const double* inv_den, double* lambda, int i,
                            int end) {
  const __m512d tiny = _mm512_set1_pd(1e-12);
  for (; i + 7 < end; i += 8) {
    const __m256i oa = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(a3 + i));
    const __m256i ob = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(b3 + i));
    const __m512d ax = Gather8(p, oa), ay = Gather8(p + 1, oa), az = Gather8(p + 2, oa);
    const __m512d bx = Gather8(p, ob), by = Gather8(p + 1, ob), bz = Gather8(p + 2, ob);
    const __m512d dx = _mm512_sub_pd(ax, bx), dy = _mm512_sub_pd(ay, by), dz = _mm512_sub_pd(az, bz);
    const __m512d len = _mm512_sqrt_pd(
        _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(dz, dz)));
    const __m512d lam = _mm512_loadu_pd(lambda + i);
    __m512d dl = _mm512_mul_pd(
        _mm512_sub_pd(_mm512_sub_pd(_mm512_loadu_pd(rest + i), len), _mm512_mul_pd(_mm512_loadu_pd(alpha + i), lam)),
        _mm512_loadu_pd(inv_den + i));
    dl = _mm512_maskz_mov_pd(_mm512_cmp_pd_mask(len, tiny, _CMP_GE_OS), dl);
    _mm512_storeu_pd(lambda + i, _mm512_add_pd(lam, dl));
    const __m512d t = _mm512_div_pd(dl, _mm512_max_pd(len, tiny));
    const __m512d ta = _mm512_mul_pd(_mm512_loadu_pd(wa + i), t), tb = _mm512_mul_pd(_mm512_loadu_pd(wb + i), t);
    Scatter8(_mm512_add_pd(ax, _mm512_mul_pd(ta, dx)), p, oa);
    Scatter8(_mm512_add_pd(ay, _mm512_mul_pd(ta, dy)), p + 1, oa);
    Scatter8(_mm512_add_pd(az, _mm512_mul_pd(ta, dz)), p + 2, oa);
    Scatter8(_mm512_sub_pd(bx, _mm512_mul_pd(tb, dx)), p, ob);
    Scatter8(_mm512_sub_pd(by, _mm512_mul_pd(tb, dy)), p + 1, ob);
    Scatter8(_mm512_sub_pd(bz, _mm512_mul_pd(tb, dz)), p + 2, ob);
  }
  return i;
}

RB_AVX512 int HingesAvx512(double* p, const double* n, const double* n2, const int* a3, const int* b3,
                           const int* c3, const int* b, const double* rest, const double* alpha, const double* wa,
                           const double* wb2, const double* wc, const double* wsum, double* lambda, int i,
                           int end) {
  const __m512d two = _mm512_set1_pd(2.0);
  for (; i + 7 < end; i += 8) {
    const __m256i oa = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(a3 + i));
    const __m256i ob = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(b3 + i));
    const __m256i oc = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(c3 + i));
    const __m256i ib = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(b + i));
    const __m512d ax = Gather8(p, oa), ay = Gather8(p + 1, oa), az = Gather8(p + 2, oa);
    const __m512d bx = Gather8(p, ob), by = Gather8(p + 1, ob), bz = Gather8(p + 2, ob);
    const __m512d cx = Gather8(p, oc), cy = Gather8(p + 1, oc), cz = Gather8(p + 2, oc);
    const __m512d nx = Gather8(n, ob), ny = Gather8(n + 1, ob), nz = Gather8(n + 2, ob);
    const __m512d nn = Gather8(n2, ib);
    const __m512d kx = _mm512_add_pd(_mm512_sub_pd(ax, _mm512_mul_pd(two, bx)), cx);
    const __m512d ky = _mm512_add_pd(_mm512_sub_pd(ay, _mm512_mul_pd(two, by)), cy);
    const __m512d kz = _mm512_add_pd(_mm512_sub_pd(az, _mm512_mul_pd(two, bz)), cz);
    const __m512d c = _mm512_sub_pd(
        _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(nx, kx), _mm512_mul_pd(ny, ky)), _mm512_mul_pd(nz, kz)),
        _mm512_loadu_pd(rest + i));
    const __m512d al = _mm512_loadu_pd(alpha + i), lam = _mm512_loadu_pd(lambda + i);
    const __m512d dl = _mm512_div_pd(_mm512_sub_pd(_mm512_sub_pd(_mm512_setzero_pd(), c), _mm512_mul_pd(al, lam)),
                                     _mm512_add_pd(_mm512_mul_pd(_mm512_loadu_pd(wsum + i), nn), al));
    _mm512_storeu_pd(lambda + i, _mm512_add_pd(lam, dl));
    const __m512d dx = _mm512_mul_pd(dl, nx), dy = _mm512_mul_pd(dl, ny), dz = _mm512_mul_pd(dl, nz);
    const __m512d va = _mm512_loadu_pd(wa + i), vb = _mm512_loadu_pd(wb2 + i), vc = _mm512_loadu_pd(wc + i);
    Scatter8(_mm512_add_pd(ax, _mm512_mul_pd(va, dx)), p, oa);
    Scatter8(_mm512_add_pd(ay, _mm512_mul_pd(va, dy)), p + 1, oa);
    Scatter8(_mm512_add_pd(az, _mm512_mul_pd(va, dz)), p + 2, oa);
    Scatter8(_mm512_sub_pd(bx, _mm512_mul_pd(vb, dx)), p, ob);
    Scatter8(_mm512_sub_pd(by, _mm512_mul_pd(vb, dy)), p + 1, ob);
    Scatter8(_mm512_sub_pd(bz, _mm512_mul_pd(vb, dz)), p + 2, ob);
    Scatter8(_mm512_add_pd(cx, _mm512_mul_pd(vc, dx)), p, oc);
    Scatter8(_mm512_add_pd(cy, _mm512_mul_pd(vc, dy)), p + 1, oc);
    Scatter8(_mm512_add_pd(cz, _mm512_mul_pd(vc, dz)), p + 2, oc);
  }
  return i;
}

// Node normals (UpdateNormals) four at a time: Eigen's cross product and squared norm (left to
// right), one division per component.
RB_AVX2 int NormalsAvx2(const double* p, const int* node, const int* node3, const int* xl3, const int* xr3,
                        const int* yd3, const int* yu3, const double* eps2, double* n, double* n2, int i,
                        int end) {
  const __m256d scale = _mm256_set1_pd(1 + kNormalFade2);
  for (; i + 3 < end; i += 4) {
    __m256d rx, ry, rz, lx, ly, lz, dx, dy, dz, tx, ty, tz;  // x[xr], x[xl], x[yd], x[yu]
    GatherXyz4(p, xr3 + i, &rx, &ry, &rz);
    GatherXyz4(p, xl3 + i, &lx, &ly, &lz);
    GatherXyz4(p, yd3 + i, &dx, &dy, &dz);
    GatherXyz4(p, yu3 + i, &tx, &ty, &tz);
    const __m256d ux = _mm256_sub_pd(rx, lx), uy = _mm256_sub_pd(ry, ly), uz = _mm256_sub_pd(rz, lz);
    const __m256d vx = _mm256_sub_pd(tx, dx), vy = _mm256_sub_pd(ty, dy), vz = _mm256_sub_pd(tz, dz);
    const __m256d mx = _mm256_sub_pd(_mm256_mul_pd(uy, vz), _mm256_mul_pd(uz, vy));
    const __m256d my = _mm256_sub_pd(_mm256_mul_pd(uz, vx), _mm256_mul_pd(ux, vz));
    const __m256d mz = _mm256_sub_pd(_mm256_mul_pd(ux, vy), _mm256_mul_pd(uy, vx));
    const __m256d m2 =
        _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(mx, mx), _mm256_mul_pd(my, my)), _mm256_mul_pd(mz, mz));
    const __m256d s = _mm256_sqrt_pd(_mm256_div_pd(_mm256_add_pd(m2, _mm256_loadu_pd(eps2 + i)), scale));
    const __m256d nx = _mm256_div_pd(mx, s), ny = _mm256_div_pd(my, s), nz = _mm256_div_pd(mz, s);
    ScatterXyz4(nx, ny, nz, n, node3 + i);
    const __m256d nn =
        _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(nx, nx), _mm256_mul_pd(ny, ny)), _mm256_mul_pd(nz, nz));
    Scatter4(nn, n2, node + i, 0);
  }
  return i;
}

RB_AVX512 int NormalsAvx512(const double* p, const int* node, const int* node3, const int* xl3, const int* xr3,
                            const int* yd3, const int* yu3, const double* eps2, double* n, double* n2, int i,
                            int end) {
  const __m512d scale = _mm512_set1_pd(1 + kNormalFade2);
  for (; i + 7 < end; i += 8) {
    const __m256i ol = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(xl3 + i));
    const __m256i orr = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(xr3 + i));
    const __m256i od = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(yd3 + i));
    const __m256i ou = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(yu3 + i));
    const __m512d ux = _mm512_sub_pd(Gather8(p, orr), Gather8(p, ol));
    const __m512d uy = _mm512_sub_pd(Gather8(p + 1, orr), Gather8(p + 1, ol));
    const __m512d uz = _mm512_sub_pd(Gather8(p + 2, orr), Gather8(p + 2, ol));
    const __m512d vx = _mm512_sub_pd(Gather8(p, ou), Gather8(p, od));
    const __m512d vy = _mm512_sub_pd(Gather8(p + 1, ou), Gather8(p + 1, od));
    const __m512d vz = _mm512_sub_pd(Gather8(p + 2, ou), Gather8(p + 2, od));
    const __m512d mx = _mm512_sub_pd(_mm512_mul_pd(uy, vz), _mm512_mul_pd(uz, vy));
    const __m512d my = _mm512_sub_pd(_mm512_mul_pd(uz, vx), _mm512_mul_pd(ux, vz));
    const __m512d mz = _mm512_sub_pd(_mm512_mul_pd(ux, vy), _mm512_mul_pd(uy, vx));
    const __m512d m2 =
        _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(mx, mx), _mm512_mul_pd(my, my)), _mm512_mul_pd(mz, mz));
    const __m512d s = _mm512_sqrt_pd(_mm512_div_pd(_mm512_add_pd(m2, _mm512_loadu_pd(eps2 + i)), scale));
    const __m512d nx = _mm512_div_pd(mx, s), ny = _mm512_div_pd(my, s), nz = _mm512_div_pd(mz, s);
    const __m256i on = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(node3 + i));
    Scatter8(nx, n, on);
    Scatter8(ny, n + 1, on);
    Scatter8(nz, n + 2, on);
    const __m512d nn =
        _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(nx, nx), _mm512_mul_pd(ny, ny)), _mm512_mul_pd(nz, nz));
    Scatter8(nn, n2, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(node + i)));
  }
  return i;
}
#pragma GCC diagnostic pop
#endif  // RB_XPBD_WIDE

}  // namespace

bool XpbdKernelsSupported(XpbdKernels k) {
  switch (k) {
    case XpbdKernels::kAuto:
    case XpbdKernels::kScalar:
      return true;
    case XpbdKernels::kSse2:
#if defined(__SSE2__)
      return true;
#else
      return false;
#endif
    case XpbdKernels::kAvx2:
#if defined(RB_XPBD_WIDE)
      return __builtin_cpu_supports("avx2");
#else
      return false;
#endif
    case XpbdKernels::kAvx512:
#if defined(RB_XPBD_WIDE)
      // Its colours' last few constraints go through the AVX2 kernels.
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx2");
#else
      return false;
#endif
  }
  return false;
}

std::string XpbdKernelsName(XpbdKernels k) {
  switch (k) {
    case XpbdKernels::kAuto: return "auto";
    case XpbdKernels::kScalar: return "scalar";
    case XpbdKernels::kSse2: return "sse2";
    case XpbdKernels::kAvx2: return "avx2";
    case XpbdKernels::kAvx512: return "avx512";
  }
  return "?";
}

XpbdKernels ParseXpbdKernels(const std::string& name) {
  for (XpbdKernels k : {XpbdKernels::kAuto, XpbdKernels::kScalar, XpbdKernels::kSse2, XpbdKernels::kAvx2,
                        XpbdKernels::kAvx512}) {
    if (name == XpbdKernelsName(k)) return k;
  }
  throw Error("unknown XPBD kernels '" + name + "' (expected auto, scalar, sse2, avx2 or avx512)");
}

void XpbdSheet::UpdateNormals(const std::vector<Eigen::Vector3d>& x) {
  // HingeNormal's formula (sheet_elasticity.cpp): m / sqrt((|m|^2 + eps2) / (1 + fade^2)).
  const int count = int(frames_.size());
  int i = 0;
#if defined(RB_XPBD_WIDE)
  const Frames& f = frame_soa_;
  const double* p = x.data()->data();
  double* n = normal_.data()->data();
  if (kernels_ == XpbdKernels::kAvx512) {
    i = NormalsAvx512(p, f.node.data(), f.node3.data(), f.xl3.data(), f.xr3.data(), f.yd3.data(), f.yu3.data(),
                      f.eps2.data(), n, normal2_.data(), i, count);
  }
  if (kernels_ == XpbdKernels::kAvx512 || kernels_ == XpbdKernels::kAvx2) {
    i = NormalsAvx2(p, f.node.data(), f.node3.data(), f.xl3.data(), f.xr3.data(), f.yd3.data(), f.yu3.data(),
                    f.eps2.data(), n, normal2_.data(), i, count);
  }
#endif
  for (; i < count; ++i) {
    const NodeFrame& f = frames_[i];
    const Eigen::Vector3d m = (x[f.xr] - x[f.xl]).cross(x[f.yu] - x[f.yd]);
    const Eigen::Vector3d n = m / std::sqrt((m.squaredNorm() + f.eps2) / (1 + kNormalFade2));
    normal_[f.node] = n;
    normal2_[f.node] = n.squaredNorm();
  }
}

void XpbdSheet::SpringSweep(std::vector<Eigen::Vector3d>& x, bool reverse) {
  Springs& s = springs_;
  double* p = x.data()->data();
  const int colours = int(s.colour_begin.size()) - 1;
  for (int k = 0; k < colours; ++k) {
    // Within a colour the order does not matter; reversing the sweep reverses the colours.
    const int c = reverse ? colours - 1 - k : k;
    int i = s.colour_begin[c];
    const int end = s.colour_begin[c + 1];
#if defined(RB_XPBD_WIDE)
    if (kernels_ == XpbdKernels::kAvx512) {
      i = SpringsAvx512(p, s.a3.data(), s.b3.data(), s.rest.data(), s.alpha.data(), s.wa.data(), s.wb.data(),
                        s.inv_den.data(), s.lambda.data(), i, end);
    }
    if (kernels_ == XpbdKernels::kAvx512 || kernels_ == XpbdKernels::kAvx2) {
      i = SpringsAvx2(p, s.a3.data(), s.b3.data(), s.rest.data(), s.alpha.data(), s.wa.data(), s.wb.data(),
                      s.inv_den.data(), s.lambda.data(), i, end);
    }
#endif
#if defined(__SSE2__)
    for (; kernels_ != XpbdKernels::kScalar && i + 1 < end; i += 2) {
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
#if defined(RB_XPBD_WIDE)
    if (kernels_ == XpbdKernels::kAvx512) {
      i = HingesAvx512(p, n, normal2_.data(), g.a3.data(), g.b3.data(), g.c3.data(), g.b.data(), g.rest.data(),
                       g.alpha.data(), g.wa.data(), g.wb2.data(), g.wc.data(), g.wsum.data(), g.lambda.data(), i, end);
    }
    if (kernels_ == XpbdKernels::kAvx512 || kernels_ == XpbdKernels::kAvx2) {
      i = HingesAvx2(p, n, normal2_.data(), g.a3.data(), g.b3.data(), g.c3.data(), g.b.data(), g.rest.data(),
                     g.alpha.data(), g.wa.data(), g.wb2.data(), g.wc.data(), g.wsum.data(), g.lambda.data(), i, end);
    }
#endif
#if defined(__SSE2__)
    for (; kernels_ != XpbdKernels::kScalar && i + 1 < end; i += 2) {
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
