#include "xpbd/substep_loops.h"

namespace rb {
namespace {

// The loops once, inlined into one function per instruction set (GCC vectorises each for its
// target; the file is compiled without FMA contraction: backends/CMakeLists.txt).
// The arrays do not overlap (restrict: without it GCC would not vectorise the loops).
__attribute__((always_inline)) inline void PredictLoop(int n3, const double* __restrict dynamic,
                                                       const double* __restrict gh, double h,
                                                       const double* __restrict q, const double* __restrict goal,
                                                       double f, double* __restrict start, double* __restrict v,
                                                       double* __restrict x) {
  for (int k = 0; k < n3; ++k) {
    start[k] = x[k];
    const double vk = v[k] + gh[k];
    const double free = x[k] + vk * h;
    const double driven = q[k] + (goal[k] - q[k]) * f;
    v[k] = vk;
    x[k] = dynamic[k] != 0 ? free : driven;
  }
}

__attribute__((always_inline)) inline void VelocityLoop(int n3, const double* __restrict x,
                                                        const double* __restrict start, double h,
                                                        double* __restrict v) {
  for (int k = 0; k < n3; ++k) v[k] = (x[k] - start[k]) / h;
}

#if defined(__x86_64__) && defined(__GNUC__)
#define RB_SUBSTEP_AVX2 1
__attribute__((target("avx2"))) void PredictAvx2(int n3, const double* dynamic, const double* gh, double h,
                                                 const double* q, const double* goal, double f, double* start,
                                                 double* v, double* x) {
  PredictLoop(n3, dynamic, gh, h, q, goal, f, start, v, x);
}
__attribute__((target("avx2"))) void VelocityAvx2(int n3, const double* x, const double* start, double h,
                                                  double* v) {
  VelocityLoop(n3, x, start, h, v);
}
#endif

// Whether the wide loops may run: the AVX2 and AVX-512 paths both take AVX2's.
bool Wide(XpbdKernels kernels) { return kernels == XpbdKernels::kAvx2 || kernels == XpbdKernels::kAvx512; }

}  // namespace

void PredictSubstep(XpbdKernels kernels, int n3, const double* dynamic, const double* gh, double h,
                    const double* q, const double* goal, double f, double* start, double* v, double* x) {
#if defined(RB_SUBSTEP_AVX2)
  if (Wide(kernels)) return PredictAvx2(n3, dynamic, gh, h, q, goal, f, start, v, x);
#endif
  (void)kernels;
  PredictLoop(n3, dynamic, gh, h, q, goal, f, start, v, x);
}

void SubstepVelocities(XpbdKernels kernels, int n3, const double* x, const double* start, double h,
                       double* v) {
#if defined(RB_SUBSTEP_AVX2)
  if (Wide(kernels)) return VelocityAvx2(n3, x, start, h, v);
#endif
  (void)kernels;
  VelocityLoop(n3, x, start, h, v);
}

}  // namespace rb
