#pragma once
// What `afsim calibrate` and `afsim.calibrate` warn about (docs/calibration.md), one text per
// warning, without the "afsim: warning: " of the command: the CLI prints them on stderr, the
// Python module raises them as UserWarnings, in the same words.
#include <optional>
#include <string>
#include <vector>

#include "afsim/calibration/calibration_file.hpp"
#include "afsim/calibration/multistart.hpp"

namespace afsim {

/// Before the fit: the base's integration method runs looser than its validated tolerances
/// (solver/validated_tolerances.hpp), which every evaluation then inherits.
std::optional<std::string> calibration_tolerance_warning(const CalibrationFile& file);

/// After the fit, in this order: every failed start, a best start that did not converge,
/// parameters the targets do not identify (naming the weakest direction), and every parameter
/// at a bound.
std::vector<std::string> calibration_warnings(const CalibrationFile& file,
                                              const MultistartResult& result);

}  // namespace afsim
