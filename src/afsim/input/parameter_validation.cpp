// Checking parameter values (parameter_validation.hpp): each key against the schema's type and
// range as flat values become Parameters, then the relations between keys
// (validate_parameters). Every parameter set, loaded or overridden, passes both here.
#include "afsim/input/parameter_validation.hpp"

#include <cmath>
#include <set>
#include <sstream>
#include <type_traits>
#include <variant>

#include "afsim/input/config_loader.hpp"
#include "afsim/input/key_hints.hpp"
#include "afsim/model/parameter_schema.hpp"
#include "afsim/rhythm/af_rr_law.hpp"
#include "afsim/rhythm/rr_series.hpp"

namespace afsim {

namespace config {

namespace {

/// simulation.closure = "auto": leaflet angle with dynamic valves, end of forward flow with
/// ideal valves (which have no angle). Resolved here, so the model only sees flow or angle.
constexpr std::string_view kClosureAuto = "auto";

ClosureDefinition auto_closure(ValveModel model) {
  return model == ValveModel::dynamic ? ClosureDefinition::angle : ClosureDefinition::flow;
}

/// Fills Parameters from the flat map, checking presence, type and range of every key.
struct Loader {
  const FlatConfig& cfg;

  const Value& get(const std::string& key) {
    auto it = cfg.find(key);
    if (it == cfg.end())
      throw ConfigError("missing key '" + key +
                        "' (start the file with base = \"<preset>\" to inherit it, presets: " +
                        join_presets() + ")");
    return it->second;
  }
  void number(std::string_view sec, std::string_view name, double& f, std::string_view unit,
              const Range& r) {
    const std::string key = dotted(sec, name);
    const Value& v = get(key);
    if (!v.is_number())
      throw ConfigError(v.origin + ": key '" + key + "' must be a number (" + std::string(unit) +
                        "), got " + v.type_name());
    const double x = v.as_double();
    if (!std::isfinite(x) || !r.contains(x)) {
      std::ostringstream os;
      os << v.origin << ": key '" << key << "' = " << x << " is out of range: must be "
         << describe_range(r, unit);
      throw ConfigError(os.str());
    }
    f = x;
  }
  void integer(std::string_view sec, std::string_view name, std::int64_t& f, std::string_view unit,
               const Range& r) {
    const std::string key = dotted(sec, name);
    const Value& v = get(key);
    if (!std::holds_alternative<std::int64_t>(v.v))
      throw ConfigError(v.origin + ": key '" + key + "' must be an integer, got " + v.type_name());
    const auto x = std::get<std::int64_t>(v.v);
    if (!r.contains(static_cast<double>(x)))
      throw ConfigError(v.origin + ": key '" + key + "' = " + std::to_string(x) +
                        " is out of range: must be " + describe_range(r, unit));
    f = x;
  }
  void seed(std::string_view sec, std::string_view name, std::uint64_t& f) {
    std::int64_t x = 0;
    integer(sec, name, x, "1", Range::closed(0, 9.2e18));
    f = static_cast<std::uint64_t>(x);
  }
  void flag(std::string_view sec, std::string_view name, bool& f) {
    const std::string key = dotted(sec, name);
    const Value& v = get(key);
    if (!std::holds_alternative<bool>(v.v))
      throw ConfigError(v.origin + ": key '" + key + "' must be true or false, got " +
                        v.type_name());
    f = std::get<bool>(v.v);
  }
  void text(std::string_view sec, std::string_view name, std::string& f, TextKind kind) {
    const std::string key = dotted(sec, name);
    const Value& v = get(key);
    const auto* s = std::get_if<std::string>(&v.v);
    if (!s)
      throw ConfigError(v.origin + ": key '" + key + "' must be a string, got " + v.type_name());
    // Text goes into messages and provenance lines: one line or nothing.
    for (const unsigned char c : *s)
      if (c < 0x20 || c == 0x7f)
        throw ConfigError(v.origin + ": key '" + key +
                          "' must be one line without control characters");
    f = *s;
    if (kind == TextKind::path && !s->empty() && !v.path_resolved) {
      std::filesystem::path path(*s);
      if (path.is_relative()) path = v.directory / path;
      std::error_code ec;
      const std::filesystem::path absolute = std::filesystem::absolute(path, ec);
      f = (ec ? path : absolute).lexically_normal().string();
    }
  }
  /// simulation.closure = "auto" was given: resolved once valves.model is known.
  bool closure_auto = false;

  template <class E, class T>
  void choice(std::string_view sec, std::string_view name, E& f, const T& table) {
    if constexpr (std::is_same_v<E, ClosureDefinition>) {
      // "auto" is a value of the configuration only, never of Parameters (two-valued).
      const auto* s = std::get_if<std::string>(&get(dotted(sec, name)).v);
      if (s && *s == kClosureAuto) {
        closure_auto = true;
        return;
      }
      choose(sec, name, f, table, kClosureAuto);
    } else {
      choose(sec, name, f, table, {});
    }
  }
  /// A choice key: the value must be one of the table's names (`extra`, if not empty, is one
  /// more admissible name handled by the caller, listed in the message).
  template <class E, class T>
  void choose(std::string_view sec, std::string_view name, E& f, const T& table,
              std::string_view extra) {
    const std::string key = dotted(sec, name);
    const Value& v = get(key);
    std::string names;
    for (const auto& [n, e] : table) names += (names.empty() ? "" : ", ") + std::string(n);
    if (!extra.empty()) names += ", " + std::string(extra);
    if (!std::holds_alternative<std::string>(v.v))
      throw ConfigError(v.origin + ": key '" + key + "' must be one of " + names + ", got " +
                        v.type_name());
    for (const auto& [n, e] : table)
      if (n == std::get<std::string>(v.v)) {
        f = e;
        return;
      }
    // The value as the user wrote it, a control character as \xHH (a NUL would cut the
    // message where a sweep's or a calibration's message quotes this one's what()).
    throw ConfigError(v.origin + ": key '" + key + "' = \"" +
                      printable_in_message(std::get<std::string>(v.v)) + "\" is not one of " +
                      names);
  }
};

}  // namespace

Parameters parameters_from_values(const FlatConfig& cfg) {
  const auto keys = parameter_keys();
  const std::set<std::string> known(keys.begin(), keys.end());
  for (const auto& [k, v] : cfg) {
    if (k == "base" || k == "name") continue;
    if (!known.count(k))
      throw ConfigError(v.origin + ": unknown key '" + k + "' (did you mean '" +
                        closest_parameter_key(k) + "'?)");
  }
  Parameters p;
  Loader loader{cfg, false};
  visit_parameters(p, loader);
  if (loader.closure_auto) p.simulation.closure = auto_closure(p.valves.model);
  return p;
}

}  // namespace config

void validate_parameters(const Parameters& p) {
  const std::pair<const char*, const ValveParameters*> valves[] = {
      {"mitral", &p.valves.mitral},
      {"aortic", &p.valves.aortic},
      {"tricuspid", &p.valves.tricuspid},
      {"pulmonary", &p.valves.pulmonary}};
  for (const auto& [name, v] : valves)
    if (!(v->theta_min_deg < v->theta_max_deg))
      throw ConfigError(std::string("valves.") + name + ": theta_min_deg (" +
                        std::to_string(v->theta_min_deg) + ") must be below theta_max_deg (" +
                        std::to_string(v->theta_max_deg) + ")");
  // Only the dynamic law has a leaflet (model/valve.hpp); every other law closes by its flow.
  if (p.valves.model != ValveModel::dynamic && p.simulation.closure == ClosureDefinition::angle)
    throw ConfigError("simulation.closure = \"angle\" needs valves.model = \"dynamic\" (" +
                      std::string(to_string(p.valves.model)) +
                      " valves have no leaflet angle): set simulation.closure = \"auto\" (or " +
                      "\"flow\") with them, e.g. --set 'simulation.closure=\"auto\"'");
  // Only CVODES can use a difference-quotient Jacobian (its Newton iteration converges with an
  // approximate one); a Rosenbrock method's order needs the exact Jacobian, and dopri5 uses none,
  // so for them the key would change nothing (their numbers were bit-identical with it).
  if (p.solver.jacobian == JacobianMethod::difference_quotient &&
      p.solver.method != SolverMethod::cvodes)
    throw ConfigError(
        "solver.jacobian = \"difference_quotient\" is for solver.method = "
        "\"cvodes\" only (" +
        std::string(to_string(p.solver.method)) +
        (p.solver.method == SolverMethod::dopri5 ? " uses no Jacobian"
                                                 : " needs the analytic Jacobian for its order") +
        "): set solver.jacobian = \"analytic\", or solver.method = \"cvodes\"");
  const double mean_rr = 60.0 / p.rhythm.hr_bpm;
  if (p.rhythm.kind == RhythmKind::recorded) {
    if (p.rhythm.rr_file.empty())
      throw ConfigError(
          "rhythm.kind = \"recorded\" needs rhythm.rr_file, a file of RR intervals (afsim run "
          "--rr-file FILE)");
    if (!p.rhythm.recorded)
      throw ConfigError("rhythm.kind = \"recorded\": the intervals of " + p.rhythm.rr_file +
                        " are not loaded (load the parameters with load_parameters)");
    const RrSeriesStatistics& st = p.rhythm.recorded->statistics;
    if (p.simulation.beats != st.count)
      throw ConfigError("simulation.beats = " + std::to_string(p.simulation.beats) +
                        " must be the number of intervals of " + p.rhythm.rr_file + " (" +
                        std::to_string(st.count) + ") with a recorded rhythm");
    if (p.rhythm.hr_bpm != 60.0 / st.mean_s)
      throw ConfigError("rhythm.hr_bpm = " + std::to_string(p.rhythm.hr_bpm) +
                        " must be 60 / mean RR of " + p.rhythm.rr_file + " (" +
                        std::to_string(60.0 / st.mean_s) + ") with a recorded rhythm");
    return;  // rr_min_s bounds random draws only
  }
  if (!p.rhythm.rr_file.empty())
    throw ConfigError(
        "rhythm.rr_file = " + toml_basic_string(p.rhythm.rr_file) +
        " is set, but rhythm.kind = \"" + to_string(p.rhythm.kind) +
        "\": set rhythm.kind = \"recorded\" to play the file back, or rr_file = \"\"");
  if (p.rhythm.kind == RhythmKind::af) {
    std::pair<double, double> range;
    const bool rate_rule = p.rhythm.af_law == AfRrLaw::scarsoglio2014 ||
                           p.rhythm.af_law == AfRrLaw::scarsoglio2014_location;
    try {
      range = af_rr_law_hr_range_bpm(p.rhythm);
    } catch (const std::invalid_argument& e) {
      // A law admissible at no heart rate is a config error like any other.
      throw ConfigError(std::string(rate_rule ? "rhythm.af_cv, af_gamma_slope_per_s2 and "
                                                "af_gamma_intercept_per_s admit no AF heart rate"
                                              : "rhythm.af_cv and the keys of rhythm.af_law "
                                                "admit no AF heart rate") +
                        " (rhythm.af_law = \"" + to_string(p.rhythm.af_law) + "\"): " + e.what() +
                        "; " + kAfAnyRateHint);
    }
    const auto [lo, hi] = range;
    if (!(p.rhythm.hr_bpm > lo && p.rhythm.hr_bpm < hi)) {
      std::ostringstream os;
      os.precision(4);
      os << "rhythm.hr_bpm = " << p.rhythm.hr_bpm
         << " is outside the range where the AF RR distribution exists for af_cv = "
         << p.rhythm.af_cv << " and rhythm.af_law = \"" << to_string(p.rhythm.af_law)
         << "\": must be in (" << lo << ", " << hi << ") bpm; " << kAfAnyRateHint;
      throw ConfigError(os.str());
    }
  }
  if (p.rhythm.rr_min_s >= mean_rr)
    throw ConfigError("rhythm.rr_min_s (" + std::to_string(p.rhythm.rr_min_s) +
                      " s) must be below the mean RR 60/hr_bpm (" + std::to_string(mean_rr) +
                      " s)");
}

}  // namespace afsim
