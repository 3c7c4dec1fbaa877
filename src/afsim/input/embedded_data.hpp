#pragma once
// Data compiled into the library from the repository's files (see CMakeLists.txt):
// the preset config files and the reference Table 1 of Anselmino et al. 2015.
#include <string_view>
#include <utility>
#include <vector>

namespace afsim::embedded {
/// (name, TOML text) of every preset shipped in presets/.
const std::vector<std::pair<std::string_view, std::string_view>>& presets();
/// data/reference/anselmino2015_table1.csv, verbatim.
std::string_view reference_table1_csv();
}  // namespace afsim::embedded
