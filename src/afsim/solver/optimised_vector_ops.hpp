#pragma once
// Compiled vector kernels for SUNDIALS serial N_Vectors.
//
// Why: Debian 12's SUNDIALS 6.4.1 libraries are built without optimisation (their code keeps
// every local on the stack: `objdump -d libsundials_cvodes.so.6` shows it), and CVODE spends
// about half of its instructions in N_Vector kernels such as N_VLinearSum (~20 instructions
// per element there). An N_Vector carries its operations as function pointers, so replacing
// the hot ones on a serial vector with the loops below -- compiled with afsim's own flags --
// speeds CVODE up without touching the library. Clones inherit the table. The fused
// operations (linear combination, scale-add-multi), which the Debian build leaves unset so
// that CVODE falls back to repeated N_VLinearSum calls, are provided too.
//
// Each kernel computes exactly what the SUNDIALS serial kernel of the same name computes
// (tests/solver/test_optimised_vector_ops.cpp compares them on random vectors).
#include <sundials/sundials_nvector.h>

namespace afsim {

/// Replaces the element-wise and reduction operations of serial vector `v` in place.
void install_optimised_vector_ops(N_Vector v);

}  // namespace afsim
