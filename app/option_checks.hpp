#pragma once
// The value checks of the command-line options, with messages that say what the option takes
// ("--beats: must be a whole number from 1 to 100000000, got '1e3'") where CLI11's own checks
// print its internal bounds (a 309-digit maximum for a non-negative number) or call a value
// that is not a number "not in range".
#include <CLI/CLI.hpp>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>

#include "afsim/input/schema_keys.hpp"

namespace afsim::app {

/// Caps shared by every command that has the option.
inline constexpr int kMaxThreads = 256;  // as the sweep, sensitivity and Python
inline constexpr std::int64_t kMaxTraceBeats = 100000;

/// A number as the help shows it (shortest form: 20, 0.1, 1e-06).
inline std::string to_text(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

/// A whole number (decimal digits, an optional leading minus) in [lo, hi].
inline CLI::Validator whole_number_in(std::int64_t lo, std::int64_t hi) {
  const std::string range = "from " + std::to_string(lo) + " to " + std::to_string(hi);
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        std::int64_t v = 0;
        const char* end = text.data() + text.size();
        const auto [ptr, ec] = std::from_chars(text.data(), end, v);
        if (ec == std::errc::result_out_of_range ||
            (ec == std::errc{} && ptr == end && (v < lo || v > hi)))
          return "must be a whole number " + range + ", got " + text;
        if (ec != std::errc{} || ptr != end || text.empty())
          return "must be a whole number " + range + ", got '" + text + "'";
        return {};
      },
      "INT in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

/// A seed: a whole number from 0 to 2^63 - 1 (the largest TOML integer, simulation.seed).
inline CLI::Validator seed_number() { return whole_number_in(0, INT64_MAX); }

/// A finite number in [lo, hi] (`unit` follows the range in the message: "bpm", "s").
inline CLI::Validator number_in(double lo, double hi, const std::string& unit) {
  std::ostringstream os;
  os << "from " << lo << " to " << hi << (unit.empty() ? "" : " " + unit);
  const std::string range = os.str();
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        double v = 0;
        std::istringstream in(text);
        in >> v;
        if (text.empty() || in.fail() || !in.eof() || !std::isfinite(v))
          return "must be a number " + range + ", got '" + text + "'";
        if (v < lo || v > hi) return "must be a number " + range + ", got " + text;
        return {};
      },
      "NUMBER in [" + to_text(lo) + ", " + to_text(hi) + "]" + (unit.empty() ? "" : " " + unit));
}

/// The closed range of a schema key, for an option that stands for the key (its range lives in
/// the schema only; the loader checks the value again, as the key's).
inline Range closed_range_of(std::string_view key) {
  const Range r = parameter_range(key).range;
  if (r.min_exclusive || r.max_exclusive || !std::isfinite(r.min) || !std::isfinite(r.max))
    throw std::logic_error("option check: the range of " + std::string(key) + " is not closed");
  return r;
}

/// number_in with the range and unit of the schema's number key `key` ("rhythm.hr_bpm").
inline CLI::Validator number_in_range_of(std::string_view key) {
  const Range r = closed_range_of(key);
  return number_in(r.min, r.max, parameter_range(key).unit);
}

/// whole_number_in with the range of the schema's integer key `key` ("simulation.beats").
inline CLI::Validator whole_number_in_range_of(std::string_view key) {
  const Range r = closed_range_of(key);
  return whole_number_in(static_cast<std::int64_t>(r.min), static_cast<std::int64_t>(r.max));
}

}  // namespace afsim::app
