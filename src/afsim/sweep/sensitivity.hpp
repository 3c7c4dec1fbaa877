#pragma once
// Global sensitivity of the model (afsim sensitivity, docs/sweeps.md "Sensitivity"): the
// Saltelli design of sobol.hpp run as a sweep (so it runs on threads or MPI ranks and resumes
// like one), then first-order and total Sobol indices, with bootstrap confidence intervals, of
// the mean of every index (one output per index of the catalog) with respect to each range.
//
// Outputs beside the sweep's (design.csv, cases/, cases.csv, manifest.json):
//   sobol.csv   output,unit,parameter,S1,S1_lo,S1_hi,ST,ST_lo,ST_hi,variance,n_used
//   sobol.md    the same as Markdown tables, one per output, under a line saying how many
//               runs failed and how many base samples that left out (and the first failure's
//               message)
//   figures/sobol.png, .svg (+ .gp, sobol_<output>.dat): bars of S1 and ST with their
//               intervals for the chosen outputs (figures/sobol_figure.hpp, gnuplot; drawn
//               by app/sensitivity_command.cpp)
// A run that failed (a solver failure, no valid beat) drops its base sample from every index;
// when fewer than two base samples are left there is no estimate (SensitivityDrops::no_estimate)
// and the command writes no Sobol table.
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "afsim/sweep/design.hpp"
#include "afsim/sweep/sobol.hpp"
#include "afsim/sweep/sweep_runner.hpp"

namespace afsim {

struct SensitivitySpec {
  std::vector<SobolRange> ranges;
  std::size_t n = 64;      ///< base samples N: N (d + 2) runs
  std::uint64_t seed = 1;  ///< of the sampling and of the bootstrap
  std::size_t resamples = 1000;
  double confidence = 0.95;
};

/// The Saltelli points as a design (columns: the range keys).
Design sensitivity_design(const SensitivitySpec& spec);
/// The spec as the manifest's design origin and back (for --resume).
nlohmann::json sensitivity_origin(const SensitivitySpec& spec);
SensitivitySpec sensitivity_spec_from_origin(const nlohmann::json& origin);

struct SensitivityRow {
  std::string output;  ///< index key
  std::string unit;
  SobolIndices indices;
};

/// Indices of the mean of every catalog index (records in design order; failed cases are NaN).
std::vector<SensitivityRow> sensitivity_table(const SensitivitySpec& spec,
                                              const std::vector<CaseRecord>& records);

/// What the indices leave out: a failed run drops its whole base sample (its d + 2 runs).
struct SensitivityDrops {
  std::size_t runs = 0;                  ///< N (d + 2)
  std::size_t failed_runs = 0;           ///< cases with status "failed"
  std::size_t base_samples = 0;          ///< N
  std::size_t base_samples_dropped = 0;  ///< base samples with at least one failed run
  std::size_t first_failed_case = 0;     ///< 1-based case number of the first failure (0: none)
  std::string first_message;             ///< its message (why it failed)
  std::size_t base_samples_used() const { return base_samples - base_samples_dropped; }
  /// Too few base samples left for an estimate (fewer than 2).
  bool no_estimate() const { return base_samples_used() < 2; }
  /// "3 of 24 runs failed (the first, case 5: <message>): 2 of the 6 base samples left out,
  /// the indices use 4"; "" when no run failed.
  std::string summary() const;
};
SensitivityDrops sensitivity_drops(const SensitivitySpec& spec,
                                   const std::vector<CaseRecord>& records);

/// Throws ConfigError "--figure: no index 'X' (the indexes: ...)" unless every name is an index
/// of the catalog (checked before anything runs).
void check_sensitivity_figure_outputs(const std::vector<std::string>& figure_outputs);

std::string sensitivity_csv(const SensitivitySpec& spec, const std::vector<SensitivityRow>& rows);
std::string sensitivity_markdown(const SensitivitySpec& spec,
                                 const std::vector<SensitivityRow>& rows,
                                 const SensitivityDrops& drops = {});

/// Writes sobol.csv and sobol.md (the figure, figures/sobol_figure.hpp, is drawn by the caller:
/// figures/ and sweep/ stand side by side, and `afsim sensitivity` joins them).
void write_sensitivity_outputs(const std::filesystem::path& out, const SensitivitySpec& spec,
                               const std::vector<SensitivityRow>& rows,
                               const SensitivityDrops& drops = {});

}  // namespace afsim
