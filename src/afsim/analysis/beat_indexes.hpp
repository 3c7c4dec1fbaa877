#pragma once
// Per-beat hemodynamic indexes (docs/model.md section 10.3) from what the integrator measures
// during one beat (onset of ventricular activation n to onset n+1).
//
//   SV      = V_lved - V_lves                                   [ml]
//   EF      = SV / V_lved x 100                                 [%]
//   SW      = -closed int P_lv dV_lv  (loop area, > 0 for a pumping ventricle) [J]
//   CO      = SV x HR_n / 1000,  HR_n = 60 / RR_n               [l/min]
//   RPP     = P_sas_syst x HR_n                                 [mmHg/min]
//   TTI_min = (int P_lv dt / RR_n) x RR_n x HR_n = 60 x beat-mean P_lv   [mmHg s/min]
//   PE      = P_lves (V_lves - V0)/2 - P_lved (V_lved - V0)/4   [J]
//   PVA_min = (PE + SW) x HR_n                                  [J/min]
//   SW_PVA  = SW / (PE + SW) x 100                              [%]
// 1 mmHg ml = 133.322387415 Pa x 1e-6 m^3 = 1.33322387415e-4 J.
#include <array>

#include "afsim/analysis/index_catalog.hpp"

namespace afsim {

inline constexpr double kJoulePerMmHgMl = 1.33322387415e-4;

/// Pressures and volumes of the left heart at one instant (end-systole or end-diastole).
struct LeftHeartSnapshot {
  double t_s = 0;
  double P_la_mmHg = 0, V_la_ml = 0, P_lv_mmHg = 0, V_lv_ml = 0;
};

/// Continuous signals whose temporal statistics are reported (Table 1 "temporal" rows).
enum class Signal : std::size_t { P_la, V_la, P_lv, V_lv, P_sas, P_pas, P_pvn };
inline constexpr std::size_t kSignalCount = 7;
inline constexpr std::array<Index, kSignalCount> kSignalIndex = {
    Index::P_la, Index::V_la, Index::P_lv, Index::V_lv, Index::P_sas, Index::P_pas, Index::P_pvn};

/// Everything measured over one beat.
struct BeatMeasurements {
  double onset_s = 0;
  double rr_s = 0;
  LeftHeartSnapshot end_systole;   ///< aortic valve closure
  LeftHeartSnapshot end_diastole;  ///< mitral valve closure
  bool has_end_systole = false;
  bool has_end_diastole = false;
  double P_lv_max_mmHg = 0, P_lv_min_mmHg = 0;
  double P_sas_max_mmHg = 0, P_sas_min_mmHg = 0;
  double P_pas_max_mmHg = 0, P_pas_min_mmHg = 0;
  double integral_P_lv_dV_mmHg_ml = 0;             ///< int P_lv dV_lv over the beat
  std::array<double, kSignalCount> integral_x{};   ///< int x dt over the beat
  std::array<double, kSignalCount> integral_x2{};  ///< int x^2 dt over the beat
};

/// Per-beat values of all 29 indexes. For temporal indexes the value is the beat mean
/// of the signal (int x dt / RR), which is what beats.csv reports.
using BeatIndexes = std::array<double, kIndexCount>;

BeatIndexes compute_beat_indexes(const BeatMeasurements& m, double V0_lv_ml);

/// Elastic potential energy PE [mmHg ml] of the PVA model (docs/model.md section 10.3).
double potential_energy_mmHg_ml(double P_es_mmHg, double V_es_ml, double P_ed_mmHg, double V_ed_ml,
                                double V0_ml);

}  // namespace afsim
