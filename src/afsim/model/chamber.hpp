#pragma once
// Heart chamber as a time-varying elastance, no resistive or viscous term (docs/model.md 2.1):
//   P [mmHg] = p0 + E(t) (V - V0),   E(t) = E_B + E_A e(t)   [mmHg/ml]
//   dV/dt [ml/s] = Q_in - Q_out
//   dP/dt = E_A de/dt (V - V0) + E(t) dV/dt
#include "afsim/model/activation.hpp"
#include "afsim/model/parameters.hpp"

namespace afsim {

struct Chamber {
  double E_active_mmHg_per_ml = 0;
  double E_passive_mmHg_per_ml = 0;
  double V0_ml = 0;
  double p0_mmHg = 0;

  static Chamber from(const ChamberParameters& c, double p0_mmHg) {
    return {c.E_active_mmHg_per_ml, c.E_passive_mmHg_per_ml, c.V0_ml, p0_mmHg};
  }
  double elastance_mmHg_per_ml(const Activation& a) const {
    return E_passive_mmHg_per_ml + E_active_mmHg_per_ml * a.e;
  }
  double pressure_mmHg(double V_ml, const Activation& a) const {
    return p0_mmHg + elastance_mmHg_per_ml(a) * (V_ml - V0_ml);
  }
  double pressure_rate_mmHg_per_s(double V_ml, double dV_dt_ml_per_s, const Activation& a) const {
    return E_active_mmHg_per_ml * a.de_dt_per_s * (V_ml - V0_ml) +
           elastance_mmHg_per_ml(a) * dV_dt_ml_per_s;
  }
};

}  // namespace afsim
