// Serialisation (parameters_toml.hpp): a parameter set out again, as the TOML document that
// load_parameters reads back to the same set, or as the flat values the loader starts from.
#include "afsim/input/parameters_toml.hpp"

#include <charconv>
#include <cstdio>
#include <sstream>

#include "afsim/input/config_loader.hpp"
#include "afsim/model/number_text.hpp"
#include "afsim/model/parameter_schema.hpp"

namespace afsim {

namespace {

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
    std::string t = format_double_shortest(f);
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

/// The values of a parameter set as the loader's lowest layer, each named `origin`.
struct ValueWriter {
  config::FlatConfig& out;
  const std::string& origin;
  void put(std::string_view s, std::string_view n, config::Value::Type v) {
    config::Value value;
    value.v = std::move(v);
    value.origin = origin;
    value.path_resolved = true;  // resolved when the set was loaded
    out[config::dotted(s, n)] = std::move(value);
  }
  void number(std::string_view s, std::string_view n, const double& f, std::string_view,
              const Range&) {
    put(s, n, f);
  }
  void integer(std::string_view s, std::string_view n, const std::int64_t& f, std::string_view,
               const Range&) {
    put(s, n, f);
  }
  void seed(std::string_view s, std::string_view n, const std::uint64_t& f) {
    put(s, n, static_cast<std::int64_t>(f));
  }
  void flag(std::string_view s, std::string_view n, const bool& f) { put(s, n, f); }
  template <class E, class T>
  void choice(std::string_view s, std::string_view n, const E& f, const T& table) {
    for (const auto& [name, e] : table)
      if (e == f) put(s, n, std::string(name));
  }
  void text(std::string_view s, std::string_view n, const std::string& f, TextKind) {
    put(s, n, f);
  }
};

}  // namespace

std::string toml_basic_string(std::string_view s) { return basic_string(s); }

std::string parameters_to_toml(const Parameters& p) {
  TomlWriter w;
  w.os << "# afsim resolved parameter set\nname = " << basic_string(p.name) << '\n';
  visit_parameters(p, w);
  return w.os.str();
}

namespace config {

FlatConfig values_of(const Parameters& p, const std::string& origin) {
  FlatConfig out;
  ValueWriter w{out, origin};
  visit_parameters(p, w);
  Value name;
  name.v = p.name;
  name.origin = origin;
  out["name"] = std::move(name);
  return out;
}

}  // namespace config

}  // namespace afsim
