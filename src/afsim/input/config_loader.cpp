#include "afsim/input/config_loader.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <type_traits>
#include <variant>

#include "afsim/input/embedded_data.hpp"
#include "afsim/input/rr_file.hpp"
#include "afsim/model/parameter_schema.hpp"
#include "afsim/rhythm/af_rr_law.hpp"
#include "afsim/rhythm/rr_series.hpp"

namespace afsim {

namespace {

struct Value {
  std::variant<double, std::int64_t, bool, std::string> v;
  std::string origin;  ///< "file:line"
  /// Directory against which a relative path value resolves: the config file's; empty (the
  /// working directory) for presets and overrides.
  std::filesystem::path directory;
  /// Which layer gave the value: 0 the preset (with its base chain), 1 the config file, 2 the
  /// overrides (--set, shortcuts, a sweep's columns: one layer, whatever their order). A rhythm
  /// brings its atria only over an earlier layer's atria.
  int layer = 0;
  bool is_number() const {
    return std::holds_alternative<double>(v) || std::holds_alternative<std::int64_t>(v);
  }
  double as_double() const {
    return std::holds_alternative<double>(v) ? std::get<double>(v)
                                             : static_cast<double>(std::get<std::int64_t>(v));
  }
  std::string type_name() const {
    switch (v.index()) {
      case 0:
        return "a float";
      case 1:
        return "an integer";
      case 2:
        return "a boolean";
      default:
        return "a string";
    }
  }
};
using FlatConfig = std::map<std::string, Value>;

std::string origin_of(const toml::node& n, const std::string& source) {
  const auto& s = n.source();
  return s.begin.line > 0 ? source + ":" + std::to_string(s.begin.line) : source;
}

void flatten(const toml::table& t, const std::string& prefix, const std::string& source,
             const std::filesystem::path& directory, FlatConfig& out) {
  for (auto&& [k, node] : t) {
    const std::string key =
        prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const auto* sub = node.as_table()) {
      flatten(*sub, key, source, directory, out);
      continue;
    }
    Value val;
    val.origin = origin_of(node, source);
    val.directory = directory;
    if (auto d = node.value_exact<double>()) {
      val.v = *d;
    } else if (auto i = node.value_exact<std::int64_t>()) {
      val.v = *i;
    } else if (auto b = node.value_exact<bool>()) {
      val.v = *b;
    } else if (auto s = node.value_exact<std::string>()) {
      val.v = *s;
    } else {
      throw ConfigError(val.origin + ": key '" + key +
                        "' has an unsupported type (arrays, tables in arrays and dates are not "
                        "configuration values)");
    }
    out[key] = std::move(val);
  }
}

bool is_string_key(const std::string& dotted_key);

/// "a string value needs quotes: kind = \"af\"" when `line` is `key = word` with a bare word
/// and the key takes a string (a choice or a path; TOML strings are quoted); empty otherwise.
/// `section`: the [table] the line is in ("" for --set, whose key is dotted).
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

FlatConfig parse_toml(std::string_view text, const std::string& source,
                      const std::filesystem::path& directory = {}) {
  try {
    const toml::table t = toml::parse(text, source);
    FlatConfig out;
    flatten(t, "", source, directory, out);
    return out;
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << source;
    const auto line_no = e.source().begin.line;
    if (line_no > 0) os << ':' << line_no;
    std::string hint;
    if (e.description().find("could not determine value type") != std::string_view::npos &&
        line_no > 0) {
      // The line, and the [section] above it (a config file's tables are not nested deeper
      // than a header line names).
      std::string_view rest = text;
      std::string section;
      for (std::size_t i = 1; i < line_no && !rest.empty(); ++i) {
        const auto nl = rest.find('\n');
        const std::string_view l = rest.substr(0, nl);
        if (const auto b = l.find_first_not_of(" \t");
            b != std::string_view::npos && l[b] == '[' && l.find(']') != std::string_view::npos)
          section = std::string(l.substr(b + 1, l.find(']') - b - 1));
        rest = nl == std::string_view::npos ? std::string_view{} : rest.substr(nl + 1);
      }
      hint = unquoted_string_hint(rest.substr(0, rest.find('\n')), section,
                                  source.starts_with("--set "));
    }
    if (hint.empty())
      os << ": TOML syntax error: " << e.description();
    else
      os << ": " << hint;
    throw ConfigError(os.str());
  }
}

std::optional<std::string_view> preset_text(std::string_view name) {
  for (const auto& [n, text] : embedded::presets())
    if (n == name) return text;
  return std::nullopt;
}

std::string join_presets() {
  std::string s;
  for (const auto& n : preset_names()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

}  // namespace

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

namespace {

std::string_view leaf_of(std::string_view key) {
  const auto dot = key.rfind('.');
  return dot == std::string_view::npos ? key : key.substr(dot + 1);
}

/// The key a misspelt or misplaced `key` most likely meant: a key with the same last name in
/// another section first (hr_bpm under [heart.lv] is rhythm.hr_bpm), else the nearest by edit
/// distance.
std::string closest_key(const std::string& key) {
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

}  // namespace

std::string closest_parameter_key(std::string_view key) { return closest_key(std::string(key)); }

namespace {

std::string closest_preset(std::string_view name) {
  std::string best;
  std::size_t best_d = std::string::npos;
  for (const auto& [n, text] : embedded::presets())
    if (const std::size_t d = edit_distance(name, n); d < best_d) best_d = d, best = n;
  return best;
}

/// Resolves a layer's `base` chain into a flat map (base first, then the layer).
FlatConfig resolve_preset(std::string_view name, int depth = 0) {
  if (depth > 8) throw ConfigError("preset base chain too deep at '" + std::string(name) + "'");
  const auto text = preset_text(name);
  if (!text)
    throw ConfigError("unknown preset '" + std::string(name) + "' (available: " + join_presets() +
                      ")");
  FlatConfig layer = parse_toml(*text, "preset " + std::string(name));
  FlatConfig out;
  if (auto it = layer.find("base"); it != layer.end())
    out = resolve_preset(std::get<std::string>(it->second.v), depth + 1);
  for (auto& [k, v] : layer) out[k] = v;
  return out;
}

}  // namespace

std::string describe_range(const Range& r, std::string_view unit) {
  std::ostringstream os;
  const bool lo = std::isfinite(r.min), hi = std::isfinite(r.max);
  if (lo && hi)
    os << (r.min_exclusive ? "(" : "[") << r.min << ", " << r.max << (r.max_exclusive ? ")" : "]");
  else if (lo)
    os << (r.min_exclusive ? "> " : ">= ") << r.min;
  else if (hi)
    os << (r.max_exclusive ? "< " : "<= ") << r.max;
  else
    os << "any finite number";
  if (!unit.empty() && unit != "1") os << ' ' << unit;
  return os.str();
}

namespace {

/// simulation.closure = "auto": leaflet angle with dynamic valves, end of forward flow with
/// ideal valves (which have no angle). Resolved here, so the model only sees flow or angle.
constexpr std::string_view kClosureAuto = "auto";

ClosureDefinition auto_closure(ValveModel model) {
  return model == ValveModel::dynamic ? ClosureDefinition::angle : ClosureDefinition::flow;
}

std::string dotted(std::string_view section, std::string_view name) {
  return std::string(section) + "." + std::string(name);
}

/// Fills Parameters from the flat map, checking presence, type and range of every key.
struct Loader {
  const FlatConfig& cfg;
  std::set<std::string> used;

  const Value& get(const std::string& key) {
    auto it = cfg.find(key);
    if (it == cfg.end())
      throw ConfigError("missing key '" + key +
                        "' (start the file with base = \"<preset>\" to inherit it, presets: " +
                        join_presets() + ")");
    used.insert(key);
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
    if (kind == TextKind::path && !s->empty()) {
      std::filesystem::path path(*s);
      if (path.is_relative()) path = v.directory / path;
      std::error_code ec;
      const std::filesystem::path absolute = std::filesystem::absolute(path, ec);
      f = (ec ? path : absolute).lexically_normal().string();
    }
  }
  /// simulation.closure = "auto" was given: load_layers resolves it once valves.model is known.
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
    throw ConfigError(v.origin + ": key '" + key + "' = \"" + std::get<std::string>(v.v) +
                      "\" is not one of " + names);
  }
};

struct KeyCollector {
  std::vector<std::string> keys;
  void number(std::string_view s, std::string_view n, const double&, std::string_view,
              const Range&) {
    keys.push_back(dotted(s, n));
  }
  void integer(std::string_view s, std::string_view n, const std::int64_t&, std::string_view,
               const Range&) {
    keys.push_back(dotted(s, n));
  }
  void seed(std::string_view s, std::string_view n, const std::uint64_t&) {
    keys.push_back(dotted(s, n));
  }
  void flag(std::string_view s, std::string_view n, const bool&) { keys.push_back(dotted(s, n)); }
  template <class E, class T>
  void choice(std::string_view s, std::string_view n, const E&, const T&) {
    keys.push_back(dotted(s, n));
  }
  void text(std::string_view s, std::string_view n, const std::string&, TextKind) {
    keys.push_back(dotted(s, n));
  }
};

/// The Range of one number key of the schema (for checks of values set by the loader).
struct RangeFinder {
  std::string key;
  Range range;
  void number(std::string_view s, std::string_view n, const double&, std::string_view,
              const Range& r) {
    if (dotted(s, n) == key) range = r;
  }
  void integer(std::string_view s, std::string_view n, const std::int64_t&, std::string_view,
               const Range& r) {
    if (dotted(s, n) == key) range = r;
  }
  void seed(std::string_view, std::string_view, const std::uint64_t&) {}
  void flag(std::string_view, std::string_view, const bool&) {}
  template <class E, class T>
  void choice(std::string_view, std::string_view, const E&, const T&) {}
  void text(std::string_view, std::string_view, const std::string&, TextKind) {}
};

/// Whether a key of the schema takes a string (a choice or a text key).
struct StringKeyFinder {
  std::string key;
  bool found = false;
  void number(std::string_view, std::string_view, const double&, std::string_view, const Range&) {}
  void integer(std::string_view, std::string_view, const std::int64_t&, std::string_view,
               const Range&) {}
  void seed(std::string_view, std::string_view, const std::uint64_t&) {}
  void flag(std::string_view, std::string_view, const bool&) {}
  template <class E, class T>
  void choice(std::string_view s, std::string_view n, const E&, const T&) {
    found = found || dotted(s, n) == key;
  }
  void text(std::string_view s, std::string_view n, const std::string&, TextKind) {
    found = found || dotted(s, n) == key;
  }
};

bool is_string_key(const std::string& dotted_key) {
  StringKeyFinder finder{dotted_key};
  const Parameters p;
  visit_parameters(p, finder);
  return finder.found || dotted_key == "base" || dotted_key == "name";
}

Range schema_range(const std::string& key) {
  RangeFinder finder{key, {}};
  const Parameters p;
  visit_parameters(p, finder);
  return finder.range;
}

/// `s` as a TOML basic string: quotes, backslashes and control characters escaped, so that a
/// name such as `a"b` (legal in a TOML literal string) is written back loadable.
std::string basic_string(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\b':
        out += "\\b";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\f':
        out += "\\f";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (const auto u = static_cast<unsigned char>(c); u < 0x20 || u == 0x7F) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04X", static_cast<unsigned>(u));
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + '"';
}

struct TomlWriter {
  std::ostringstream os;
  std::string section;
  void begin(std::string_view s) {
    if (s == section) return;
    section = std::string(s);
    os << "\n[" << s << "]\n";
  }
  void number(std::string_view s, std::string_view n, const double& f, std::string_view unit,
              const Range&) {
    begin(s);
    // Shortest text that reads back to the same double (2.42, not 2.4199999999999999).
    char buf[64];
    const auto res = std::to_chars(buf, buf + sizeof buf, f);
    std::string t(buf, res.ptr);
    if (t.find_first_of(".eE") == std::string::npos && t.find("inf") == std::string::npos)
      t += ".0";
    os << n << " = " << t;
    if (!unit.empty() && unit != "1") os << "  # " << unit;
    os << '\n';
  }
  void integer(std::string_view s, std::string_view n, const std::int64_t& f, std::string_view,
               const Range&) {
    begin(s);
    os << n << " = " << f << '\n';
  }
  void seed(std::string_view s, std::string_view n, const std::uint64_t& f) {
    begin(s);
    os << n << " = " << f << '\n';
  }
  void flag(std::string_view s, std::string_view n, const bool& f) {
    begin(s);
    os << n << " = " << (f ? "true" : "false") << '\n';
  }
  template <class E, class T>
  void choice(std::string_view s, std::string_view n, const E& f, const T& table) {
    begin(s);
    for (const auto& [name, e] : table)
      if (e == f) os << n << " = \"" << name << "\"\n";
  }
  void text(std::string_view s, std::string_view n, const std::string& f, TextKind) {
    begin(s);
    os << n << " = " << basic_string(f) << '\n';
  }
};

std::string read_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw ConfigError(path.string() + ": cannot read config file (not a regular file)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path.string() + ": cannot read config file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

std::string toml_basic_string(std::string_view s) { return basic_string(s); }

std::vector<std::string> preset_names() {
  std::vector<std::string> out;
  for (const auto& [n, text] : embedded::presets()) out.emplace_back(n);
  return out;
}

std::vector<std::string> parameter_keys() {
  KeyCollector c;
  const Parameters p;
  visit_parameters(p, c);
  return c.keys;
}

std::string parameters_to_toml(const Parameters& p) {
  TomlWriter w;
  w.os << "# afsim resolved parameter set\nname = " << basic_string(p.name) << '\n';
  visit_parameters(p, w);
  return w.os.str();
}

namespace {

/// Sets rhythm.recorded = series, hr_bpm = 60 / its mean RR and simulation.beats = its count,
/// each checked against its range (RrFileError naming the series' source).
void set_recorded_series(Parameters& p, std::shared_ptr<const RrSeries> series) {
  const RrSeriesStatistics& st = series->statistics;
  const auto count = st.count;
  const Range beats_range = schema_range("simulation.beats");
  if (!beats_range.contains(static_cast<double>(count)))
    throw RrFileError(series->source + ": " + std::to_string(count) +
                      " RR intervals; simulation.beats admits " + describe_range(beats_range, "1"));
  const double hr_bpm = 60.0 / st.mean_s;
  const Range hr_range = schema_range("rhythm.hr_bpm");
  if (!hr_range.contains(hr_bpm)) {
    std::ostringstream os;
    os.precision(4);
    os << series->source << ": the mean RR " << st.mean_s << " s is a heart rate of " << hr_bpm
       << " bpm, outside the range of rhythm.hr_bpm: " << describe_range(hr_range, "bpm");
    throw RrFileError(os.str());
  }
  p.rhythm.hr_bpm = hr_bpm;
  p.simulation.beats = count;
  p.rhythm.recorded = std::move(series);
}

/// Reads rhythm.rr_file into rhythm.recorded; sets hr_bpm and simulation.beats from it
/// (config_loader.hpp). `beats_by_user`: simulation.beats came from the config file or --set.
void load_recorded_rhythm(
    Parameters& p, const FlatConfig& cfg, bool beats_by_user,
    const std::function<std::string(const std::filesystem::path&)>& read_rr_file) {
  const std::filesystem::path path(p.rhythm.rr_file);
  const std::string bytes = read_rr_file ? read_rr_file(path) : read_rr_file_bytes(path);
  auto series = std::make_shared<const RrSeries>(
      make_rr_series(bytes, p.rhythm.rr_file, {p.rhythm.rr_column, p.rhythm.rr_unit}));
  const auto count = series->statistics.count;
  if (beats_by_user && p.simulation.beats != count)
    throw ConfigError(cfg.at("simulation.beats").origin +
                      ": simulation.beats = " + std::to_string(p.simulation.beats) +
                      ", but a recorded rhythm collects every interval of " + p.rhythm.rr_file +
                      ": " + std::to_string(count) + " (leave simulation.beats out, or set it to " +
                      std::to_string(count) + ")");
  set_recorded_series(p, std::move(series));
}

/// A rhythm brings its atria (docs/model.md section 7.2a): a layer that sets rhythm.kind = "af"
/// makes the atria passive and "nsr" active, unless activation.atria_active is set in the same
/// layer or a later one (the layers: preset, config file, overrides). So `--rhythm nsr` on the AF
/// preset is the nsr preset, `--preset nsr --rhythm af` the AF one, and `--rhythm nsr --set
/// activation.atria_active=false` sinus RR with passive atria; "fixed" and "recorded" keep the
/// atria they find.
void bring_rhythm_atria(FlatConfig& cfg) {
  const auto kind = cfg.find("rhythm.kind");
  const auto atria = cfg.find("activation.atria_active");
  if (kind == cfg.end() || atria == cfg.end() || atria->second.layer >= kind->second.layer) return;
  const auto* name = std::get_if<std::string>(&kind->second.v);
  if (!name || (*name != "af" && *name != "nsr")) return;
  atria->second.v = *name == "nsr";
  atria->second.origin = kind->second.origin;
  atria->second.layer = kind->second.layer;
}

/// The one loading path: `file_text` is the config file's contents (named `file_name` in
/// messages), or nullopt when there is no config file.
Parameters load_layers(const ConfigRequest& req, std::optional<std::string_view> file_text,
                       const std::string& file_name) {
  FlatConfig file_layer;
  if (file_text)
    file_layer = parse_toml(*file_text, file_name, std::filesystem::path(file_name).parent_path());
  // Keys the user gave (config file, overrides), as opposed to the preset's.
  std::set<std::string> user_keys;
  for (const auto& [k, v] : file_layer) user_keys.insert(k);
  std::optional<std::string> base = req.preset;
  if (auto it = file_layer.find("base"); it != file_layer.end()) {
    if (!std::holds_alternative<std::string>(it->second.v))
      throw ConfigError(it->second.origin + ": key 'base' must be a preset name string");
    base = std::get<std::string>(it->second.v);
  }
  if (!file_text && !base) base = "anselmino2015-af";

  FlatConfig cfg;
  if (base) {
    try {
      cfg = resolve_preset(*base);
    } catch (const ConfigError& e) {
      // A base named by the config file: its file and line, and the preset meant.
      const auto it = file_layer.find("base");
      if (it == file_layer.end() || preset_text(*base)) throw;
      throw ConfigError(it->second.origin + ": unknown preset '" + *base + "' as base (did you " +
                        "mean '" + closest_preset(*base) + "'? available: " + join_presets() + ")");
    }
  }
  for (auto& [k, v] : file_layer) {
    cfg[k] = v;
    cfg[k].layer = 1;
  }
  constexpr int kOverrideLayer = 2;
  for (const auto& typed_or_text : req.overrides) {
    if (typed_or_text.typed()) {
      Value v;
      v.v = typed_or_text.value;
      v.origin = typed_or_text.origin;
      v.layer = kOverrideLayer;
      user_keys.insert(typed_or_text.key);
      cfg[typed_or_text.key] = std::move(v);
      continue;
    }
    const std::string& o = typed_or_text.text;
    const std::string source =
        typed_or_text.origin.empty() ? "--set '" + o + "'" : typed_or_text.origin;
    if (o.find('=') == std::string::npos)
      throw ConfigError(source + ": expected KEY=VALUE, e.g. rhythm.hr_bpm=90");
    FlatConfig set_layer = parse_toml(o, source);
    // The base is resolved before the overrides apply, so it cannot be one of them.
    if (set_layer.count("base"))
      throw ConfigError(
          set_layer.at("base").origin +
          ": 'base' cannot be set with --set (use --preset, or base = in the config)");
    for (auto& [k, v] : set_layer) {
      user_keys.insert(k);
      v.layer = kOverrideLayer;
      cfg[k] = v;
    }
  }
  bring_rhythm_atria(cfg);

  Parameters p;
  Loader loader{cfg, {}};
  const auto keys = parameter_keys();
  const std::set<std::string> known(keys.begin(), keys.end());
  for (const auto& [k, v] : cfg) {
    if (k == "base" || k == "name") continue;
    if (!known.count(k))
      throw ConfigError(v.origin + ": unknown key '" + k + "' (did you mean '" + closest_key(k) +
                        "'?)");
  }
  visit_parameters(p, loader);
  if (loader.closure_auto) p.simulation.closure = auto_closure(p.valves.model);
  if (auto it = cfg.find("name"); it != cfg.end()) {
    // The name goes into every output's provenance line: one line of text or nothing.
    const auto* name = std::get_if<std::string>(&it->second.v);
    if (!name) throw ConfigError(it->second.origin + ": key 'name' must be a string");
    for (const unsigned char c : *name)
      if (c < 0x20 || c == 0x7f)
        throw ConfigError(it->second.origin +
                          ": key 'name' must be one line without control characters");
    p.name = *name;
  } else {
    p.name = base.value_or(file_name);
  }
  if (p.rhythm.kind == RhythmKind::recorded && !p.rhythm.rr_file.empty())
    load_recorded_rhythm(p, cfg, user_keys.count("simulation.beats") > 0, req.read_rr_file);
  try {
    validate_parameters(p);
  } catch (const ConfigError& e) {
    if (!file_text) throw;
    throw ConfigError(file_name + ": " + e.what());
  }
  return p;
}

}  // namespace

Parameters load_parameters(const ConfigRequest& req) {
  if (!req.file) return load_layers(req, std::nullopt, {});
  return load_layers(req, read_file(*req.file), req.file->string());
}

Parameters load_parameters_from_text(std::string_view toml, std::string_view source_name,
                                     const ConfigRequest& request) {
  if (request.file)
    throw std::invalid_argument("load_parameters_from_text: request.file must be empty");
  return load_layers(request, toml, std::string(source_name));
}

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
        "rhythm.rr_file = " + basic_string(p.rhythm.rr_file) + " is set, but rhythm.kind = \"" +
        to_string(p.rhythm.kind) +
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

void use_recorded_series(Parameters& p, std::shared_ptr<const RrSeries> series) {
  if (!series) throw std::invalid_argument("use_recorded_series: no series");
  p.rhythm.kind = RhythmKind::recorded;
  p.rhythm.rr_file = series->source;
  p.rhythm.rr_column.clear();
  p.rhythm.rr_unit = RrUnit::s;
  set_recorded_series(p, std::move(series));
  validate_parameters(p);
}

}  // namespace afsim
