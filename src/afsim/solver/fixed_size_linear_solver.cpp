#include "afsim/solver/fixed_size_linear_solver.hpp"

#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <new>
#include <utility>

#include "afsim/solver/dense_lu.hpp"

namespace afsim {

namespace {

template <std::size_t N>
struct Content {
  DenseLu<N> lu;
  sunindextype last_flag = 0;
};

template <std::size_t N>
Content<N>& content(SUNLinearSolver S) {
  return *static_cast<Content<N>*>(S->content);
}

SUNLinearSolver_Type get_type(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID get_id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
template <std::size_t N>
int initialize(SUNLinearSolver S) {
  content<N>(S).last_flag = 0;
  return SUNLS_SUCCESS;
}

template <std::size_t N>
bool right_size(SUNMatrix A) {
  return SUNMatGetID(A) == SUNMATRIX_DENSE &&
         SUNDenseMatrix_Rows(A) == static_cast<sunindextype>(N) &&
         SUNDenseMatrix_Columns(A) == static_cast<sunindextype>(N);
}

template <std::size_t N>
int setup(SUNLinearSolver S, SUNMatrix A) {
  Content<N>& c = content<N>(S);
  if (!right_size<N>(A)) return c.last_flag = SUNLS_ILL_INPUT, SUNLS_ILL_INPUT;
  c.last_flag = static_cast<sunindextype>(c.lu.factor(SUNDenseMatrix_Data(A)));
  // A zero pivot is recoverable: CVODE retries with a smaller step.
  return c.last_flag == 0 ? SUNLS_SUCCESS : SUNLS_LUFACT_FAIL;
}

template <std::size_t N>
int solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, realtype) {
  Content<N>& c = content<N>(S);
  double* xd = N_VGetArrayPointer(x);
  const double* bd = N_VGetArrayPointer(b);
  if (xd != bd) std::copy(bd, bd + N, xd);
  c.lu.solve(SUNDenseMatrix_Data(A), xd);
  c.last_flag = 0;
  return SUNLS_SUCCESS;
}

template <std::size_t N>
sunindextype last_flag(SUNLinearSolver S) {
  return content<N>(S).last_flag;
}

template <std::size_t N>
int space(SUNLinearSolver, long* lenrw, long* leniw) {
  *lenrw = 0;
  *leniw = static_cast<long>(N);
  return SUNLS_SUCCESS;
}

template <std::size_t N>
int free_solver(SUNLinearSolver S) {
  if (!S) return SUNLS_SUCCESS;
  delete static_cast<Content<N>*>(S->content);
  S->content = nullptr;
  SUNLinSolFreeEmpty(S);
  return SUNLS_SUCCESS;
}

template <std::size_t N>
SUNLinearSolver make_solver(SUNContext ctx) {
  SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
  if (!S) return nullptr;
  S->content = new (std::nothrow) Content<N>{};
  if (!S->content) {
    SUNLinSolFreeEmpty(S);
    return nullptr;
  }
  S->ops->gettype = get_type;
  S->ops->getid = get_id;
  S->ops->initialize = initialize<N>;
  S->ops->setup = setup<N>;
  S->ops->solve = solve<N>;
  S->ops->lastflag = last_flag<N>;
  S->ops->space = space<N>;
  S->ops->free = free_solver<N>;
  return S;
}

}  // namespace

SUNLinearSolver make_fixed_size_linear_solver(SUNContext ctx, std::size_t n) {
  SUNLinearSolver S = nullptr;
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    ((n == I + 1 ? (S = make_solver<I + 1>(ctx), 0) : 0), ...);
  }
  (std::make_index_sequence<kMaxFixedLinearSolverSize>{});
  return S;
}

}  // namespace afsim
