#pragma once
// The per-substep node loops of the xpbd backend's XPBD solve (XpbdTissue::Solve) over flat
// arrays, three doubles per node (x, y, z), so that they vectorise: the velocity update has three
// divisions per node. Element-wise IEEE operations only, so every XpbdKernels path gives the same
// bits.
#include <vector>

#include "xpbd/xpbd_sheet.h"

namespace rb {

// For every element k of the 3n: start = x; then where dynamic[k] (1.0: the node is dynamic,
// 0.0: kinematic) v += gh (gravity times h, per element) and x += v h, elsewhere
// x = q + (goal - q) f. Kinematic elements of v change too (v is unused there).
void PredictSubstep(XpbdKernels kernels, int n3, const double* dynamic, const double* gh, double h,
                    const double* q, const double* goal, double f, double* start, double* v, double* x);

// v = (x - start) / h for every element (kinematic nodes' v is unused).
void SubstepVelocities(XpbdKernels kernels, int n3, const double* x, const double* start, double h,
                       double* v);

}  // namespace rb
