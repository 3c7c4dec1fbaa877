#pragma once
// The coefficients of the stiffly accurate Rosenbrock methods of rosenbrock_method.hpp, in
// the variables of Hairer's rodas.f (the method, its stages and its dense output are described
// there): RODAS4 (Hairer & Wanner 1996, rodas.f's ROCOE with METH = 1) and Rodas5P
// (Steinebach 2023, as published in OrdinaryDiffEq.jl).
#include <array>
#include <cstddef>

namespace afsim {

/// Coefficients of a stiffly accurate Rosenbrock method in rodas.f's variables (see the top
/// of rosenbrock_method.hpp): a[i][j], c[i][j] for j < i; alpha_i (the c_i of the stage times); d_i
/// (the gamma_i of the df/dt term); dense[k][j] the rows of the dense-output polynomial.
template <std::size_t S, std::size_t D>
struct RosenbrockTableau {
  static constexpr std::size_t stages = S;
  static constexpr std::size_t dense_terms = D;
  double gamma;
  std::array<std::array<double, S>, S> a;
  std::array<std::array<double, S>, S> c;
  std::array<double, S> alpha;
  std::array<double, S> d;
  std::array<std::array<double, S>, D> dense;
  int order;           ///< of y1
  int embedded_order;  ///< of yhat; the controller's exponent is 1 / (embedded_order + 1)
};

/// RODAS4, rodas.f subroutine ROCOE, METH = 1 (Hairer & Wanner 1996, Sec. IV.7).
struct Rodas4 {
  static constexpr double a51 = 0.1221224509226641e+01;
  static constexpr double a52 = 0.6019134481288629e+01;
  static constexpr double a53 = 0.1253708332932087e+02;
  static constexpr double a54 = -0.6878860361058950e+00;
  static constexpr RosenbrockTableau<6, 2> tableau{
      0.25,
      {{{},
        {0.1544000000000000e+01},
        {0.9466785280815826e+00, 0.2557011698983284e+00},
        {0.3314825187068521e+01, 0.2896124015972201e+01, 0.9986419139977817e+00},
        {a51, a52, a53, a54},
        {a51, a52, a53, a54, 1.0}}},
      {{{},
        {-0.5668800000000000e+01},
        {-0.2430093356833875e+01, -0.2063599157091915e+00},
        {-0.1073529058151375e+00, -0.9594562251023355e+01, -0.2047028614809616e+02},
        {0.7496443313967647e+01, -0.1024680431464352e+02, -0.3399990352819905e+02,
         0.1170890893206160e+02},
        {0.8083246795921522e+01, -0.7981132988064893e+01, -0.3152159432874371e+02,
         0.1631930543123136e+02, -0.6058818238834054e+01}}},
      {0.0, 0.386, 0.21, 0.63, 1.0, 1.0},
      {0.25, -0.1043, 0.1035, -0.3620000000000023e-01, 0.0, 0.0},
      {{{0.1012623508344586e+02, -0.7487995877610167e+01, -0.3480091861555747e+02,
         -0.7992771707568823e+01, 0.1025137723295662e+01, 0.0},
        {-0.6762803392801253e+00, 0.6087714651680015e+01, 0.1643084320892478e+02,
         0.2476722511418386e+02, -0.6594389125716872e+01, 0.0}}},
      4,
      3};
};

/// Rodas5P of G. Steinebach, "Construction of Rosenbrock-Wanner method Rodas5P and numerical
/// benchmarks within the Julia Differential Equations package", BIT Numer. Math. 63, 27
/// (2023): 8 stages, order 5, embedded order 4, stiffly accurate, with a dense output built to
/// stay accurate on stiff (Prothero-Robinson) components. Coefficients in the variables above
/// as published with the paper in Julia's OrdinaryDiffEq.jl (src/tableaus/
/// rosenbrock_tableaus.jl, Rodas5PTableau; its perform_step and interpolant use the same U_i,
/// a_ij, C_ij / h, d_i h df/dt, stiffly accurate end, and
/// y(t) = (1 - s) y0 + s (y1 + (1 - s) (q1 + s (q2 + s q3))), q_k = sum_j H_(k+1)j U_j).
struct Rodas5P {
  static constexpr double a61 = -7.502846399306121;
  static constexpr double a62 = 2.561846144803919;
  static constexpr double a63 = -11.627539656261098;
  static constexpr double a64 = -0.18268767659942256;
  static constexpr double a65 = 0.030198172008377946;
  static constexpr RosenbrockTableau<8, 3> tableau{
      0.21193756319429014,
      {{{},
        {3.0},
        {2.849394379747939, 0.45842242204463923},
        {-6.954028509809101, 2.489845061869568, -10.358996098473584},
        {2.8029986275628964, 0.5072464736228206, -0.3988312541770524, -0.04721187230404641},
        {a61, a62, a63, a64, a65},
        {a61, a62, a63, a64, a65, 1.0},
        {a61, a62, a63, a64, a65, 1.0, 1.0}}},
      {{{},
        {-14.155112264123755},
        {-17.97296035885952, -2.859693295451294},
        {147.12150275711716, -1.41221402718213, 71.68940251302358},
        {165.43517024871676, -0.4592823456491126, 42.90938336958603, -5.961986721573306},
        {24.854864614690072, -3.0009227002832186, 47.4931110020768, 5.5814197821558125,
         -0.6610691825249471},
        {30.91273214028599, -3.1208243349937974, 77.79954646070892, 34.28646028294783,
         -19.097331116725623, -28.087943162872662},
        {37.80277123390563, -3.2571969029072276, 112.26918849496327, 66.9347231244047,
         -40.06618937091002, -54.66780262877968, -9.48861652309627}}},
      {0.0, 0.6358126895828704, 0.4095798393397535, 0.9769306725060716, 0.4288403609558664, 1.0,
       1.0, 1.0},
      {0.21193756319429014, -0.42387512638858027, -0.3384627126235924, 1.8046452872882734,
       2.325825639765069, 0.0, 0.0, 0.0},
      {{{25.948786856663858, -2.5579724845846235, 10.433815404888879, -2.3679251022685204,
         0.524948541321073, 1.1241088310450404, 0.4272876194431874, -0.17202221070155493},
        {-9.91568850695171, -0.9689944594115154, 3.0438037242978453, -24.495224566215796,
         20.176138334709044, 15.98066361424651, -6.789040303419874, -6.710236069923372},
        {11.419903575922262, 2.8879645146136994, 72.92137995996029, 80.12511834622643,
         -52.072871366152654, -59.78993625266729, -0.15582684282751913, 4.883087185713722}}},
      5,
      4};
};

}  // namespace afsim
