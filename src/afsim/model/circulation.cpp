#include "afsim/model/circulation.hpp"

#include <algorithm>
#include <utility>

namespace afsim {

const std::array<std::string_view, kStateCount>& state_names() {
  static const std::array<std::string_view, kStateCount> names = {
      "V_la_ml",        "V_lv_ml",       "V_ra_ml",      "V_rv_ml",        "P_sas_mmHg",
      "Q_sas_mlps",     "P_sat_mmHg",    "Q_sat_mlps",   "P_svn_mmHg",     "P_pas_mmHg",
      "Q_pas_mlps",     "P_pat_mmHg",    "Q_pat_mlps",   "P_pvn_mmHg",     "theta_mi_rad",
      "theta_ao_rad",   "theta_ti_rad",  "theta_po_rad", "omega_mi_radps", "omega_ao_radps",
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
      valves_{
          make_valve_law(p.valves.mitral, p.valves.model, p.valves.sqrt_regularisation_dP_mmHg),
          make_valve_law(p.valves.aortic, p.valves.model, p.valves.sqrt_regularisation_dP_mmHg),
          make_valve_law(p.valves.tricuspid, p.valves.model, p.valves.sqrt_regularisation_dP_mmHg),
          make_valve_law(p.valves.pulmonary, p.valves.model, p.valves.sqrt_regularisation_dP_mmHg)},
      sas_(rlc(p.systemic.sinus)),
      sat_(rlc(p.systemic.artery,
               p.systemic.arterioles_R_mmHg_s_per_ml + p.systemic.capillaries_R_mmHg_s_per_ml)),
      pas_(rlc(p.pulmonary.sinus)),
      pat_(rlc(p.pulmonary.artery,
               p.pulmonary.arterioles_R_mmHg_s_per_ml + p.pulmonary.capillaries_R_mmHg_s_per_ml)),
      svn_{p.systemic.veins.R_mmHg_s_per_ml, p.systemic.veins.C_ml_per_mmHg},
      pvn_{p.pulmonary.veins.R_mmHg_s_per_ml, p.pulmonary.veins.C_ml_per_mmHg},
      initial_(p.initial) {}

Circulation::Activations Circulation::activations(double t_s, const BeatDrive& drive) const {
  Activations a;
  a.ventricle = ventricular_activation(drive.ventricle, t_s);
  if (atria_active_) {
    const Activation a1 = atrial_activation(drive.atrial_previous, t_s);
    const Activation a2 = atrial_activation(drive.atrial_current, t_s);
    a.atria = {a1.e + a2.e, a1.de_dt_per_s + a2.de_dt_per_s};
  }
  a.lv = lv_;
  a.lv.E_active_mmHg_per_ml = drive.E_lv_active_mmHg_per_ml;
  return a;
}

AlgebraicQuantities Circulation::derived(double t_s, const double* y,
                                         const BeatDrive& drive) const {
  return derived_at(activations(t_s, drive), y);
}

AlgebraicQuantities Circulation::derived_at(const Activations& a, const double* y) const {
  namespace s = state;
  AlgebraicQuantities d;
  const auto& [ev, ea, lv] = a;

  d.P_la = la_.pressure_mmHg(y[s::V_la], ea);
  d.P_lv = lv.pressure_mmHg(y[s::V_lv], ev);
  d.P_ra = ra_.pressure_mmHg(y[s::V_ra], ea);
  d.P_rv = rv_.pressure_mmHg(y[s::V_rv], ev);

  d.dP = {d.P_la - d.P_lv, d.P_lv - y[s::P_sas], d.P_ra - d.P_rv, d.P_rv - y[s::P_pas]};
  std::array<double, kValveCount> Q{};
  for (std::size_t k = 0; k < kValveCount; ++k) {
    const DynamicValve* v = leaflet_of(valves_[k]);
    if (!v) {
      Q[k] = leaflet_free_flow_ml_per_s(valves_[k], d.dP[k]);
      d.accel[k] = 0.0;
      continue;
    }
    const LeafletAngle th = v->angle(y[s::theta_mi + k]);
    Q[k] = v->flow_ml_per_s(th, d.dP[k]);
    d.accel[k] = v->acceleration(th, y[s::omega_mi + k], d.dP[k], Q[k]);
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
                              AlgebraicQuantities* out) const {
  const AlgebraicQuantities d = derived(t_s, y, drive);
  derivatives_from(d, y, dy, leaflets);
  if (out) *out = d;
}

void Circulation::linearisation(double t_s, const double* y, double* dydt, double* J, double* dfdt,
                                const BeatDrive& drive,
                                const std::array<LeafletState, kValveCount>& leaflets) const {
  const Activations a = activations(t_s, drive);
  const AlgebraicQuantities d = derived_at(a, y);
  derivatives_from(d, y, dydt, leaflets);
  jacobian_from(a, d, y, J, leaflets);
  time_derivative_from(a, J, y, dfdt);
}

void Circulation::derivatives_from(const AlgebraicQuantities& d, const double* y, double* dy,
                                   const std::array<LeafletState, kValveCount>& leaflets) const {
  namespace s = state;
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
    const bool moving = leaflet_of(valves_[k]) && leaflets[k] == LeafletState::free;
    dy[s::theta_mi + k] = moving ? y[s::omega_mi + k] : 0.0;
    dy[s::omega_mi + k] = moving ? d.accel[k] : 0.0;
  }
}

std::array<double, 4> Circulation::elastances(const Activations& a) const {
  const auto& [ev, ea, lv] = a;
  return {la_.elastance_mmHg_per_ml(ea), lv.elastance_mmHg_per_ml(ev),
          ra_.elastance_mmHg_per_ml(ea), rv_.elastance_mmHg_per_ml(ev)};
}

void Circulation::jacobian(double t_s, const double* y, double* J, const BeatDrive& drive,
                           const std::array<LeafletState, kValveCount>& leaflets) const {
  const Activations a = activations(t_s, drive);
  jacobian_from(a, derived_at(a, y), y, J, leaflets);
}

void Circulation::jacobian_from(const Activations& act, const AlgebraicQuantities& d,
                                const double* y, double* J,
                                const std::array<LeafletState, kValveCount>& leaflets) const {
  namespace s = state;
  constexpr std::size_t n = kStateCount;
  std::fill(J, J + n * n, 0.0);
  auto at = [J](std::size_t i, std::size_t j) -> double& { return J[i * n + j]; };
  const auto E = elastances(act);  // dP_chamber / dV_chamber

  // Each valve flow depends on one upstream and one downstream pressure; each pressure is a
  // chamber (state V, slope E) or a vessel (state P, slope 1).
  struct Port {
    std::size_t state;
    double slope;
  };
  const std::array<std::pair<Port, Port>, kValveCount> ports = {{
      {{s::V_la, E[0]}, {s::V_lv, E[1]}},
      {{s::V_lv, E[1]}, {s::P_sas, 1.0}},
      {{s::V_ra, E[2]}, {s::V_rv, E[3]}},
      {{s::V_rv, E[3]}, {s::P_pas, 1.0}},
  }};
  // Rows that valve flow k enters with sign +1 (inflow) or -1 (outflow), scaled.
  const std::array<std::array<std::pair<std::size_t, double>, 2>, kValveCount> uses = {{
      {{{s::V_la, -1.0}, {s::V_lv, 1.0}}},
      {{{s::V_lv, -1.0}, {s::P_sas, 1.0 / sas_.C_ml_per_mmHg}}},
      {{{s::V_ra, -1.0}, {s::V_rv, 1.0}}},
      {{{s::V_rv, -1.0}, {s::P_pas, 1.0 / pas_.C_ml_per_mmHg}}},
  }};
  const std::array<double, kValveCount> Q = {d.Q_mi, d.Q_ao, d.Q_ti, d.Q_po};
  for (std::size_t k = 0; k < kValveCount; ++k) {
    const DynamicValve* v = leaflet_of(valves_[k]);
    // A held leaflet's theta and omega are constants of the mode: their rows are zero (the
    // derivatives are), and so are their columns. The columns multiply a zero update, so this
    // is the same linearisation; with them a linear solver that pivots would mix the flows'
    // dQ/dtheta into the held angle and move it off its stop by round-off.
    const bool moving = v && leaflets[k] == LeafletState::free;
    const double theta = y[s::theta_mi + k];
    const LeafletAngle th = v ? v->angle(theta) : LeafletAngle{};
    const DynamicValve::FlowSlopes q =
        v ? v->flow_slopes(th, d.dP[k])
          : DynamicValve::FlowSlopes{leaflet_free_flow_slope(valves_[k], d.dP[k]), 0.0};
    const auto& [up, down] = ports[k];
    for (const auto& [row, w] : uses[k]) {
      at(row, up.state) += w * q.dQ_ddP * up.slope;
      at(row, down.state) -= w * q.dQ_ddP * down.slope;
      if (moving) at(row, s::theta_mi + k) += w * q.dQ_dtheta;
    }
    if (!moving) continue;
    const DynamicValve::AccelerationSlopes a = v->acceleration_slopes(theta, th, d.dP[k], Q[k], q);
    at(s::theta_mi + k, s::omega_mi + k) = 1.0;
    at(s::omega_mi + k, up.state) += a.da_ddP * up.slope;
    at(s::omega_mi + k, down.state) -= a.da_ddP * down.slope;
    at(s::omega_mi + k, s::theta_mi + k) += a.da_dtheta;
    at(s::omega_mi + k, s::omega_mi + k) += a.da_domega;
  }

  // Venous return into the atria: Q_svn = (P_svn - P_ra)/R, Q_pvn = (P_pvn - P_la)/R.
  const double gs = 1.0 / svn_.R_mmHg_s_per_ml, gp = 1.0 / pvn_.R_mmHg_s_per_ml;
  at(s::V_ra, s::P_svn) += gs;
  at(s::V_ra, s::V_ra) -= gs * E[2];
  at(s::P_svn, s::P_svn) -= gs / svn_.C_ml_per_mmHg;
  at(s::P_svn, s::V_ra) += gs * E[2] / svn_.C_ml_per_mmHg;
  at(s::V_la, s::P_pvn) += gp;
  at(s::V_la, s::V_la) -= gp * E[0];
  at(s::P_pvn, s::P_pvn) -= gp / pvn_.C_ml_per_mmHg;
  at(s::P_pvn, s::V_la) += gp * E[0] / pvn_.C_ml_per_mmHg;

  // R-L-C segments (linear).
  auto rlc_rows = [&](const RlcSegment& seg, std::size_t P, std::size_t Qs, std::size_t Pdown) {
    at(P, Qs) -= 1.0 / seg.C_ml_per_mmHg;  // C dP/dt = Q_in - Q
    at(Qs, P) += 1.0 / seg.L_mmHg_s2_per_ml;
    at(Qs, Pdown) -= 1.0 / seg.L_mmHg_s2_per_ml;
    at(Qs, Qs) -= seg.R_mmHg_s_per_ml / seg.L_mmHg_s2_per_ml;
  };
  rlc_rows(sas_, s::P_sas, s::Q_sas, s::P_sat);
  at(s::P_sat, s::Q_sas) += 1.0 / sat_.C_ml_per_mmHg;
  rlc_rows(sat_, s::P_sat, s::Q_sat, s::P_svn);
  at(s::P_svn, s::Q_sat) += 1.0 / svn_.C_ml_per_mmHg;
  rlc_rows(pas_, s::P_pas, s::Q_pas, s::P_pat);
  at(s::P_pat, s::Q_pas) += 1.0 / pat_.C_ml_per_mmHg;
  rlc_rows(pat_, s::P_pat, s::Q_pat, s::P_pvn);
  at(s::P_pvn, s::Q_pat) += 1.0 / pvn_.C_ml_per_mmHg;
}

void Circulation::time_derivative(double t_s, const double* y, double* dfdt, const BeatDrive& drive,
                                  const std::array<LeafletState, kValveCount>& leaflets) const {
  const Activations a = activations(t_s, drive);
  // No chamber's elastance changes (diastole of a rhythm without atrial contraction): df/dt = 0
  // without the Jacobian.
  if (!elastance_changes(a)) {
    std::fill(dfdt, dfdt + kStateCount, 0.0);
    return;
  }
  std::array<double, kStateCount * kStateCount> J;
  jacobian_from(a, derived_at(a, y), y, J.data(), leaflets);
  time_derivative_from(a, J.data(), y, dfdt);
}

namespace {
/// The chambers with the activation that drives each (la, lv, ra, rv), and their volume states.
constexpr std::array<std::size_t, 4> kChamberVolume = {state::V_la, state::V_lv, state::V_ra,
                                                       state::V_rv};
bool contributes(const Chamber& ch, const Activation& a) {
  return a.de_dt_per_s != 0.0 && ch.E_active_mmHg_per_ml != 0.0;
}
}  // namespace

bool Circulation::elastance_changes(const Activations& a) const {
  return contributes(la_, a.atria) || contributes(a.lv, a.ventricle) || contributes(ra_, a.atria) ||
         contributes(rv_, a.ventricle);
}

void Circulation::time_derivative_from(const Activations& a, const double* J, const double* y,
                                       double* dfdt) const {
  constexpr std::size_t n = kStateCount;
  const auto& [ev, ea, lv] = a;
  const std::array<std::pair<const Chamber*, const Activation*>, 4> chambers = {
      {{&la_, &ea}, {&lv, &ev}, {&ra_, &ea}, {&rv_, &ev}}};
  const std::array<std::size_t, 4>& volume = kChamberVolume;
  std::fill(dfdt, dfdt + n, 0.0);
  for (std::size_t c = 0; c < 4; ++c) {
    const Chamber& ch = *chambers[c].first;
    const Activation& act = *chambers[c].second;
    if (!contributes(ch, act)) continue;
    const double dP_dt = ch.E_active_mmHg_per_ml * act.de_dt_per_s * (y[volume[c]] - ch.V0_ml);
    const double w = dP_dt / ch.elastance_mmHg_per_ml(act);
    for (std::size_t i = 0; i < n; ++i) dfdt[i] += J[i * n + volume[c]] * w;
  }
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
  // Leaflets start closed, at theta_min (a valve without a leaflet keeps that angle too).
  for (std::size_t k = 0; k < kValveCount; ++k) {
    const DynamicValve* v = leaflet_of(valves_[k]);
    y[s::theta_mi + k] = v ? v->theta_min_rad : leaflet_free_angle_rad(valves_[k]);
  }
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
