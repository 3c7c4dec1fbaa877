#pragma once
// What drives the heart during one beat, as the rhythm layer hands it to the circulation:
// the ventricular activation window (onset, T_vcp, T_vrp: model/activation.hpp), the LV active
// elastance of this beat (contractility modulation, docs/model.md section 8) and the atrial
// bumps of this and the previous beat (sinus rhythm; passive atria in AF have none).
#include "afsim/model/activation.hpp"

namespace afsim {

struct BeatDrive {
  VentricularTiming ventricle;
  double E_lv_active_mmHg_per_ml = 0;  ///< may vary beat to beat (contractility modulation)
  AtrialBump atrial_previous;          ///< bump of the previous beat (may wrap into this one)
  AtrialBump atrial_current;
};

}  // namespace afsim
