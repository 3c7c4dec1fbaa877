#pragma once
// A SUNDIALS SUNLinearSolver (direct, matrix-based) for the circulation's dense
// kStateCount x kStateCount Newton matrices, built on DenseLu. It takes a SUNDenseMatrix of
// that size (CVODE fills it, or our linear-system function does) and factors it in place at
// setup, like SUNLinSol_Dense, so it drops in for it in CVodeSetLinearSolver.
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>

namespace afsim {

/// Returns a new solver (free with SUNLinSolFree), or nullptr if out of memory.
SUNLinearSolver make_fixed_size_linear_solver(SUNContext ctx);

}  // namespace afsim
