// The compiled N_Vector kernels give what SUNDIALS' serial kernels give.
#include <gtest/gtest.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <cmath>
#include <random>
#include <vector>

#include "afsim/solver/optimised_vector_ops.hpp"

namespace afsim {
namespace {

class VectorOps : public ::testing::Test {
 protected:
  static constexpr sunindextype n = 22;
  void SetUp() override {
    ASSERT_EQ(SUNContext_Create(nullptr, &ctx), 0);
    ref = N_VNew_Serial(n, ctx);
    fast = N_VNew_Serial(n, ctx);
    install_optimised_vector_ops(fast);
  }
  void TearDown() override {
    for (N_Vector v : owned) N_VDestroy(v);
    N_VDestroy(ref);
    N_VDestroy(fast);
    SUNContext_Free(&ctx);
  }
  /// A pair (reference, optimised) of vectors holding the same random values.
  std::pair<N_Vector, N_Vector> random_pair(double lo = -2.0, double hi = 2.0) {
    std::uniform_real_distribution<double> u(lo, hi);
    N_Vector a = N_VClone(ref), b = N_VClone(fast);
    for (sunindextype i = 0; i < n; ++i) NV_Ith_S(a, i) = NV_Ith_S(b, i) = u(rng);
    owned.push_back(a);
    owned.push_back(b);
    return {a, b};
  }
  static void expect_equal(N_Vector a, N_Vector b) {
    for (sunindextype i = 0; i < n; ++i) EXPECT_DOUBLE_EQ(NV_Ith_S(a, i), NV_Ith_S(b, i)) << i;
  }
  SUNContext ctx = nullptr;
  N_Vector ref = nullptr, fast = nullptr;
  std::vector<N_Vector> owned;
  std::mt19937_64 rng{3};
};

TEST_F(VectorOps, ClonesInheritTheKernels) {
  N_Vector c = N_VClone(fast);
  EXPECT_EQ(c->ops->nvlinearsum, fast->ops->nvlinearsum);
  EXPECT_NE(c->ops->nvlinearsum, ref->ops->nvlinearsum);
  EXPECT_NE(c->ops->nvlinearcombination, nullptr);
  N_VDestroy(c);
}

TEST_F(VectorOps, ElementwiseOperationsMatch) {
  auto [xr, xf] = random_pair();
  auto [yr, yf] = random_pair(0.5, 3.0);
  auto [zr, zf] = random_pair();
  for (double a : {1.0, -1.0, 0.37})
    for (double b : {1.0, -1.0, -2.5}) {
      N_VLinearSum(a, xr, b, yr, zr);
      N_VLinearSum(a, xf, b, yf, zf);
      expect_equal(zr, zf);
    }
  N_VLinearSum(0.3, xr, 1.0, zr, zr);  // in place, as CVODE does
  N_VLinearSum(0.3, xf, 1.0, zf, zf);
  expect_equal(zr, zf);
  N_VProd(xr, yr, zr), N_VProd(xf, yf, zf), expect_equal(zr, zf);
  N_VDiv(xr, yr, zr), N_VDiv(xf, yf, zf), expect_equal(zr, zf);
  N_VScale(-0.7, xr, zr), N_VScale(-0.7, xf, zf), expect_equal(zr, zf);
  N_VAbs(xr, zr), N_VAbs(xf, zf), expect_equal(zr, zf);
  N_VInv(yr, zr), N_VInv(yf, zf), expect_equal(zr, zf);
  N_VAddConst(xr, 1.5, zr), N_VAddConst(xf, 1.5, zf), expect_equal(zr, zf);
  N_VCompare(1.0, xr, zr), N_VCompare(1.0, xf, zf), expect_equal(zr, zf);
  N_VConst(4.25, zr), N_VConst(4.25, zf), expect_equal(zr, zf);
  EXPECT_EQ(N_VInvTest(yr, zr), N_VInvTest(yf, zf));
  expect_equal(zr, zf);
  NV_Ith_S(yr, 3) = NV_Ith_S(yf, 3) = 0.0;
  EXPECT_EQ(N_VInvTest(yr, zr), SUNFALSE);
  EXPECT_EQ(N_VInvTest(yf, zf), SUNFALSE);
}

TEST_F(VectorOps, ReductionsMatch) {
  auto [xr, xf] = random_pair();
  auto [wr, wf] = random_pair(0.1, 10.0);
  auto [mr, mf] = random_pair();  // mask: entries > 0 count
  EXPECT_DOUBLE_EQ(N_VWrmsNorm(xr, wr), N_VWrmsNorm(xf, wf));
  EXPECT_DOUBLE_EQ(N_VWrmsNormMask(xr, wr, mr), N_VWrmsNormMask(xf, wf, mf));
  EXPECT_DOUBLE_EQ(N_VWSqrSumLocal(xr, wr), N_VWSqrSumLocal(xf, wf));
  EXPECT_DOUBLE_EQ(N_VMaxNorm(xr), N_VMaxNorm(xf));
  EXPECT_DOUBLE_EQ(N_VMin(xr), N_VMin(xf));
  EXPECT_DOUBLE_EQ(N_VDotProd(xr, wr), N_VDotProd(xf, wf));
}

TEST_F(VectorOps, FusedOperationsMatchTheirUnfusedDefinition) {
  std::vector<N_Vector> Xr, Xf;
  for (int j = 0; j < 6; ++j) {
    auto [r, f] = random_pair();
    Xr.push_back(r);
    Xf.push_back(f);
  }
  std::vector<double> c = {1.0, -0.5, 0.25, 2.0, -1.0, 0.125};
  for (int nv : {1, 2, 6}) {
    auto [zr, zf] = random_pair();
    N_VScale(c[0], Xr[0], zr);  // the unfused definition
    for (int j = 1; j < nv; ++j) N_VLinearSum(c[j], Xr[j], 1.0, zr, zr);
    ASSERT_EQ(N_VLinearCombination(nv, c.data(), Xf.data(), zf), 0);
    for (sunindextype i = 0; i < n; ++i) EXPECT_NEAR(NV_Ith_S(zr, i), NV_Ith_S(zf, i), 1e-14);
  }
  // z = X[0] in place.
  N_Vector keep = N_VClone(fast);
  N_VScale(1.0, Xf[0], keep);
  ASSERT_EQ(N_VLinearCombination(3, c.data(), Xf.data(), Xf[0]), 0);
  for (sunindextype i = 0; i < n; ++i)
    EXPECT_NEAR(NV_Ith_S(Xf[0], i),
                c[0] * NV_Ith_S(keep, i) + c[1] * NV_Ith_S(Xf[1], i) + c[2] * NV_Ith_S(Xf[2], i),
                1e-14);
  N_VDestroy(keep);

  auto [xr, xf] = random_pair();
  std::vector<double> a = {0.5, -2.0, 3.0};
  ASSERT_EQ(N_VScaleAddMulti(3, a.data(), xf, Xf.data() + 3, Xf.data() + 3), 0);
  for (int j = 0; j < 3; ++j) {
    N_VLinearSum(a[j], xr, 1.0, Xr[3 + j], Xr[3 + j]);
    expect_equal(Xr[3 + j], Xf[3 + j]);
  }
}

}  // namespace
}  // namespace afsim
