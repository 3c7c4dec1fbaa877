#include "afsim/analysis/beat_indexes.hpp"

#include <limits>

namespace afsim {

double potential_energy_mmHg_ml(double P_es_mmHg, double V_es_ml, double P_ed_mmHg, double V_ed_ml,
                                double V0_ml) {
  return P_es_mmHg * (V_es_ml - V0_ml) / 2.0 - P_ed_mmHg * (V_ed_ml - V0_ml) / 4.0;
}

BeatIndexes compute_beat_indexes(const BeatMeasurements& m, double V0_lv_ml) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  BeatIndexes out;
  out.fill(nan);
  auto set = [&out](Index i, double v) { out[static_cast<std::size_t>(i)] = v; };

  const double hr_bpm = 60.0 / m.rr_s;
  for (std::size_t s = 0; s < kSignalCount; ++s) set(kSignalIndex[s], m.integral_x[s] / m.rr_s);

  set(Index::P_lv_max, m.P_lv_max_mmHg);
  set(Index::P_lv_min, m.P_lv_min_mmHg);
  set(Index::P_sas_syst, m.P_sas_max_mmHg);
  set(Index::P_sas_dias, m.P_sas_min_mmHg);
  set(Index::P_pas_syst, m.P_pas_max_mmHg);
  set(Index::P_pas_dias, m.P_pas_min_mmHg);
  set(Index::RPP, m.P_sas_max_mmHg * hr_bpm);
  const double mean_P_lv = m.integral_x[static_cast<std::size_t>(Signal::P_lv)] / m.rr_s;
  set(Index::TTI_min, mean_P_lv * m.rr_s * hr_bpm);
  const double sw_mmHg_ml = -m.integral_P_lv_dV_mmHg_ml;
  set(Index::SW, sw_mmHg_ml * kJoulePerMmHgMl);

  if (m.has_end_systole) {
    set(Index::P_laes, m.end_systole.P_la_mmHg);
    set(Index::V_laes, m.end_systole.V_la_ml);
    set(Index::P_lves, m.end_systole.P_lv_mmHg);
    set(Index::V_lves, m.end_systole.V_lv_ml);
  }
  if (m.has_end_diastole) {
    set(Index::P_laed, m.end_diastole.P_la_mmHg);
    set(Index::V_laed, m.end_diastole.V_la_ml);
    set(Index::P_lved, m.end_diastole.P_lv_mmHg);
    set(Index::V_lved, m.end_diastole.V_lv_ml);
  }
  if (m.has_end_systole && m.has_end_diastole) {
    const auto& es = m.end_systole;
    const auto& ed = m.end_diastole;
    const double sv = ed.V_lv_ml - es.V_lv_ml;
    set(Index::SV, sv);
    set(Index::EF, sv / ed.V_lv_ml * 100.0);
    set(Index::CO, sv * hr_bpm / 1000.0);
    const double pe =
        potential_energy_mmHg_ml(es.P_lv_mmHg, es.V_lv_ml, ed.P_lv_mmHg, ed.V_lv_ml, V0_lv_ml);
    const double pva = pe + sw_mmHg_ml;
    set(Index::PVA_min, pva * kJoulePerMmHgMl * hr_bpm);
    set(Index::SW_PVA, sw_mmHg_ml / pva * 100.0);
  }
  return out;
}

}  // namespace afsim
