#pragma once
// The named choices of the configuration: each enum of Parameters beside the table of its names
// (the values its key accepts; the schema, parameter_schema.hpp, validates and prints them from
// here, and the CLI lists them). A new choice (a valve law, a rhythm, an integrator) is one
// enumerator and one table entry here, nothing else in the model layer.
#include <array>
#include <cstddef>
#include <string_view>
#include <utility>

namespace afsim {

template <class E, std::size_t N>
using ChoiceTable = std::array<std::pair<std::string_view, E>, N>;
/// A ChoiceTable whose size is that of its list (so an entry cannot be left empty).
template <class E, std::size_t N>
constexpr ChoiceTable<E, N> choices(const std::pair<std::string_view, E> (&entries)[N]) {
  return std::to_array(entries);
}

/// valves.model: the law of all four valves (model/valve.hpp).
enum class ValveModel { dynamic, ideal };
inline constexpr auto kValveModels =
    choices<ValveModel>({{"dynamic", ValveModel::dynamic}, {"ideal", ValveModel::ideal}});

/// activation.systole_scaling: how T_vcp and T_vrp follow RR (rhythm/beat_schedule.hpp).
enum class SystoleScaling { sqrt_rr, linear_rr, fixed };
inline constexpr auto kSystoleScalings =
    choices<SystoleScaling>({{"sqrt_rr", SystoleScaling::sqrt_rr},
                             {"linear_rr", SystoleScaling::linear_rr},
                             {"fixed", SystoleScaling::fixed}});

/// rhythm.kind: the RR generator (rhythm/rr_generator.hpp).
enum class RhythmKind { af, nsr, fixed, recorded };
inline constexpr auto kRhythmKinds = choices<RhythmKind>({{"af", RhythmKind::af},
                                                          {"nsr", RhythmKind::nsr},
                                                          {"fixed", RhythmKind::fixed},
                                                          {"recorded", RhythmKind::recorded}});

/// rhythm.af_law: the law that maps the mean RR and cv of AF to the EMG's parameters
/// (rhythm/af_rr_law.hpp).
enum class AfRrLaw { scarsoglio2014, scarsoglio2014_location, constant_gamma, exponential_share };
inline constexpr auto kAfRrLaws =
    choices<AfRrLaw>({{"scarsoglio2014", AfRrLaw::scarsoglio2014},
                      {"scarsoglio2014_location", AfRrLaw::scarsoglio2014_location},
                      {"constant_gamma", AfRrLaw::constant_gamma},
                      {"exponential_share", AfRrLaw::exponential_share}});

/// rhythm.rr_unit: unit of the values of an RR file.
enum class RrUnit { s, ms };
inline constexpr auto kRrUnits = choices<RrUnit>({{"s", RrUnit::s}, {"ms", RrUnit::ms}});

/// contractility.modulation (rhythm/beat_schedule.hpp, docs/model.md section 8).
enum class ContractilityModulation { none, mean_preserving, absolute };
inline constexpr auto kModulations =
    choices<ContractilityModulation>({{"none", ContractilityModulation::none},
                                      {"mean_preserving", ContractilityModulation::mean_preserving},
                                      {"absolute", ContractilityModulation::absolute}});

/// simulation.closure: what closes a valve for the indexes (analysis/beat_recorder.hpp).
enum class ClosureDefinition { flow, angle };
inline constexpr auto kClosures = choices<ClosureDefinition>(
    {{"flow", ClosureDefinition::flow}, {"angle", ClosureDefinition::angle}});

/// simulation.end_diastole: which end-diastole a beat's end-systole pairs with.
enum class EndDiastolePairing { following, preceding };
inline constexpr auto kEndDiastolePairings = choices<EndDiastolePairing>(
    {{"following", EndDiastolePairing::following}, {"preceding", EndDiastolePairing::preceding}});

/// solver.jacobian: the Newton matrix's Jacobian.
enum class JacobianMethod { analytic, difference_quotient };
inline constexpr auto kJacobianMethods =
    choices<JacobianMethod>({{"analytic", JacobianMethod::analytic},
                             {"difference_quotient", JacobianMethod::difference_quotient}});

/// solver.method: the integration method (solver/; made in simulation/heart_integrator.cpp):
/// CVODES BDF (the reference), Rodas4 and Rodas5P (Rosenbrock), DOPRI5 (explicit, to measure
/// stiffness).
enum class SolverMethod { cvodes, rodas4, rodas5p, dopri5 };
inline constexpr auto kSolverMethods = choices<SolverMethod>({{"cvodes", SolverMethod::cvodes},
                                                              {"rodas4", SolverMethod::rodas4},
                                                              {"rodas5p", SolverMethod::rodas5p},
                                                              {"dopri5", SolverMethod::dopri5}});

/// The name of `value` in `table` ("?" if absent).
template <class E, std::size_t N>
constexpr const char* to_string(E value, const ChoiceTable<E, N>& table) {
  for (const auto& [name, e] : table)
    if (e == value) return name.data();
  return "?";
}
inline const char* to_string(ValveModel v) { return to_string(v, kValveModels); }
inline const char* to_string(SystoleScaling v) { return to_string(v, kSystoleScalings); }
inline const char* to_string(RhythmKind v) { return to_string(v, kRhythmKinds); }
inline const char* to_string(AfRrLaw v) { return to_string(v, kAfRrLaws); }
inline const char* to_string(RrUnit v) { return to_string(v, kRrUnits); }
inline const char* to_string(ContractilityModulation v) { return to_string(v, kModulations); }
inline const char* to_string(ClosureDefinition v) { return to_string(v, kClosures); }
inline const char* to_string(EndDiastolePairing v) { return to_string(v, kEndDiastolePairings); }
inline const char* to_string(JacobianMethod v) { return to_string(v, kJacobianMethods); }
inline const char* to_string(SolverMethod v) { return to_string(v, kSolverMethods); }

}  // namespace afsim
