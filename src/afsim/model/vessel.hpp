#pragma once
// Vessel segments (docs/model.md sections 1 and 5). No unstressed volume: V = C P.
//   R-L-C (sinus, artery):  C dP/dt = Q_in - Q,   L dQ/dt = P - P_down - R_out Q
//     (for the artery, R_out = R_artery + R_arterioles + R_capillaries: pure resistances in series)
//   R-C (veins):            C dP/dt = Q_in - Q,   Q = (P - P_down) / R
#include "afsim/model/parameters.hpp"

namespace afsim {

struct RlcSegment {
  double R_mmHg_s_per_ml = 0;  ///< total series resistance crossed by the outflow
  double C_ml_per_mmHg = 0;
  double L_mmHg_s2_per_ml = 0;

  double pressure_rate(double Q_in, double Q_out) const { return (Q_in - Q_out) / C_ml_per_mmHg; }
  double flow_rate(double P, double P_down, double Q) const {
    return (P - P_down - R_mmHg_s_per_ml * Q) / L_mmHg_s2_per_ml;
  }
};

struct RcSegment {
  double R_mmHg_s_per_ml = 0;
  double C_ml_per_mmHg = 0;

  double outflow(double P, double P_down) const { return (P - P_down) / R_mmHg_s_per_ml; }
  double pressure_rate(double Q_in, double Q_out) const { return (Q_in - Q_out) / C_ml_per_mmHg; }
};

}  // namespace afsim
