// The schema's keys (schema_keys.hpp): every key, a key's range and how messages state it,
// whether a key takes a string. Each lookup is one walk of the schema with one visitor.
#include "afsim/input/schema_keys.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "afsim/input/config_loader.hpp"
#include "afsim/input/toml_values.hpp"

namespace afsim {

namespace {

struct KeyCollector : SchemaVisitor {
  std::vector<std::string> keys;
  void add(std::string_view s, std::string_view n) { keys.push_back(config::dotted(s, n)); }
  void number(std::string_view s, std::string_view n, const double&, std::string_view,
              const Range&) {
    add(s, n);
  }
  void integer(std::string_view s, std::string_view n, const std::int64_t&, std::string_view,
               const Range&) {
    add(s, n);
  }
  void seed(std::string_view s, std::string_view n, const std::uint64_t&) { add(s, n); }
  void flag(std::string_view s, std::string_view n, const bool&) { add(s, n); }
  template <class E, class T>
  void choice(std::string_view s, std::string_view n, const E&, const T&) {
    add(s, n);
  }
  void text(std::string_view s, std::string_view n, const std::string&, TextKind) { add(s, n); }
};

struct RangeFinder : SchemaVisitor {
  std::string key;
  KeyRange found;
  bool is_number = false;
  void number(std::string_view s, std::string_view n, const double&, std::string_view unit,
              const Range& r) {
    if (config::dotted(s, n) == key) found = {r, std::string(unit)}, is_number = true;
  }
  void integer(std::string_view s, std::string_view n, const std::int64_t&, std::string_view unit,
               const Range& r) {
    if (config::dotted(s, n) == key) found = {r, std::string(unit)}, is_number = true;
  }
};

RangeFinder find_range(std::string_view key) {
  RangeFinder finder;
  finder.key = std::string(key);
  const Parameters p;
  visit_parameters(p, finder);
  return finder;
}

struct StringKeyFinder : SchemaVisitor {
  std::string key;
  bool found = false;
  template <class E, class T>
  void choice(std::string_view s, std::string_view n, const E&, const T&) {
    found = found || config::dotted(s, n) == key;
  }
  void text(std::string_view s, std::string_view n, const std::string&, TextKind) {
    found = found || config::dotted(s, n) == key;
  }
};

}  // namespace

std::vector<std::string> parameter_keys() {
  KeyCollector c;
  const Parameters p;
  visit_parameters(p, c);
  return c.keys;
}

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

KeyRange parameter_range(std::string_view key) {
  const RangeFinder finder = find_range(key);
  if (!finder.is_number)
    throw std::invalid_argument("parameter_range: '" + std::string(key) +
                                "' is not a number key of the schema");
  return finder.found;
}

namespace config {

Range schema_range(const std::string& key) { return find_range(key).found.range; }

bool is_string_key(const std::string& key) {
  StringKeyFinder finder;
  finder.key = key;
  const Parameters p;
  visit_parameters(p, finder);
  return finder.found || key == "base" || key == "name";
}

}  // namespace config

}  // namespace afsim
