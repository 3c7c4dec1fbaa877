#include "afsim/model/circulation.hpp"

namespace afsim {

const std::array<std::string_view, kStateCount>& state_names() {
  static const std::array<std::string_view, kStateCount> names = {
      "V_la_ml",       "V_lv_ml",       "V_ra_ml",       "V_rv_ml",       "P_sas_mmHg",
      "Q_sas_mlps",    "P_sat_mmHg",    "Q_sat_mlps",    "P_svn_mmHg",    "P_pas_mmHg",
      "Q_pas_mlps",    "P_pat_mmHg",    "Q_pat_mlps",    "P_pvn_mmHg",    "theta_mi_rad",
      "theta_ao_rad",  "theta_ti_rad",  "theta_po_rad",  "omega_mi_radps", "omega_ao_radps",
      "omega_ti_radps", "omega_po_radps"};
  return names;
}

namespace {
RlcSegment rlc(const RlcParameters& p, double extra_R = 0) {
  return {p.R_mmHg_s_per_ml + extra_R, p.C_ml_per_mmHg, p.L_mmHg_s2_per_ml};
}
}  // namespace

Circulation::Circulation(const Parameters& p)
    : la_(Chamber::from(p.heart.la, p.heart.pressure_offset_mmHg)),
      lv_(Chamber::from(p.heart.lv, p.heart.pressure_offset_mmHg)),
      ra_(Chamber::from(p.heart.ra, p.heart.pressure_offset_mmHg)),
      rv_(Chamber::from(p.heart.rv, p.heart.pressure_offset_mmHg)),
      atria_active_(p.activation.atria_active),
      valves_{Valve::from(p.valves.mitral, p.valves.model, p.valves.sqrt_regularisation_dP_mmHg),
              Valve::from(p.valves.aortic, p.valves.model, p.valves.sqrt_regularisation_dP_mmHg),
              Valve::from(p.valves.tricuspid, p.valves.model, p.valves.sqrt_regularisation_dP_mmHg),
              Valve::from(p.valves.pulmonary, p.valves.model, p.valves.sqrt_regularisation_dP_mmHg)},
      sas_(rlc(p.systemic.sinus)),
      sat_(rlc(p.systemic.artery,
               p.systemic.arterioles_R_mmHg_s_per_ml + p.systemic.capillaries_R_mmHg_s_per_ml)),
      pas_(rlc(p.pulmonary.sinus)),
      pat_(rlc(p.pulmonary.artery,
               p.pulmonary.arterioles_R_mmHg_s_per_ml + p.pulmonary.capillaries_R_mmHg_s_per_ml)),
      svn_{p.systemic.veins.R_mmHg_s_per_ml, p.systemic.veins.C_ml_per_mmHg},
      pvn_{p.pulmonary.veins.R_mmHg_s_per_ml, p.pulmonary.veins.C_ml_per_mmHg},
      initial_(p.initial) {}

Derived Circulation::derived(double t_s, const double* y, const BeatDrive& drive) const {
  namespace s = state;
  Derived d;
  const Activation ev = ventricular_activation(drive.ventricle, t_s);
  Activation ea{};
  if (atria_active_) {
    const Activation a1 = atrial_activation(drive.atrial_previous, t_s);
    const Activation a2 = atrial_activation(drive.atrial_current, t_s);
    ea = {a1.e + a2.e, a1.de_dt_per_s + a2.de_dt_per_s};
  }
  Chamber lv = lv_;
  lv.E_active_mmHg_per_ml = drive.E_lv_active_mmHg_per_ml;

  d.P_la = la_.pressure_mmHg(y[s::V_la], ea);
  d.P_lv = lv.pressure_mmHg(y[s::V_lv], ev);
  d.P_ra = ra_.pressure_mmHg(y[s::V_ra], ea);
  d.P_rv = rv_.pressure_mmHg(y[s::V_rv], ev);

  d.dP = {d.P_la - d.P_lv, d.P_lv - y[s::P_sas], d.P_ra - d.P_rv, d.P_rv - y[s::P_pas]};
  std::array<double, kValveCount> Q{};
  for (std::size_t k = 0; k < kValveCount; ++k) {
    Q[k] = valves_[k].flow_ml_per_s(y[s::theta_mi + k], d.dP[k]);
    d.accel[k] = valves_[k].acceleration(y[s::theta_mi + k], y[s::omega_mi + k], d.dP[k], Q[k]);
  }
  d.Q_mi = Q[0];
  d.Q_ao = Q[1];
  d.Q_ti = Q[2];
  d.Q_po = Q[3];
  d.Q_svn = svn_.outflow(y[s::P_svn], d.P_ra);
  d.Q_pvn = pvn_.outflow(y[s::P_pvn], d.P_la);
  d.dP_lv_dt = lv.pressure_rate_mmHg_per_s(y[s::V_lv], d.Q_mi - d.Q_ao, ev);
  return d;
}

void Circulation::derivatives(double t_s, const double* y, double* dy, const BeatDrive& drive,
                              const std::array<LeafletState, kValveCount>& leaflets,
                              Derived* out) const {
  namespace s = state;
  const Derived d = derived(t_s, y, drive);
  dy[s::V_la] = d.Q_pvn - d.Q_mi;
  dy[s::V_lv] = d.Q_mi - d.Q_ao;
  dy[s::V_ra] = d.Q_svn - d.Q_ti;
  dy[s::V_rv] = d.Q_ti - d.Q_po;

  dy[s::P_sas] = sas_.pressure_rate(d.Q_ao, y[s::Q_sas]);
  dy[s::Q_sas] = sas_.flow_rate(y[s::P_sas], y[s::P_sat], y[s::Q_sas]);
  dy[s::P_sat] = sat_.pressure_rate(y[s::Q_sas], y[s::Q_sat]);
  dy[s::Q_sat] = sat_.flow_rate(y[s::P_sat], y[s::P_svn], y[s::Q_sat]);
  dy[s::P_svn] = svn_.pressure_rate(y[s::Q_sat], d.Q_svn);

  dy[s::P_pas] = pas_.pressure_rate(d.Q_po, y[s::Q_pas]);
  dy[s::Q_pas] = pas_.flow_rate(y[s::P_pas], y[s::P_pat], y[s::Q_pas]);
  dy[s::P_pat] = pat_.pressure_rate(y[s::Q_pas], y[s::Q_pat]);
  dy[s::Q_pat] = pat_.flow_rate(y[s::P_pat], y[s::P_pvn], y[s::Q_pat]);
  dy[s::P_pvn] = pvn_.pressure_rate(y[s::Q_pat], d.Q_pvn);

  for (std::size_t k = 0; k < kValveCount; ++k) {
    const bool moving = !valves_[k].ideal && leaflets[k] == LeafletState::free;
    dy[s::theta_mi + k] = moving ? y[s::omega_mi + k] : 0.0;
    dy[s::omega_mi + k] = moving ? d.accel[k] : 0.0;
  }
  if (out) *out = d;
}

State Circulation::initial_state() const {
  namespace s = state;
  State y{};
  y[s::V_la] = initial_.V_la_ml;
  y[s::V_lv] = initial_.V_lv_ml;
  y[s::V_ra] = initial_.V_ra_ml;
  y[s::V_rv] = initial_.V_rv_ml;
  y[s::P_sas] = initial_.P_sas_mmHg;
  y[s::P_sat] = initial_.P_sat_mmHg;
  y[s::P_svn] = initial_.P_svn_mmHg;
  y[s::P_pas] = initial_.P_pas_mmHg;
  y[s::P_pat] = initial_.P_pat_mmHg;
  y[s::P_pvn] = initial_.P_pvn_mmHg;
  for (std::size_t k = 0; k < kValveCount; ++k) y[s::theta_mi + k] = valves_[k].theta_min_rad;
  return y;
}

double Circulation::total_volume_ml(const double* y) const {
  namespace s = state;
  return y[s::V_la] + y[s::V_lv] + y[s::V_ra] + y[s::V_rv] + sas_.C_ml_per_mmHg * y[s::P_sas] +
         sat_.C_ml_per_mmHg * y[s::P_sat] + svn_.C_ml_per_mmHg * y[s::P_svn] +
         pas_.C_ml_per_mmHg * y[s::P_pas] + pat_.C_ml_per_mmHg * y[s::P_pat] +
         pvn_.C_ml_per_mmHg * y[s::P_pvn];
}

}  // namespace afsim
