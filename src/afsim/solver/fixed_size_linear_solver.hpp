#pragma once
// A SUNDIALS SUNLinearSolver (direct, matrix-based) for dense n x n Newton matrices, built on
// the fixed-size DenseLu<n> (the size known when compiling, so its loops unroll and no heap is
// used). It takes a SUNDenseMatrix of that size (CVODE fills it, or our linear-system function
// does) and factors it in place at setup, like SUNLinSol_Dense, so it drops in for it in
// CVodeSetLinearSolver. Sizes 1 to kMaxFixedLinearSolverSize are compiled in; for a larger
// system the caller uses SUNDIALS' own SUNLinSol_Dense.
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>

#include <cstddef>

namespace afsim {

inline constexpr std::size_t kMaxFixedLinearSolverSize = 32;

/// A new solver for n x n matrices (free with SUNLinSolFree), or nullptr if n is 0 or above
/// kMaxFixedLinearSolverSize, or out of memory.
SUNLinearSolver make_fixed_size_linear_solver(SUNContext ctx, std::size_t n);

}  // namespace afsim
