#include "afsim/solver/fixed_size_linear_solver.hpp"

#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <new>

#include "afsim/model/circulation.hpp"
#include "afsim/solver/dense_lu.hpp"

namespace afsim {

namespace {

using Lu = DenseLu<kStateCount>;

struct Content {
  Lu lu;
  sunindextype last_flag = 0;
};

Content& content(SUNLinearSolver S) { return *static_cast<Content*>(S->content); }

SUNLinearSolver_Type get_type(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID get_id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
int initialize(SUNLinearSolver S) {
  content(S).last_flag = 0;
  return SUNLS_SUCCESS;
}

bool right_size(SUNMatrix A) {
  return SUNMatGetID(A) == SUNMATRIX_DENSE &&
         SUNDenseMatrix_Rows(A) == static_cast<sunindextype>(kStateCount) &&
         SUNDenseMatrix_Columns(A) == static_cast<sunindextype>(kStateCount);
}

int setup(SUNLinearSolver S, SUNMatrix A) {
  Content& c = content(S);
  if (!right_size(A)) return c.last_flag = SUNLS_ILL_INPUT, SUNLS_ILL_INPUT;
  c.last_flag = static_cast<sunindextype>(c.lu.factor(SUNDenseMatrix_Data(A)));
  // A zero pivot is recoverable: CVODE retries with a smaller step.
  return c.last_flag == 0 ? SUNLS_SUCCESS : SUNLS_LUFACT_FAIL;
}

int solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, realtype) {
  Content& c = content(S);
  double* xd = N_VGetArrayPointer(x);
  const double* bd = N_VGetArrayPointer(b);
  if (xd != bd) std::copy(bd, bd + kStateCount, xd);
  c.lu.solve(SUNDenseMatrix_Data(A), xd);
  c.last_flag = 0;
  return SUNLS_SUCCESS;
}

sunindextype last_flag(SUNLinearSolver S) { return content(S).last_flag; }

int space(SUNLinearSolver, long* lenrw, long* leniw) {
  *lenrw = 0;
  *leniw = static_cast<long>(kStateCount);
  return SUNLS_SUCCESS;
}

int free_solver(SUNLinearSolver S) {
  if (!S) return SUNLS_SUCCESS;
  delete static_cast<Content*>(S->content);
  S->content = nullptr;
  SUNLinSolFreeEmpty(S);
  return SUNLS_SUCCESS;
}

}  // namespace

SUNLinearSolver make_fixed_size_linear_solver(SUNContext ctx) {
  SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
  if (!S) return nullptr;
  S->content = new (std::nothrow) Content{};
  if (!S->content) {
    SUNLinSolFreeEmpty(S);
    return nullptr;
  }
  S->ops->gettype = get_type;
  S->ops->getid = get_id;
  S->ops->initialize = initialize;
  S->ops->setup = setup;
  S->ops->solve = solve;
  S->ops->lastflag = last_flag;
  S->ops->space = space;
  S->ops->free = free_solver;
  return S;
}

}  // namespace afsim
