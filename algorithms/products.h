#pragma once
// The matrix products of the networks' training batches, bit for bit as Eigen computes them,
// with an AVX2 kernel where the CPU has it (docs/PERFORMANCE.md "GAIL's update").
//
// Eigen's GEMM (3.4, gebp) sums each C(i, j) over k in order, in panels of kc (its blocking,
// from the cache sizes): per panel an accumulator starts at 0 and adds fl(a * b) step by step,
// then C += accumulator; an assignment first zeroes C. The AVX2 kernel does the same operations
// in the same order (mul then add, never FMA), four columns of eight rows at a time, so the bits
// are Eigen's; tests/algorithms/networks_test.cpp compares every network pass both ways.
#include <Eigen/Core>

namespace rb::products {

// Whether Multiply applies to an (m x k) by (k x n) product: the CPU has AVX2, `allowed`, and the
// shape is one Eigen runs through its GEMM (not coefficient by coefficient, not as a
// matrix-vector product) and deep enough to gain. Otherwise the caller keeps Eigen's product.
bool Fast(Eigen::Index m, Eigen::Index n, Eigen::Index k, bool allowed);

// C = A B (accumulate: C += A B), A (m x k) column-major with leading dimension lda, B (k x n)
// by strides, B(p, j) = b[p * b_p + j * b_j], C column-major with leading dimension ldc.
void Multiply(const double* a, Eigen::Index lda, Eigen::Index m, const double* b, Eigen::Index b_p,
              Eigen::Index b_j, Eigen::Index k, Eigen::Index n, double* c, Eigen::Index ldc,
              bool accumulate);

}  // namespace rb::products
