#pragma once
// The loosest tolerances at which each integration method was validated: every mean index of
// a run within 0.1 % of the tight CVODES reference (rtol 1e-7, atol 3e-8) at 50, 75 and 130 bpm
// (docs/model-choices.md "Integration method", BENCHMARKS.md "Session 3: one-step methods";
// the frozen references of tests/regression hold each method to it). A method may run looser,
// but then its numbers are not vouched for: the commands say so (tolerance_warning).
#include <optional>
#include <sstream>
#include <string>

#include "afsim/model/parameter_choices.hpp"
#include "afsim/model/parameters.hpp"

namespace afsim {

struct ValidatedTolerance {
  double rtol;
  double atol;
};

/// Measured with dynamic valves (the presets'): rodas4 passes at 1e-4 (0.04-0.06 %), rodas5p
/// from rtol 2e-5 / atol 1e-5, dopri5 at 1e-6 (1.5 % off in SV at 1e-4: stability-limited in
/// ejection), CVODES at rtol 1e-5 / atol 3e-6 (0.015-0.024 %). With ideal valves (flow closure at
/// the orifice's square-root singularity) P_lves asks for more: rodas4 rtol 1e-5 / atol 1e-6
/// (at most 0.075 %; at 1e-4 it is 0.2-0.3 % off), rodas5p 1e-5 / 3e-6 (0.062 %), dopri5
/// 1e-6 / 3e-7 (0.072 %), CVODES 1e-6 / 3e-7 (0.035 %; 0.107 % at 1e-5 / 3e-6), over 50, 75 and
/// 130 bpm with the AF and KS 2006 presets (docs/model-choices.md, "Ideal valves are harder").
inline ValidatedTolerance validated_tolerance(SolverMethod m, ValveModel valves) {
  const bool ideal = valves == ValveModel::ideal;
  switch (m) {
    case SolverMethod::rodas4:
      return ideal ? ValidatedTolerance{1e-5, 1e-6} : ValidatedTolerance{1e-4, 1e-4};
    case SolverMethod::rodas5p:
      return ideal ? ValidatedTolerance{1e-5, 3e-6} : ValidatedTolerance{2e-5, 1e-5};
    case SolverMethod::dopri5:
      return ideal ? ValidatedTolerance{1e-6, 3e-7} : ValidatedTolerance{1e-6, 1e-6};
    case SolverMethod::cvodes:
      return ideal ? ValidatedTolerance{1e-6, 3e-7} : ValidatedTolerance{1e-5, 3e-6};
  }
  return {0, 0};
}

inline ValidatedTolerance validated_tolerance(const Parameters& p) {
  return validated_tolerance(p.solver.method, p.valves.model);
}

/// A one-line warning when solver.rtol or solver.atol is looser than the method's validated
/// setting for the valve model; nullopt otherwise. The caller adds how to set it in its own
/// terms (the CLI's --set, the Python module's set=).
inline std::optional<std::string> tolerance_warning(const Parameters& p) {
  const SolverParameters& s = p.solver;
  const ValidatedTolerance v = validated_tolerance(p);
  if (s.rtol <= v.rtol && s.atol <= v.atol) return std::nullopt;
  std::ostringstream os;
  os << "solver.method = \"" << to_string(s.method) << "\" runs at rtol " << s.rtol << ", atol "
     << s.atol << ", looser than its validated rtol " << v.rtol << ", atol " << v.atol
     << (p.valves.model == ValveModel::ideal ? " with ideal valves" : "")
     << " (every mean index within 0.1 % of the reference; docs/model-choices.md, \"Integration "
        "method\")";
  return os.str();
}

}  // namespace afsim
