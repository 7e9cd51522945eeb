#include "products.h"

#include <algorithm>
#include <cstring>
#include <immintrin.h>

namespace rb::products {
namespace {

using Eigen::Index;

// C(m x n) += A(m x k) B(k x n) over k in [p0, p1) with one accumulator per element from 0:
// Eigen's gebp order (see products.h). A column-major with leading dimension lda.
__attribute__((target("avx2"))) void Panel(const double* a, Index lda, const double* b, Index b_p,
                                           Index b_j, double* c, Index ldc, Index m, Index n,
                                           Index p0, Index p1) {
  Index j = 0;
  for (; j + 4 <= n; j += 4) {
    Index i = 0;
    for (; i + 8 <= m; i += 8) {
      __m256d acc[2][4];
      for (auto& row : acc)
        for (__m256d& v : row) v = _mm256_setzero_pd();
      for (Index p = p0; p < p1; ++p) {
        const __m256d a0 = _mm256_loadu_pd(a + i + p * lda), a1 = _mm256_loadu_pd(a + i + 4 + p * lda);
        for (int q = 0; q < 4; ++q) {
          const __m256d bb = _mm256_set1_pd(b[p * b_p + (j + q) * b_j]);
          acc[0][q] = _mm256_add_pd(acc[0][q], _mm256_mul_pd(a0, bb));
          acc[1][q] = _mm256_add_pd(acc[1][q], _mm256_mul_pd(a1, bb));
        }
      }
      for (int q = 0; q < 4; ++q) {
        double* col = c + i + (j + q) * ldc;
        _mm256_storeu_pd(col, _mm256_add_pd(_mm256_loadu_pd(col), acc[0][q]));
        _mm256_storeu_pd(col + 4, _mm256_add_pd(_mm256_loadu_pd(col + 4), acc[1][q]));
      }
    }
    for (; i < m; ++i)
      for (int q = 0; q < 4; ++q) {
        double s = 0;
        for (Index p = p0; p < p1; ++p) s = s + a[i + p * lda] * b[p * b_p + (j + q) * b_j];
        c[i + (j + q) * ldc] = c[i + (j + q) * ldc] + s;
      }
  }
  for (; j < n; ++j)
    for (Index i = 0; i < m; ++i) {
      double s = 0;
      for (Index p = p0; p < p1; ++p) s = s + a[i + p * lda] * b[p * b_p + j * b_j];
      c[i + j * ldc] = c[i + j * ldc] + s;
    }
}

}  // namespace

bool Fast(Index m, Index n, Index k, bool allowed) {
  // Eigen does products with rows + cols + depth < 20 coefficient by coefficient and one-row or
  // one-column results as matrix-vector products, in other orders; shallow ones its GEMM does
  // as fast.
  return allowed && m >= 8 && n >= 16 && k >= 32 && __builtin_cpu_supports("avx2");
}

void Multiply(const double* a, Index lda, Index m, const double* b, Index b_p, Index b_j, Index k,
              Index n, double* c, Index ldc, bool accumulate) {
  if (!accumulate)  // Eigen zeroes the result, then adds: 0 + x, so -0 becomes +0 as there
    for (Index j = 0; j < n; ++j) std::memset(c + j * ldc, 0, sizeof(double) * m);
  // Eigen's depth blocking for this product (GemmProduct's gemm_blocking_space, one thread).
  Index kc = k, mc = m, nc = n;
  Eigen::internal::computeProductBlockingSizes<double, double, 1, Index>(kc, mc, nc, 1);
  for (Index p0 = 0; p0 < k; p0 += kc) Panel(a, lda, b, b_p, b_j, c, ldc, m, n, p0, std::min(k, p0 + kc));
}

}  // namespace rb::products
