// TOML text -> flat values with origins (toml_values.hpp): config files, --set lines and the
// shipped presets with their base chains.
#include "afsim/input/toml_values.hpp"

#include <toml++/toml.h>

#include <fstream>
#include <sstream>

#include "afsim/input/config_loader.hpp"
#include "afsim/input/embedded_data.hpp"
#include "afsim/input/key_hints.hpp"

namespace afsim {

namespace config {

std::string Value::type_name() const {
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

std::string dotted(std::string_view section, std::string_view name) {
  return std::string(section) + "." + std::string(name);
}

namespace {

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

FlatConfig resolve_preset_chain(std::string_view name, int depth) {
  // The name as given, a control character as \xHH (a preset from --preset or Python's preset=
  // is any text; the message stays one line).
  if (depth > 8)
    throw ConfigError("preset base chain too deep at '" + printable_in_message(name) + "'");
  const auto text = preset_text(name);
  if (!text)
    throw ConfigError("unknown preset '" + printable_in_message(name) +
                      "' (available: " + join_presets() + ")");
  FlatConfig layer = parse_toml(*text, "preset " + std::string(name));
  FlatConfig out;
  if (auto it = layer.find("base"); it != layer.end())
    out = resolve_preset_chain(std::get<std::string>(it->second.v), depth + 1);
  for (auto& [k, v] : layer) out[k] = v;
  return out;
}

}  // namespace

FlatConfig parse_toml(std::string_view text, const std::string& source,
                      const std::filesystem::path& directory) {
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

std::string read_config_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw ConfigError(path.string() + ": cannot read config file (not a regular file)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path.string() + ": cannot read config file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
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

FlatConfig resolve_preset(std::string_view name) { return resolve_preset_chain(name, 0); }

}  // namespace config

std::vector<std::string> preset_names() {
  std::vector<std::string> out;
  for (const auto& [n, text] : embedded::presets()) out.emplace_back(n);
  return out;
}

}  // namespace afsim
