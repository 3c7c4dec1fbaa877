#pragma once
// A heart valve is one of a closed set of laws (docs/model.md section 3), chosen by
// `valves.model` for all four valves:
//   dynamic  DynamicValve (dynamic_valve.hpp): Korakianitis & Shi 2006 leaflet dynamics
//   ideal    IdealValve (ideal_valve.hpp): a square-root orifice without a leaflet
// A third law is a new header with its equations, one more alternative of ValveLaw and one
// more case of make_valve_law here, and its name in model/parameter_choices.hpp (its constants,
// if new, are keys: ARCHITECTURE.md "Add a key"). A law without a leaflet needs nothing else:
// the circulation reaches it through the leaflet_free_* functions below. A law with a state of
// its own (a leaflet) is what DynamicValve is, and the hard stops (leaflet_stops.hpp) switch it.
#include <concepts>
#include <cstdint>
#include <type_traits>
#include <variant>

#include "afsim/model/dynamic_valve.hpp"
#include "afsim/model/ideal_valve.hpp"
#include "afsim/model/parameters.hpp"

namespace afsim {

/// Mode of a leaflet between its hard stops (leaflet_stops.hpp); a valve without a leaflet is
/// always `free` (nothing to switch).
enum class LeafletState : std::uint8_t { free, at_min, at_max };

using ValveLaw = std::variant<DynamicValve, IdealValve>;

inline ValveLaw make_valve_law(const ValveParameters& p, ValveModel model, double delta_mmHg) {
  switch (model) {
    case ValveModel::ideal:
      return IdealValve::from(p, delta_mmHg);
    case ValveModel::dynamic:
      break;
  }
  return DynamicValve::from(p, delta_mmHg);
}

/// The leaflet of a valve law, or null for a law without one.
inline const DynamicValve* leaflet_of(const ValveLaw& law) {
  return std::get_if<DynamicValve>(&law);
}

/// A law without a leaflet (every alternative but DynamicValve) has the shape of IdealValve:
/// flow_ml_per_s(dP), flow_slope(dP) = dQ/d(dP), and the constant angle theta_state_rad its
/// angle state keeps. The circulation reaches such a law only through the three functions
/// below, so a new one needs no case outside this file.
template <class Law>
concept LeafletFreeValve = requires(const Law& v, double dP_mmHg) {
  { v.flow_ml_per_s(dP_mmHg) } -> std::convertible_to<double>;
  { v.flow_slope(dP_mmHg) } -> std::convertible_to<double>;
  { v.theta_state_rad } -> std::convertible_to<double>;
};

namespace detail {
template <class F>
double visit_leaflet_free(const ValveLaw& law, F&& f) {
  return std::visit(
      [&](const auto& v) -> double {
        if constexpr (LeafletFreeValve<std::decay_t<decltype(v)>>)
          return f(v);
        else
          return 0.0;  // a law with a leaflet: Circulation integrates its angle instead
      },
      law);
}
}  // namespace detail

inline double leaflet_free_flow_ml_per_s(const ValveLaw& law, double dP_mmHg) {
  return detail::visit_leaflet_free(law, [&](const auto& v) { return v.flow_ml_per_s(dP_mmHg); });
}
inline double leaflet_free_flow_slope(const ValveLaw& law, double dP_mmHg) {
  return detail::visit_leaflet_free(law, [&](const auto& v) { return v.flow_slope(dP_mmHg); });
}
inline double leaflet_free_angle_rad(const ValveLaw& law) {
  return detail::visit_leaflet_free(law, [](const auto& v) { return v.theta_state_rad; });
}

}  // namespace afsim
