#pragma once
// cases.csv of a sweep (docs/sweeps.md): one row per case in design order, built only from the
// case records, so a threaded, an MPI and a resumed run of the same design and seeds write the
// same bytes.
//
//   case,<design columns>,<key>_mean[<unit>],<key>_sd[<unit>] (the 29 indexes, catalog order,
//   e.g. SV_mean[ml],SV_sd[ml],TTI_min_mean[mmHg s/min]),status,message
//
// The unit in brackets is the catalog's (as summary.json "unit" and sobol.csv), the naming of
// the figures' .dat columns (SV_mean[ml]): the key and statistic read back as the text before
// '['. case is the 1-based case number; the inputs are the design's cells verbatim; numbers are the
// shortest text that reads back to the same double (std::to_chars), "nan" when not finite, and
// empty for a failed case; status is "ok" or "failed"; message (RFC 4180 quoted when it holds a
// comma or a quote) says why a case failed.
#include <string>
#include <vector>

#include "afsim/sweep/design.hpp"
#include "afsim/sweep/sweep_runner.hpp"

namespace afsim {

std::string cases_csv(const Design& d, const std::vector<CaseRecord>& records);

/// Shortest round-trip text of v ("nan" if not finite).
std::string shortest_number(double v);

}  // namespace afsim
