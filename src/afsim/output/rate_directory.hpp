#pragma once
// The name of a heart rate's sub-directory in an output directory ("hr_50", "hr_72.5"): the
// study's per-rate runs, compare's af/ and nsr/, and the figures that read them back.
#include <string>

namespace afsim {

/// Name of the per-heart-rate sub-directory ("hr_50", "hr_72.5").
std::string heart_rate_dir_name(double hr_bpm);

}  // namespace afsim
