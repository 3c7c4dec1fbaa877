#include "afsim/solver/optimised_vector_ops.hpp"

#include <nvector/nvector_serial.h>

#include <algorithm>
#include <cmath>

namespace afsim {

namespace {

inline double* data(N_Vector v) { return NV_DATA_S(v); }
inline sunindextype length(N_Vector v) { return NV_LENGTH_S(v); }

void linear_sum(realtype a, N_Vector x, realtype b, N_Vector y, N_Vector z) {
  const double* xd = data(x);
  const double* yd = data(y);
  double* zd = data(z);
  const sunindextype n = length(x);
  for (sunindextype i = 0; i < n; ++i) zd[i] = a * xd[i] + b * yd[i];
}

void constant(realtype c, N_Vector z) { std::fill_n(data(z), length(z), c); }

void product(N_Vector x, N_Vector y, N_Vector z) {
  const double *xd = data(x), *yd = data(y);
  double* zd = data(z);
  for (sunindextype i = 0, n = length(x); i < n; ++i) zd[i] = xd[i] * yd[i];
}

void divide(N_Vector x, N_Vector y, N_Vector z) {
  const double *xd = data(x), *yd = data(y);
  double* zd = data(z);
  for (sunindextype i = 0, n = length(x); i < n; ++i) zd[i] = xd[i] / yd[i];
}

void scale(realtype c, N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (sunindextype i = 0, n = length(x); i < n; ++i) zd[i] = c * xd[i];
}

void absolute(N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (sunindextype i = 0, n = length(x); i < n; ++i) zd[i] = std::fabs(xd[i]);
}

void inverse(N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (sunindextype i = 0, n = length(x); i < n; ++i) zd[i] = 1.0 / xd[i];
}

void add_constant(N_Vector x, realtype b, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (sunindextype i = 0, n = length(x); i < n; ++i) zd[i] = xd[i] + b;
}

realtype dot_product(N_Vector x, N_Vector y) {
  const double *xd = data(x), *yd = data(y);
  double s = 0;
  for (sunindextype i = 0, n = length(x); i < n; ++i) s += xd[i] * yd[i];
  return s;
}

realtype max_norm(N_Vector x) {
  const double* xd = data(x);
  double m = 0;
  for (sunindextype i = 0, n = length(x); i < n; ++i) m = std::max(m, std::fabs(xd[i]));
  return m;
}

realtype weighted_square_sum(N_Vector x, N_Vector w) {
  const double *xd = data(x), *wd = data(w);
  double s = 0;
  for (sunindextype i = 0, n = length(x); i < n; ++i) {
    const double p = xd[i] * wd[i];
    s += p * p;
  }
  return s;
}

realtype weighted_square_sum_masked(N_Vector x, N_Vector w, N_Vector id) {
  const double *xd = data(x), *wd = data(w), *idd = data(id);
  double s = 0;
  for (sunindextype i = 0, n = length(x); i < n; ++i) {
    if (idd[i] <= 0) continue;
    const double p = xd[i] * wd[i];
    s += p * p;
  }
  return s;
}

realtype wrms_norm(N_Vector x, N_Vector w) {
  return std::sqrt(weighted_square_sum(x, w) / static_cast<double>(length(x)));
}

realtype wrms_norm_masked(N_Vector x, N_Vector w, N_Vector id) {
  return std::sqrt(weighted_square_sum_masked(x, w, id) / static_cast<double>(length(x)));
}

realtype minimum(N_Vector x) {
  const double* xd = data(x);
  double m = xd[0];
  for (sunindextype i = 1, n = length(x); i < n; ++i) m = std::min(m, xd[i]);
  return m;
}

void compare(realtype c, N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (sunindextype i = 0, n = length(x); i < n; ++i) zd[i] = std::fabs(xd[i]) >= c ? 1.0 : 0.0;
}

booleantype inverse_test(N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  bool ok = true;
  for (sunindextype i = 0, n = length(x); i < n; ++i) {
    if (xd[i] == 0.0) {
      ok = false;
    } else {
      zd[i] = 1.0 / xd[i];
    }
  }
  return ok ? SUNTRUE : SUNFALSE;
}

// z = sum_j c[j] X[j]; z may be X[0].
int linear_combination(int nv, realtype* c, N_Vector* X, N_Vector z) {
  double* zd = data(z);
  const sunindextype n = length(z);
  if (nv == 1) {
    scale(c[0], X[0], z);
    return 0;
  }
  if (nv == 2) {
    linear_sum(c[0], X[0], c[1], X[1], z);
    return 0;
  }
  for (sunindextype i = 0; i < n; ++i) {
    double s = 0;
    for (int j = 0; j < nv; ++j) s += c[j] * data(X[j])[i];
    zd[i] = s;
  }
  return 0;
}

// Z[j] = a[j] x + Y[j]; Z[j] may be Y[j].
int scale_add_multi(int nv, realtype* a, N_Vector x, N_Vector* Y, N_Vector* Z) {
  const double* xd = data(x);
  const sunindextype n = length(x);
  for (int j = 0; j < nv; ++j) {
    const double* yd = data(Y[j]);
    double* zd = data(Z[j]);
    const double aj = a[j];
    for (sunindextype i = 0; i < n; ++i) zd[i] = aj * xd[i] + yd[i];
  }
  return 0;
}

}  // namespace

void install_optimised_vector_ops(N_Vector v) {
  N_Vector_Ops o = v->ops;
  o->nvlinearsum = linear_sum;
  o->nvconst = constant;
  o->nvprod = product;
  o->nvdiv = divide;
  o->nvscale = scale;
  o->nvabs = absolute;
  o->nvinv = inverse;
  o->nvaddconst = add_constant;
  o->nvdotprod = dot_product;
  o->nvmaxnorm = max_norm;
  o->nvwrmsnorm = wrms_norm;
  o->nvwrmsnormmask = wrms_norm_masked;
  o->nvmin = minimum;
  o->nvcompare = compare;
  o->nvinvtest = inverse_test;
  o->nvlinearcombination = linear_combination;
  o->nvscaleaddmulti = scale_add_multi;
  o->nvdotprodlocal = dot_product;
  o->nvmaxnormlocal = max_norm;
  o->nvminlocal = minimum;
  o->nvinvtestlocal = inverse_test;
  o->nvwsqrsumlocal = weighted_square_sum;
  o->nvwsqrsummasklocal = weighted_square_sum_masked;
}

}  // namespace afsim
