// Did-you-mean (key_hints.hpp): the key, preset or quoting a bad name or value most likely meant.
#include "afsim/input/key_hints.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <vector>

#include "afsim/input/config_loader.hpp"
#include "afsim/input/embedded_data.hpp"
#include "afsim/input/schema_keys.hpp"

namespace afsim {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string printable_in_message(std::string_view text) {
  std::string out;
  for (const char c : text) {
    if (const auto u = static_cast<unsigned char>(c); (u < 0x20 && c != '\t') || u == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02X", static_cast<unsigned>(u));
      out += buf;
    } else {
      out += c;
    }
  }
  return out;
}

namespace {

std::string_view leaf_of(std::string_view key) {
  const auto dot = key.rfind('.');
  return dot == std::string_view::npos ? key : key.substr(dot + 1);
}

}  // namespace

/// A key with the same last name in another section first (hr_bpm under [heart.lv] is
/// rhythm.hr_bpm), else the nearest by edit distance.
std::string closest_parameter_key(std::string_view key) {
  std::string best;
  std::size_t best_d = std::string::npos;
  bool best_same_leaf = false;
  for (const auto& k : parameter_keys()) {
    const bool same_leaf = leaf_of(k) == leaf_of(key);
    const std::size_t d = edit_distance(key, k);
    if ((same_leaf && !best_same_leaf) || (same_leaf == best_same_leaf && d < best_d))
      best_d = d, best = k, best_same_leaf = same_leaf;
  }
  return best;
}

namespace config {

std::string closest_preset(std::string_view name) {
  std::string best;
  std::size_t best_d = std::string::npos;
  for (const auto& [n, text] : embedded::presets())
    if (const std::size_t d = edit_distance(name, n); d < best_d) best_d = d, best = n;
  return best;
}

std::string unquoted_string_hint(std::string_view line, const std::string& section,
                                 bool set_option) {
  const auto eq = line.find('=');
  if (eq == std::string_view::npos) return {};
  const auto trim = [](std::string_view s) {
    const auto b = s.find_first_not_of(" \t");
    if (b == std::string_view::npos) return std::string_view{};
    const auto e = s.find_last_not_of(" \t\r");
    return s.substr(b, e - b + 1);
  };
  const std::string_view key = trim(line.substr(0, eq));
  std::string_view value = trim(line.substr(eq + 1));
  if (const auto hash = value.find('#'); hash != std::string_view::npos)
    value = trim(value.substr(0, hash));
  if (key.empty() || value.empty()) return {};
  if (!is_string_key(section.empty() ? std::string(key) : section + "." + std::string(key)))
    return {};
  for (const char c : value)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'))
      return {};
  const std::string fixed =
      std::string(key) + (set_option ? "=" : " = ") + "\"" + std::string(value) + "\"";
  return set_option ? "a string value needs quotes: --set '" + fixed + "'"
                    : "a string value needs quotes: " + fixed;
}

}  // namespace config

}  // namespace afsim
