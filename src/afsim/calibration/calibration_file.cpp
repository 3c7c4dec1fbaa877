#include "afsim/calibration/calibration_file.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <utility>

#include "afsim/model/parameter_schema.hpp"

namespace afsim {

const char* to_string(ParameterScale s) { return s == ParameterScale::log ? "log" : "linear"; }
const char* to_string(TargetStatistic s) { return s == TargetStatistic::sd ? "sd" : "mean"; }

std::vector<std::optional<double>> CalibrationFile::rates() const {
  if (hr_bpm.empty()) return {std::nullopt};
  return {hr_bpm.begin(), hr_bpm.end()};
}

namespace {

/// What the schema says about one key: whether it is a real number, its unit, range and value.
struct KeyInfo {
  std::string key;
  bool found = false;
  bool is_number = false;
  std::string unit;
  Range range;
  double value = 0;

  void number(std::string_view s, std::string_view n, const double& f, std::string_view u,
              const Range& r) {
    if (!matches(s, n)) return;
    is_number = true;
    unit = std::string(u);
    range = r;
    value = f;
  }
  void integer(std::string_view s, std::string_view n, const std::int64_t&, std::string_view,
               const Range&) {
    matches(s, n);
  }
  void seed(std::string_view s, std::string_view n, const std::uint64_t&) { matches(s, n); }
  void flag(std::string_view s, std::string_view n, const bool&) { matches(s, n); }
  template <class E, class T>
  void choice(std::string_view s, std::string_view n, const E&, const T&) {
    matches(s, n);
  }
  void text(std::string_view s, std::string_view n, const std::string&, TextKind) { matches(s, n); }
  bool matches(std::string_view s, std::string_view n) {
    if (key.size() != s.size() + 1 + n.size() || !key.starts_with(s) || key[s.size()] != '.' ||
        !key.ends_with(n))
      return false;
    found = true;
    return true;
  }
};

KeyInfo key_info(const Parameters& p, const std::string& key) {
  KeyInfo info;
  info.key = key;
  visit_parameters(p, info);
  return info;
}

std::string nearest(std::string_view name, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::string::npos;
  for (const auto& c : candidates)
    if (const std::size_t d = edit_distance(name, c); d < best_d) best_d = d, best = c;
  return best;
}

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    default:
      return "a date or time";
  }
}

std::string format_number(double x) {
  std::ostringstream os;
  os << x;
  return os.str();
}

/// Reads one file's tables, each error "SOURCE:LINE: ...".
struct Reader {
  std::string source;

  std::string where(const toml::node& n) const {
    const auto line = n.source().begin.line;
    return line > 0 ? source + ":" + std::to_string(line) : source;
  }
  [[noreturn]] void fail(const toml::node& n, const std::string& message) const {
    throw CalibrationError(where(n) + ": " + message);
  }
  /// Unknown keys of `t` (`what`: "the file", "[fit]", "[[parameter]]") with the nearest known.
  void check_keys(const toml::table& t, const std::vector<std::string>& known,
                  const std::string& what) const {
    for (auto&& [k, node] : t) {
      const std::string key(k.str());
      if (std::find(known.begin(), known.end(), key) == known.end())
        fail(node, "unknown key '" + key + "' in " + what + " (did you mean '" +
                       nearest(key, known) + "'?)");
    }
  }
  double number(const toml::node& n, const std::string& name) const {
    if (auto d = n.value_exact<double>()) {
      if (!std::isfinite(*d)) fail(n, "'" + name + "' must be a finite number");
      return *d;
    }
    if (auto i = n.value_exact<std::int64_t>()) return static_cast<double>(*i);
    fail(n, "'" + name + "' must be a number, got " + type_name(n));
  }
  std::int64_t integer(const toml::node& n, const std::string& name) const {
    if (auto i = n.value_exact<std::int64_t>()) return *i;
    fail(n, "'" + name + "' must be an integer, got " + type_name(n));
  }
  std::string text(const toml::node& n, const std::string& name) const {
    if (auto s = n.value_exact<std::string>()) return *s;
    fail(n, "'" + name + "' must be a string, got " + type_name(n));
  }
  const toml::node& required(const toml::table& t, const std::string& key,
                             const toml::node& table_node, const std::string& what) const {
    const toml::node* n = t.get(key);
    if (!n) fail(table_node, what + " needs '" + key + "'");
    return *n;
  }
  /// The [[name]] tables of the file (an array of tables), each with its node for messages.
  std::vector<const toml::table*> tables(const toml::table& root, const std::string& name) const {
    std::vector<const toml::table*> out;
    const toml::node* n = root.get(name);
    if (!n) return out;
    const toml::array* a = n->as_array();
    if (!a) fail(*n, "'" + name + "' must be tables [[" + name + "]], got " + type_name(*n));
    for (const auto& e : *a) {
      const toml::table* t = e.as_table();
      if (!t) fail(e, "'" + name + "' must be tables [[" + name + "]], got " + type_name(e));
      out.push_back(t);
    }
    return out;
  }
};

bool is_preset(const std::string& name) {
  const auto names = preset_names();
  return std::find(names.begin(), names.end(), name) != names.end();
}

/// load_parameters, its ConfigError as a CalibrationError. A message that names a line of this
/// file (the origin of a typed override) stays as it is; any other (a relation between values,
/// or an error of the base's own file) is prefixed with `where` ("FILE:LINE: ").
Parameters load(const ConfigRequest& request, const std::string& source, const std::string& where) {
  const auto rethrow = [&](const std::string& message) {
    if (message.starts_with(source + ":")) throw CalibrationError(message);
    throw CalibrationError(where + message);
  };
  try {
    return load_parameters(request);
  } catch (const ConfigError& e) {
    rethrow(e.what());
  } catch (const std::runtime_error& e) {  // an RR file of the base (RrFileError)
    rethrow(e.what());
  }
  throw CalibrationError(where + "cannot load the parameters");  // not reached
}

void read_fit_settings(const Reader& r, const toml::node& node, FitSettings& fit) {
  const toml::table* t = node.as_table();
  if (!t) r.fail(node, "'fit' must be a table [fit], got " + type_name(node));
  r.check_keys(*t, {"max_iterations", "step", "function_tolerance", "parameter_tolerance"},
               "[fit]");
  if (const toml::node* n = t->get("max_iterations")) {
    const auto v = r.integer(*n, "max_iterations");
    if (v < 1 || v > 100000) r.fail(*n, "'max_iterations' must be in [1, 100000]");
    fit.max_iterations = static_cast<int>(v);
  }
  if (const toml::node* n = t->get("step")) {
    fit.step = r.number(*n, "step");
    if (!(fit.step > 0 && fit.step <= 0.5))
      r.fail(*n, "'step' = " + format_number(fit.step) +
                     " must be in (0, 0.5] (a fraction of each parameter's range)");
  }
  const auto tolerance = [&](const char* name, double& field) {
    if (const toml::node* n = t->get(name)) {
      field = r.number(*n, name);
      if (!(field > 0 && field < 1)) r.fail(*n, "'" + std::string(name) + "' must be in (0, 1)");
    }
  };
  tolerance("function_tolerance", fit.function_tolerance);
  tolerance("parameter_tolerance", fit.parameter_tolerance);
}

CalibrationParameter read_parameter(const Reader& r, const toml::table& t, const Parameters& base) {
  r.check_keys(t, {"key", "lower", "upper", "scale", "start"}, "[[parameter]]");
  CalibrationParameter c;
  c.origin = r.where(t);
  const toml::node& key_node = r.required(t, "key", t, "[[parameter]]");
  c.key = r.text(key_node, "key");
  const KeyInfo info = key_info(base, c.key);
  if (!info.found)
    r.fail(key_node,
           "unknown key '" + c.key + "' (did you mean '" + closest_parameter_key(c.key) + "'?)");
  if (!info.is_number)
    r.fail(key_node, "key '" + c.key + "' is not a real number (only real-valued keys of " +
                         "`afsim params` can be fitted)");
  const toml::node& lower_node = r.required(t, "lower", t, "[[parameter]] '" + c.key + "'");
  const toml::node& upper_node = r.required(t, "upper", t, "[[parameter]] '" + c.key + "'");
  c.lower = r.number(lower_node, "lower");
  c.upper = r.number(upper_node, "upper");
  const auto check_range = [&](const toml::node& n, const char* name, double x) {
    if (!info.range.contains(x))
      r.fail(n, std::string("'") + name + "' = " + format_number(x) + " is outside the range of '" +
                    c.key + "': must be " + describe_range(info.range, info.unit));
  };
  check_range(lower_node, "lower", c.lower);
  check_range(upper_node, "upper", c.upper);
  if (!(c.lower < c.upper))
    r.fail(upper_node, "'upper' = " + format_number(c.upper) +
                           " must be greater than 'lower' = " + format_number(c.lower));
  if (const toml::node* n = t.get("scale")) {
    const std::string s = r.text(*n, "scale");
    if (s == "log")
      c.scale = ParameterScale::log;
    else if (s != "linear")
      r.fail(*n, "'scale' = \"" + s + "\" is not one of linear, log");
    if (c.scale == ParameterScale::log && !(c.lower > 0))
      r.fail(lower_node,
             "'lower' = " + format_number(c.lower) + " must be > 0 with scale = \"log\"");
  }
  c.start = info.value;
  const toml::node* start_node = t.get("start");
  if (start_node) c.start = r.number(*start_node, "start");
  if (!(c.start >= c.lower && c.start <= c.upper)) {
    if (start_node)
      r.fail(*start_node, "'start' = " + format_number(c.start) + " is outside [lower, upper] = [" +
                              format_number(c.lower) + ", " + format_number(c.upper) + "]");
    r.fail(t, "the base's value of '" + c.key + "', " + format_number(c.start) +
                  ", is outside [lower, upper] = [" + format_number(c.lower) + ", " +
                  format_number(c.upper) + "]: give 'start'");
  }
  return c;
}

CalibrationTarget read_target(const Reader& r, const toml::table& t,
                              const std::vector<double>& rates) {
  r.check_keys(t, {"index", "statistic", "value", "sd", "hr_bpm"}, "[[target]]");
  CalibrationTarget c;
  c.origin = r.where(t);
  const toml::node& index_node = r.required(t, "index", t, "[[target]]");
  const std::string name = r.text(index_node, "index");
  const auto index = index_from_key(name);
  if (!index) {
    std::vector<std::string> keys;
    for (const auto& info : index_catalog()) keys.emplace_back(info.key);
    r.fail(index_node, "unknown index '" + name + "' (did you mean '" + nearest(name, keys) +
                           "'? the indexes are the columns of beats.csv, docs/model.md)");
  }
  c.index = *index;
  if (const toml::node* n = t.get("statistic")) {
    const std::string s = r.text(*n, "statistic");
    if (s == "sd")
      c.statistic = TargetStatistic::sd;
    else if (s != "mean")
      r.fail(*n, "'statistic' = \"" + s + "\" is not one of mean, sd");
  }
  c.value = r.number(r.required(t, "value", t, "[[target]] '" + name + "'"), "value");
  const toml::node& sd_node = r.required(t, "sd", t, "[[target]] '" + name + "'");
  c.sd = r.number(sd_node, "sd");
  if (!(c.sd > 0))
    r.fail(sd_node, "'sd' = " + format_number(c.sd) + " must be > 0 (the measurement's " +
                        "uncertainty, in " + std::string(index_info(c.index).unit) + ")");
  const toml::node* rate_node = t.get("hr_bpm");
  if (rates.empty()) {
    if (rate_node)
      r.fail(*rate_node, "'hr_bpm' of a target needs the file's hr_bpm list (without it every " +
                             std::string("target refers to the base's rhythm)"));
    return c;
  }
  if (!rate_node) {
    if (rates.size() > 1)
      r.fail(t, "[[target]] '" + name + "' needs 'hr_bpm': the file lists " +
                    std::to_string(rates.size()) + " rates");
    return c;
  }
  const double hr = r.number(*rate_node, "hr_bpm");
  const auto it = std::find(rates.begin(), rates.end(), hr);
  if (it == rates.end()) {
    std::string list;
    for (const double x : rates) list += (list.empty() ? "" : ", ") + format_number(x);
    r.fail(*rate_node,
           "'hr_bpm' = " + format_number(hr) + " is not one of the file's hr_bpm (" + list + ")");
  }
  c.rate = static_cast<std::size_t>(it - rates.begin());
  return c;
}

}  // namespace

CalibrationFile load_calibration_text(std::string_view text, std::string_view source_name,
                                      const std::filesystem::path& directory) {
  const Reader r{std::string(source_name)};
  toml::table root;
  try {
    root = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    std::string where = r.source;
    if (e.source().begin.line > 0) where += ":" + std::to_string(e.source().begin.line);
    throw CalibrationError(where + ": TOML syntax error: " + std::string(e.description()));
  }
  r.check_keys(root, {"base", "beats", "seed", "hr_bpm", "fit", "parameter", "target"}, "the file");

  CalibrationFile f;
  f.source = std::filesystem::path(source_name);
  const toml::node* base_node = root.get("base");
  if (!base_node) throw CalibrationError(r.source + ": missing 'base' (a preset name or a file)");
  f.base_name = r.text(*base_node, "base");
  const std::string base_where = r.where(*base_node) + ": base '" + f.base_name + "': ";
  if (is_preset(f.base_name)) {
    f.base.preset = f.base_name;
  } else if (f.base_name.ends_with(".toml") || f.base_name.find('/') != std::string::npos) {
    std::filesystem::path file(f.base_name);
    if (file.is_relative()) file = directory / file;
    if (!std::filesystem::is_regular_file(file))
      r.fail(*base_node, "base config file '" + file.string() + "' not found");
    f.base.file = file;
  } else {
    std::vector<std::string> names = preset_names();
    r.fail(*base_node, "base '" + f.base_name + "' is neither a preset (did you mean '" +
                           nearest(f.base_name, names) + "'?) nor a config file (*.toml)");
  }
  // The base alone: its own errors, prefixed with the base's line here.
  load(f.base, "\n", base_where);

  if (const toml::node* n = root.get("beats"))
    f.base.overrides.emplace_back("simulation.beats", r.integer(*n, "beats"), r.where(*n));
  if (const toml::node* n = root.get("seed"))
    f.base.overrides.emplace_back("simulation.seed", r.integer(*n, "seed"), r.where(*n));
  f.base_parameters = load(f.base, r.source, r.where(*base_node) + ": ");

  if (const toml::node* n = root.get("hr_bpm")) {
    const auto add_rate = [&](const toml::node& e) {
      const double hr = r.number(e, "hr_bpm");
      if (std::find(f.hr_bpm.begin(), f.hr_bpm.end(), hr) != f.hr_bpm.end())
        r.fail(e, "'hr_bpm' lists " + format_number(hr) + " twice");
      ConfigRequest at_rate = f.base;
      at_rate.overrides.emplace_back("rhythm.hr_bpm", hr, r.where(e));
      load(at_rate, r.source, r.where(e) + ": ");  // the rate's range, and the AF law's there
      f.hr_bpm.push_back(hr);
    };
    if (const toml::array* a = n->as_array()) {
      if (a->empty()) r.fail(*n, "'hr_bpm' is empty (omit it to use the base's rhythm)");
      for (const auto& e : *a) add_rate(e);
    } else {
      add_rate(*n);
    }
    if (f.base_parameters.rhythm.kind == RhythmKind::recorded)
      r.fail(*n, "'hr_bpm' cannot set the rate of the base's recorded rhythm (rhythm.rr_file): " +
                     std::string("omit it"));
  }
  if (const toml::node* n = root.get("fit")) read_fit_settings(r, *n, f.fit);

  std::set<std::string> seen;
  for (const toml::table* t : r.tables(root, "parameter")) {
    f.parameters.push_back(read_parameter(r, *t, f.base_parameters));
    const std::string& key = f.parameters.back().key;
    if (!seen.insert(key).second) r.fail(*t, "key '" + key + "' is fitted twice");
    if (key == "rhythm.hr_bpm" && !f.hr_bpm.empty())
      r.fail(*t, "'rhythm.hr_bpm' is set by the file's hr_bpm list: it cannot also be fitted");
  }
  std::set<std::tuple<std::size_t, int, std::size_t>> seen_targets;
  for (const toml::table* t : r.tables(root, "target")) {
    f.targets.push_back(read_target(r, *t, f.hr_bpm));
    const auto& c = f.targets.back();
    if (!seen_targets
             .insert({static_cast<std::size_t>(c.index), static_cast<int>(c.statistic), c.rate})
             .second)
      r.fail(*t, "the same target (index, statistic, rate) is given twice");
  }
  if (f.parameters.empty())
    throw CalibrationError(r.source + ": no [[parameter]]: name at least one key to fit");
  if (f.targets.empty())
    throw CalibrationError(r.source + ": no [[target]]: give at least one measured index");
  if (f.parameters.size() > f.targets.size()) {
    const auto& extra = f.parameters[f.targets.size()];
    throw CalibrationError(extra.origin + ": " + std::to_string(f.parameters.size()) +
                           " parameters but " + std::to_string(f.targets.size()) +
                           " targets: a fit needs at least as many targets as parameters");
  }
  // The start point at every rate: relations between values (validate_parameters) hold there.
  for (const auto& rate : f.rates()) {
    ConfigRequest at = f.base;
    if (rate) at.overrides.emplace_back("rhythm.hr_bpm", *rate, r.where(*root.get("hr_bpm")));
    for (const auto& c : f.parameters) at.overrides.emplace_back(c.key, c.start, c.origin);
    load(at, r.source, f.parameters.front().origin + ": at the start point: ");
  }
  return f;
}

CalibrationFile load_calibration_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CalibrationError(path.string() + ": cannot read the calibration file");
  std::ostringstream os;
  os << in.rdbuf();
  return load_calibration_text(os.str(), path.string(), path.parent_path());
}

}  // namespace afsim
