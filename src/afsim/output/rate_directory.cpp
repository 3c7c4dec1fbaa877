#include "afsim/output/rate_directory.hpp"

#include <sstream>

namespace afsim {

std::string heart_rate_dir_name(double hr_bpm) {
  std::ostringstream os;
  os << "hr_" << hr_bpm;
  return os.str();
}

}  // namespace afsim
