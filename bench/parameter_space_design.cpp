// The design of the parameter-space bench (bench/parameter-space.py, docs/reliability.md): a
// Latin hypercube over the schema's admissible range of every numeric key of a preset.
//
//   parameter_space_design --preset anselmino2015-af --cases 500 --seed 2026 --box box.csv
//
// prints the design as CSV (a column per key, the values as design text) and writes the
// sampling box (key, unit, schema range, preset value, sampled low/high, scale) to --box. The
// box is the schema's range where both ends are finite; an infinite end is replaced by a factor
// 10 beyond the preset's value p: [0, inf) is sampled linearly over [0, 10 p], (0, inf)
// log-uniformly over [p/10, 10 p], (-inf, inf) linearly over [p - 10 |p|, p + 10 |p|]. The one
// integer key sampled (solver.max_steps_per_beat, [100, 1e9]) is log-uniform and rounded.
// simulation.beats, transient_beats and the seed are the bench's, not sampled. Two relations
// that validation checks are built into the design, or they would refuse nearly every case:
// each valve's theta_min_deg and theta_max_deg are the smaller and the larger of the pair's two
// draws (both sampled over (0, 90); four independent pairs leave 1 case in 16), and
// rhythm.rr_min_s is its draw's fraction of [0, min(2 s, 60/hr_bpm)) (it must be below the mean
// RR; over [0, 2) two cases in three are refused).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "afsim/input/config_loader.hpp"
#include "afsim/model/parameter_schema.hpp"
#include "afsim/sweep/design.hpp"

namespace {

struct Axis {
  std::string key, unit;
  afsim::Range range;
  double preset = 0;
  double lo = 0, hi = 0;
  bool log = false, integer = false;
};

struct Collect : afsim::SchemaVisitor {
  std::vector<Axis>* axes;
  template <class F>
  void number(std::string_view pre, std::string_view name, F& field, std::string_view unit,
              const afsim::Range& r) {
    axes->push_back({std::string(pre) + "." + std::string(name), std::string(unit), r,
                     static_cast<double>(field)});
  }
  template <class F>
  void integer(std::string_view pre, std::string_view name, F& field, std::string_view unit,
               const afsim::Range& r) {
    const std::string key = std::string(pre) + "." + std::string(name);
    if (key != "solver.max_steps_per_beat") return;
    Axis a{key, std::string(unit), r, static_cast<double>(field)};
    a.integer = true;
    axes->push_back(a);
  }
};

void choose_box(Axis& a) {
  const double p = a.preset, inf = std::numeric_limits<double>::infinity();
  const double mag = p != 0 ? std::fabs(p) : 1.0;
  if (a.integer) {
    a.lo = a.range.min, a.hi = a.range.max, a.log = true;
  } else if (std::isfinite(a.range.min) && std::isfinite(a.range.max)) {
    a.lo = a.range.min, a.hi = a.range.max;
  } else if (a.range.min == 0 && a.range.max == inf && a.range.min_exclusive) {
    a.lo = mag / 10, a.hi = mag * 10, a.log = true;
  } else if (std::isfinite(a.range.min) && a.range.max == inf) {
    a.lo = a.range.min, a.hi = a.range.min + 10 * mag;
  } else {
    a.lo = p - 10 * mag, a.hi = p + 10 * mag;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Latin hypercube over the schema's range of every numeric key"};
  std::string preset = "anselmino2015-af", box_file;
  std::int64_t cases = 500;
  std::uint64_t seed = 2026;
  app.add_option("--preset", preset, "Base preset");
  app.add_option("--cases", cases, "Number of cases")->check(CLI::Range(1, 1000000));
  app.add_option("--seed", seed, "Design seed");
  app.add_option("--box", box_file, "Write the sampling box as CSV to this file");
  CLI11_PARSE(app, argc, argv);

  afsim::ConfigRequest request;
  request.preset = preset;
  afsim::Parameters p = afsim::load_parameters(request);
  std::vector<Axis> axes;
  Collect c;
  c.axes = &axes;
  afsim::visit_parameters(p, c);
  for (auto& a : axes) choose_box(a);

  if (!box_file.empty()) {
    std::ofstream box(box_file);
    box << "key,unit,schema_range,preset,low,high,scale\n";
    for (const auto& a : axes)
      box << a.key << ',' << a.unit << ",\"" << afsim::describe_range(a.range, a.unit) << "\","
          << a.preset << ',' << a.lo << ',' << a.hi << ',' << (a.log ? "log" : "linear") << '\n';
  }

  const auto n = static_cast<std::size_t>(cases);
  const afsim::LatinHypercube h = afsim::latin_hypercube(n, axes.size(), seed);
  for (std::size_t j = 0; j < axes.size(); ++j) std::cout << (j ? "," : "") << axes[j].key;
  std::cout << '\n';
  auto value = [&](std::size_t i, std::size_t j) {
    const auto& a = axes[j];
    const double u = h.unit(i, j);
    return a.log ? std::exp(std::log(a.lo) + u * (std::log(a.hi) - std::log(a.lo)))
                 : a.lo + u * (a.hi - a.lo);
  };
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<double> row(axes.size());
    for (std::size_t j = 0; j < axes.size(); ++j) row[j] = value(i, j);
    for (std::size_t j = 0; j < axes.size(); ++j) {
      const std::string& key = axes[j].key;
      const auto suffix = key.rfind(".theta_min_deg");
      if (suffix == std::string::npos || suffix + 14 != key.size()) continue;
      const std::string max_key = key.substr(0, suffix) + ".theta_max_deg";
      for (std::size_t k = 0; k < axes.size(); ++k)
        if (axes[k].key == max_key && row[j] > row[k]) std::swap(row[j], row[k]);
    }
    std::size_t hr = axes.size(), rr_min = axes.size();
    for (std::size_t j = 0; j < axes.size(); ++j) {
      if (axes[j].key == "rhythm.hr_bpm") hr = j;
      if (axes[j].key == "rhythm.rr_min_s") rr_min = j;
    }
    if (hr < axes.size() && rr_min < axes.size())
      row[rr_min] = (row[rr_min] - axes[rr_min].lo) / (axes[rr_min].hi - axes[rr_min].lo) *
                    std::min(axes[rr_min].hi, 60.0 / row[hr]);
    for (std::size_t j = 0; j < axes.size(); ++j) {
      const auto& a = axes[j];
      const double v = row[j];
      std::cout << (j ? "," : "");
      if (a.integer)
        std::cout << static_cast<std::int64_t>(std::llround(v));
      else
        std::cout << afsim::design_value_text(a.key, v);
    }
    std::cout << '\n';
  }
  return 0;
}
