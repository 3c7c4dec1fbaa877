#include "afsim/analysis/index_catalog.hpp"

namespace afsim {

const std::array<IndexInfo, kIndexCount>& index_catalog() {
  using K = IndexKind;
  static const std::array<IndexInfo, kIndexCount> table = {{
      {"P_la", "mmHg", K::temporal, "left atrial pressure"},
      {"P_laes", "mmHg", K::per_beat, "left atrial pressure at end-systole"},
      {"P_laed", "mmHg", K::per_beat, "left atrial pressure at end-diastole"},
      {"V_la", "ml", K::temporal, "left atrial volume"},
      {"V_laes", "ml", K::per_beat, "left atrial volume at end-systole"},
      {"V_laed", "ml", K::per_beat, "left atrial volume at end-diastole"},
      {"P_lv", "mmHg", K::temporal, "left ventricular pressure"},
      {"P_lves", "mmHg", K::per_beat, "left ventricular end-systolic pressure"},
      {"P_lved", "mmHg", K::per_beat, "left ventricular end-diastolic pressure"},
      {"P_lv_max", "mmHg", K::per_beat, "maximum left ventricular pressure of the beat"},
      {"P_lv_min", "mmHg", K::per_beat, "minimum left ventricular pressure of the beat"},
      {"V_lv", "ml", K::temporal, "left ventricular volume"},
      {"V_lves", "ml", K::per_beat, "left ventricular end-systolic volume"},
      {"V_lved", "ml", K::per_beat, "left ventricular end-diastolic volume"},
      {"P_sas", "mmHg", K::temporal, "systemic arterial (aortic sinus) pressure"},
      {"P_sas_dias", "mmHg", K::per_beat, "diastolic (minimum) systemic arterial pressure"},
      {"P_sas_syst", "mmHg", K::per_beat, "systolic (maximum) systemic arterial pressure"},
      {"P_pas", "mmHg", K::temporal, "pulmonary arterial (sinus) pressure"},
      {"P_pas_dias", "mmHg", K::per_beat, "diastolic (minimum) pulmonary arterial pressure"},
      {"P_pas_syst", "mmHg", K::per_beat, "systolic (maximum) pulmonary arterial pressure"},
      {"P_pvn", "mmHg", K::temporal, "pulmonary venous pressure"},
      {"SV", "ml", K::per_beat, "stroke volume V_lved - V_lves"},
      {"EF", "%", K::per_beat, "ejection fraction SV / V_lved x 100"},
      {"SW", "J", K::per_beat, "stroke work, area of the LV pressure-volume loop"},
      {"CO", "l/min", K::per_beat, "cardiac output SV x HR_n"},
      {"RPP", "mmHg/min", K::per_beat, "rate pressure product P_sas_syst x HR_n"},
      {"TTI_min", "mmHg s/min", K::per_beat, "tension time index per minute, 60 x beat-mean P_lv"},
      {"PVA_min", "J/min", K::per_beat, "pressure volume area per minute (PE + SW) x HR_n"},
      {"SW_PVA", "%", K::per_beat, "left ventricular efficiency SW / (PE + SW) x 100"},
  }};
  return table;
}

std::optional<Index> index_from_key(std::string_view key) {
  const auto& t = index_catalog();
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i].key == key) return static_cast<Index>(i);
  return std::nullopt;
}

const char* to_string(IndexKind k) { return k == IndexKind::temporal ? "temporal" : "per_beat"; }

}  // namespace afsim
