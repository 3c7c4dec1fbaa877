// In-process tests of the TOML configuration loader: layering (preset base chain, config file,
// --set overrides in order), validation errors (ConfigError messages naming file, line and
// key), the parameters_to_toml round trip, the key list, the shipped presets and the example
// configs in examples/.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "afsim/input/config_loader.hpp"
#include "afsim/input/rr_file.hpp"
#include "afsim/model/parameter_schema.hpp"
#include "afsim/model/parameters.hpp"
#include "afsim/rhythm/rr_series.hpp"
#include "support/temp_dir_fixture.hpp"

namespace afsim {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

/// The (dotted key, line index) pairs of a simple TOML document (a parameters_to_toml dump or a
/// preset file: `[section]` headers and `key = value` lines).
std::vector<std::pair<std::string, std::size_t>> toml_keys(const std::vector<std::string>& lines) {
  std::vector<std::pair<std::string, std::size_t>> out;
  std::string section;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string& l = lines[i];
    if (l.empty() || l[0] == '#') continue;
    if (l[0] == '[') {
      section = l.substr(1, l.find(']') - 1);
      continue;
    }
    const std::string key = l.substr(0, l.find(' '));
    out.emplace_back(section.empty() ? key : section + "." + key, i);
  }
  return out;
}

ConfigRequest with_overrides(std::initializer_list<std::string> overrides) {
  ConfigRequest r;
  r.overrides.assign(overrides.begin(), overrides.end());
  return r;
}

ConfigRequest with_preset(const std::string& name) {
  ConfigRequest r;
  r.preset = name;
  return r;
}

/// Every key of a Parameters with its value: numbers and integers as double, flags and choices
/// as text.
struct ValueCollector {
  std::map<std::string, double> numbers;
  std::map<std::string, std::string> words;
  void number(std::string_view s, std::string_view n, const double& f, std::string_view,
              const Range&) {
    numbers[std::string(s) + "." + std::string(n)] = f;
  }
  void integer(std::string_view s, std::string_view n, const std::int64_t& f, std::string_view,
               const Range&) {
    numbers[std::string(s) + "." + std::string(n)] = static_cast<double>(f);
  }
  void seed(std::string_view s, std::string_view n, const std::uint64_t& f) {
    numbers[std::string(s) + "." + std::string(n)] = static_cast<double>(f);
  }
  void flag(std::string_view s, std::string_view n, const bool& f) {
    words[std::string(s) + "." + std::string(n)] = f ? "true" : "false";
  }
  template <class E, class T>
  void choice(std::string_view s, std::string_view n, const E& f, const T& table) {
    for (const auto& [name, e] : table)
      if (e == f) words[std::string(s) + "." + std::string(n)] = std::string(name);
  }
  void text(std::string_view s, std::string_view n, const std::string& f, TextKind) {
    words[std::string(s) + "." + std::string(n)] = f;
  }
};

ValueCollector values_of(const Parameters& p) {
  ValueCollector c;
  visit_parameters(p, c);
  return c;
}

class ConfigLoader : public testing_support::TempDirFixture {
 protected:
  fs::path write(const std::string& name, const std::string& text) {
    const fs::path p = root_ / name;
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out << text;
    EXPECT_TRUE(out.good()) << p;
    return p;
  }
  /// A config file `base = "anselmino2015-af"` + body.
  ConfigRequest based(const std::string& body) {
    ConfigRequest r;
    r.file = write("config.toml", "base = \"anselmino2015-af\"\n" + body);
    return r;
  }
  ConfigRequest file_request(const std::string& text) {
    ConfigRequest r;
    r.file = write("config.toml", text);
    return r;
  }

  /// Expects load_parameters(req) to throw a one-line ConfigError containing every needle.
  static std::string expect_error(const ConfigRequest& req,
                                  std::initializer_list<std::string> needles) {
    try {
      const Parameters p = load_parameters(req);
      ADD_FAILURE() << "no ConfigError; loaded preset '" << p.name << "'";
      return {};
    } catch (const ConfigError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.find('\n'), std::string::npos) << "multi-line message: " << msg;
      for (const auto& n : needles)
        EXPECT_NE(msg.find(n), std::string::npos) << "'" << n << "' not in: " << msg;
      return msg;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "expected ConfigError, got another exception: " << e.what();
      return {};
    }
  }
};

// ---------------------------------------------------------------------------------------------
// Defaults, presets and layering

TEST_F(ConfigLoader, EmptyRequestIsTheAfPreset) {
  const Parameters p = load_parameters(ConfigRequest{});
  EXPECT_EQ(p.name, "anselmino2015-af");
  EXPECT_EQ(parameters_to_toml(p),
            parameters_to_toml(load_parameters(with_preset("anselmino2015-af"))));
  EXPECT_EQ(p.rhythm.kind, RhythmKind::af);
  EXPECT_DOUBLE_EQ(p.rhythm.hr_bpm, 75.0);
}

TEST_F(ConfigLoader, PresetNamesMatchPresetFiles) {
  const auto names = preset_names();
  EXPECT_EQ(names, (std::vector<std::string>{"anselmino2015-af", "nsr", "korakianitis-shi-2006"}));
  std::set<std::string> files;
  for (const auto& e : fs::directory_iterator(fs::path(AFSIM_SOURCE_DIR) / "presets"))
    if (e.path().extension() == ".toml") files.insert(e.path().stem().string());
  EXPECT_EQ(files, std::set<std::string>(names.begin(), names.end()));
}

TEST_F(ConfigLoader, EveryPresetLoadsAndValidates) {
  for (const auto& name : preset_names()) {
    SCOPED_TRACE(name);
    Parameters p;
    ASSERT_NO_THROW(p = load_parameters(with_preset(name)));
    EXPECT_EQ(p.name, name);
    EXPECT_NO_THROW(validate_parameters(p));
    // The repository file loads as a --config too (same text as the embedded copy).
    ConfigRequest r;
    r.file = fs::path(AFSIM_SOURCE_DIR) / "presets" / (name + ".toml");
    Parameters q;
    ASSERT_NO_THROW(q = load_parameters(r));
    EXPECT_EQ(parameters_to_toml(q), parameters_to_toml(p));
  }
}

TEST_F(ConfigLoader, AfPresetFileIsComplete) {
  // anselmino2015-af has no base: it must define every key itself.
  const std::string text =
      read_text(fs::path(AFSIM_SOURCE_DIR) / "presets" / "anselmino2015-af.toml");
  EXPECT_EQ(text.find("\nbase ="), std::string::npos);
  EXPECT_NO_THROW(load_parameters(file_request(text)));
}

TEST_F(ConfigLoader, NsrChainResolvesOntoAfPreset) {
  const Parameters af = load_parameters(with_preset("anselmino2015-af"));
  const Parameters nsr = load_parameters(with_preset("nsr"));
  EXPECT_EQ(nsr.name, "nsr");
  EXPECT_EQ(nsr.rhythm.kind, RhythmKind::nsr);
  EXPECT_TRUE(nsr.activation.atria_active);
  EXPECT_FALSE(af.activation.atria_active);

  // presets/nsr.toml is layered on anselmino2015-af: every key it does not set itself has the
  // anselmino2015-af value.
  const auto nsr_file = lines_of(read_text(fs::path(AFSIM_SOURCE_DIR) / "presets" / "nsr.toml"));
  std::set<std::string> set_by_nsr;
  for (const auto& [key, i] : toml_keys(nsr_file)) set_by_nsr.insert(key);
  ASSERT_TRUE(set_by_nsr.count("base"));
  EXPECT_TRUE(set_by_nsr.count("rhythm.kind"));
  const auto af_dump = lines_of(parameters_to_toml(af)),
             nsr_dump = lines_of(parameters_to_toml(nsr));
  const auto af_keys = toml_keys(af_dump), nsr_keys = toml_keys(nsr_dump);
  ASSERT_EQ(af_keys.size(), nsr_keys.size());
  std::size_t inherited = 0;
  for (std::size_t k = 0; k < af_keys.size(); ++k) {
    ASSERT_EQ(af_keys[k].first, nsr_keys[k].first);
    if (set_by_nsr.count(af_keys[k].first)) continue;
    ++inherited;
    EXPECT_EQ(nsr_dump[nsr_keys[k].second], af_dump[af_keys[k].second]) << af_keys[k].first;
  }
  EXPECT_GT(inherited, 50u);
}

TEST_F(ConfigLoader, NsrDiffersFromTheAfPresetOnlyInRhythmAndAtria) {
  // SPEC: "the nsr preset differs from the AF preset only in the rhythm and the atria".
  const ValueCollector af = values_of(load_parameters(with_preset("anselmino2015-af")));
  const ValueCollector nsr = values_of(load_parameters(with_preset("nsr")));
  const auto about_rhythm_or_atria = [](const std::string& k) {
    return k.rfind("rhythm.", 0) == 0 || k.rfind("activation.atria", 0) == 0 ||
           k.rfind("heart.la.", 0) == 0 || k.rfind("heart.ra.", 0) == 0;
  };
  std::set<std::string> differing;
  for (const auto& [k, v] : af.numbers)
    if (nsr.numbers.at(k) != v) differing.insert(k);
  for (const auto& [k, v] : af.words)
    if (nsr.words.at(k) != v) differing.insert(k);
  for (const auto& k : differing) EXPECT_TRUE(about_rhythm_or_atria(k)) << k;
  // What does differ: active atria and Gaussian RR. The atrial contraction over the last eighth
  // of the beat (Scarsoglio 2014 Online Resource 1 as re-implemented; KS: 0.92 / 0.09) is the
  // AF preset's own timing for active atria, so that a rhythm that brings its atria gives the
  // same heart as the preset (RhythmBringsItsAtria).
  EXPECT_EQ(differing, (std::set<std::string>{"activation.atria_active", "rhythm.kind"}));
  EXPECT_DOUBLE_EQ(nsr.numbers.at("activation.atrial_onset_fraction"), 0.875);
  EXPECT_DOUBLE_EQ(nsr.numbers.at("activation.atrial_duration_fraction"), 0.125);
}

// A rhythm brings its atria (docs/model.md section 7.2a): sinus rhythm set over the AF preset is
// the nsr preset, AF over the nsr preset is the AF preset, whichever layer sets the rhythm; an
// explicit atria_active in the same or a later layer wins; fixed and recorded keep the atria.
TEST_F(ConfigLoader, RhythmBringsItsAtria) {
  const std::string af_dump = parameters_to_toml(load_parameters(with_preset("anselmino2015-af")));
  const std::string nsr_dump = parameters_to_toml(load_parameters(with_preset("nsr")));
  const auto without_name = [](std::string dump) { return dump.substr(dump.find("\n[")); };
  const auto dump_of = [&](const ConfigRequest& r) {
    return without_name(parameters_to_toml(load_parameters(r)));
  };
  // --rhythm nsr (a typed shortcut), --set rhythm.kind="nsr", a config file's [rhythm] kind.
  ConfigRequest typed;
  typed.overrides.emplace_back("rhythm.kind", std::string("nsr"), "--rhythm");
  EXPECT_EQ(dump_of(typed), without_name(nsr_dump));
  EXPECT_EQ(dump_of(with_overrides({"rhythm.kind = \"nsr\""})), without_name(nsr_dump));
  EXPECT_EQ(dump_of(file_request("base = \"anselmino2015-af\"\n[rhythm]\nkind = \"nsr\"\n")),
            without_name(nsr_dump));
  // The reverse: AF over the nsr preset.
  ConfigRequest af_over_nsr = with_preset("nsr");
  af_over_nsr.overrides.emplace_back("rhythm.kind", std::string("af"), "--rhythm");
  EXPECT_EQ(dump_of(af_over_nsr), without_name(af_dump));
  // An explicit choice of the atria in the same layer (the overrides, in either order) wins.
  for (const auto& overrides :
       {std::vector<ConfigOverride>{"activation.atria_active = false", "rhythm.kind = \"nsr\""},
        std::vector<ConfigOverride>{"rhythm.kind = \"nsr\"", "activation.atria_active = false"}}) {
    ConfigRequest r;
    r.overrides = overrides;
    const Parameters p = load_parameters(r);
    EXPECT_EQ(p.rhythm.kind, RhythmKind::nsr);
    EXPECT_FALSE(p.activation.atria_active);
  }
  EXPECT_FALSE(load_parameters(file_request("base = \"anselmino2015-af\"\n[activation]\n"
                                            "atria_active = false\n[rhythm]\nkind = \"nsr\"\n"))
                   .activation.atria_active);
  // The config file's atria, set over by a rhythm on the command line, follow the rhythm.
  ConfigRequest later = file_request("base = \"nsr\"\n[activation]\natria_active = true\n");
  later.overrides.emplace_back("rhythm.kind", std::string("af"), "--rhythm");
  EXPECT_FALSE(load_parameters(later).activation.atria_active);
  // fixed keeps the atria it finds: passive over the AF preset, active over nsr and KS.
  EXPECT_FALSE(
      load_parameters(with_overrides({"rhythm.kind = \"fixed\""})).activation.atria_active);
  ConfigRequest fixed_nsr = with_preset("nsr");
  fixed_nsr.overrides.emplace_back("rhythm.kind = \"fixed\"");
  EXPECT_TRUE(load_parameters(fixed_nsr).activation.atria_active);
}

TEST_F(ConfigLoader, UserFileWithNsrBaseInheritsNsrKeys) {
  const ConfigRequest r = file_request("base = \"nsr\"\n[rhythm]\nhr_bpm = 90.0\n");
  const Parameters p = load_parameters(r);
  const Parameters nsr = load_parameters(with_preset("nsr"));
  EXPECT_EQ(p.rhythm.kind, RhythmKind::nsr);
  EXPECT_TRUE(p.activation.atria_active);
  EXPECT_DOUBLE_EQ(p.rhythm.hr_bpm, 90.0);
  EXPECT_DOUBLE_EQ(p.rhythm.nsr_cv, nsr.rhythm.nsr_cv);
  EXPECT_DOUBLE_EQ(p.heart.lv.E_active_mmHg_per_ml, nsr.heart.lv.E_active_mmHg_per_ml);
  EXPECT_EQ(p.name, "nsr");
}

TEST_F(ConfigLoader, UserFileNameOverridesPresetName) {
  const Parameters p = load_parameters(file_request("base = \"nsr\"\nname = \"patient-7\"\n"));
  EXPECT_EQ(p.name, "patient-7");
  EXPECT_EQ(p.rhythm.kind, RhythmKind::nsr);
}

TEST_F(ConfigLoader, PresetRequestWithFileWithoutBaseLayersTheFileOnThePreset) {
  ConfigRequest r = file_request("[rhythm]\nhr_bpm = 80.0\n");
  r.preset = "nsr";
  const Parameters p = load_parameters(r);
  EXPECT_EQ(p.rhythm.kind, RhythmKind::nsr);
  EXPECT_DOUBLE_EQ(p.rhythm.hr_bpm, 80.0);
}

TEST_F(ConfigLoader, SetOverridesApplyInOrderAndOverrideTheFile) {
  ConfigRequest r = based("[rhythm]\nhr_bpm = 100.0\n[heart.lv]\nV0_ml = 7.0\n");
  EXPECT_DOUBLE_EQ(load_parameters(r).rhythm.hr_bpm, 100.0);
  r.overrides = {"rhythm.hr_bpm = 80", "rhythm.hr_bpm=90.5", "heart.lv.V0_ml = 3.0"};
  const Parameters p = load_parameters(r);
  EXPECT_DOUBLE_EQ(p.rhythm.hr_bpm, 90.5);
  EXPECT_DOUBLE_EQ(p.heart.lv.V0_ml, 3.0);
  r.overrides = {"heart.lv.V0_ml = 3.0", "rhythm.hr_bpm=90.5", "rhythm.hr_bpm = 80"};
  EXPECT_DOUBLE_EQ(load_parameters(r).rhythm.hr_bpm, 80.0);
  // A later override can repair an earlier invalid one: validation sees the final layer.
  r.overrides = {"rhythm.hr_bpm = 300", "rhythm.hr_bpm = 60"};
  EXPECT_DOUBLE_EQ(load_parameters(r).rhythm.hr_bpm, 60.0);
}

TEST_F(ConfigLoader, SetOverridesAcceptEveryValueType) {
  const Parameters p = load_parameters(
      with_overrides({"valves.model = \"dynamic\"", "activation.atria_active = true",
                      "simulation.beats = 12", "simulation.seed = 42", "rhythm.kind = \"fixed\"",
                      "systemic.artery.C_ml_per_mmHg = 2", "simulation.closure=\"angle\""}));
  EXPECT_TRUE(p.activation.atria_active);
  EXPECT_EQ(p.simulation.beats, 12);
  EXPECT_EQ(p.simulation.seed, 42u);
  EXPECT_EQ(p.rhythm.kind, RhythmKind::fixed);
  EXPECT_DOUBLE_EQ(p.systemic.artery.C_ml_per_mmHg, 2.0);  // integer accepted for a float key
  EXPECT_EQ(p.simulation.closure, ClosureDefinition::angle);
}

TEST_F(ConfigLoader, TextOverrideWithAnOriginIsNamedByIt) {
  // The Python module passes its `set` entries as text named by the keyword (python/src).
  ConfigRequest r;
  ConfigOverride named("heart.lv.V0_ml = -1");
  named.origin = "set[0] 'heart.lv.V0_ml = -1'";
  r.overrides = {named};
  EXPECT_EQ(expect_error(r, {}),
            "set[0] 'heart.lv.V0_ml = -1':1: key 'heart.lv.V0_ml' = -1 is "
            "out of range: must be >= 0 ml");
  r.overrides.front().text = "heart.lv.V0_ml";
  EXPECT_EQ(expect_error(r, {}),
            "set[0] 'heart.lv.V0_ml = -1': expected KEY=VALUE, e.g. rhythm.hr_bpm=90");
  // Without one, the CLI's --set names it.
  EXPECT_EQ(expect_error(with_overrides({"heart.lv.V0_ml = -1"}), {}),
            "--set 'heart.lv.V0_ml = -1':1: key 'heart.lv.V0_ml' = -1 is out of range: must be "
            ">= 0 ml");
}

// ---------------------------------------------------------------------------------------------
// parameters_to_toml and parameter_keys

TEST_F(ConfigLoader, ParametersToTomlRoundTripsExactly) {
  for (const auto& name : preset_names()) {
    SCOPED_TRACE(name);
    const std::string dump = parameters_to_toml(load_parameters(with_preset(name)));
    EXPECT_EQ(dump.find("base"), std::string::npos);
    const Parameters back = load_parameters(file_request(dump));
    EXPECT_EQ(parameters_to_toml(back), dump);
    EXPECT_EQ(back.name, name);
  }
}

TEST_F(ConfigLoader, ParametersToTomlRoundTripsAwkwardDoubles) {
  const Parameters p = load_parameters(with_overrides(
      {"heart.lv.V0_ml = 0.30000000000000004", "systemic.artery.C_ml_per_mmHg = 1e-300",
       "contractility.offset_mmHg_per_ml = -123456789.123456789",
       "rhythm.af_gamma_slope_per_s2 = -9.2e-7", "heart.la.V0_ml = 5e+20",
       "simulation.seed = 9000000000000000000"}));
  const std::string dump = parameters_to_toml(p);
  const Parameters back = load_parameters(file_request(dump));
  EXPECT_EQ(parameters_to_toml(back), dump);
  EXPECT_EQ(back.heart.lv.V0_ml, p.heart.lv.V0_ml);
  EXPECT_EQ(back.systemic.artery.C_ml_per_mmHg, 1e-300);
  EXPECT_EQ(back.contractility.offset_mmHg_per_ml, p.contractility.offset_mmHg_per_ml);
  EXPECT_EQ(back.heart.la.V0_ml, 5e20);
  EXPECT_EQ(back.simulation.seed, 9000000000000000000u);
}

TEST_F(ConfigLoader, ParametersToTomlEscapesTheName) {
  // Found by fuzz/fuzz_config (corpus/config/regression-name-with-quote.toml): the name was
  // written between quotes unescaped, so `name = '"'` dumped a document that did not load.
  for (const std::string name_line :
       {"name = '\"'", "name = 'a\"b\\c'", "name = \"quote\\\" and \\u00e9\"", "name = \"\""}) {
    SCOPED_TRACE(name_line);
    const Parameters p = load_parameters(file_request("base = \"nsr\"\n" + name_line + "\n"));
    const std::string dump = parameters_to_toml(p);
    Parameters back;
    ASSERT_NO_THROW(back = load_parameters(file_request(dump))) << dump;
    EXPECT_EQ(back.name, p.name);
    EXPECT_EQ(parameters_to_toml(back), dump);
  }
  const Parameters q = load_parameters(file_request("base = \"nsr\"\nname = 'a\"b\\c'\n"));
  EXPECT_EQ(lines_of(parameters_to_toml(q))[1], "name = \"a\\\"b\\\\c\"");
  // Control characters (a line break would split the outputs' provenance line) are rejected.
  for (const std::string name_line : {"name = \"tab\\there\"", "name = \"new\\nline\"",
                                      "name = '''multi\nline'''", "name = \"\\u007F\""})
    EXPECT_THROW(load_parameters(file_request("base = \"nsr\"\n" + name_line + "\n")), ConfigError)
        << name_line;
}

TEST_F(ConfigLoader, ParameterKeysAreUniqueAndAllDumped) {
  const auto keys = parameter_keys();
  ASSERT_FALSE(keys.empty());
  const std::set<std::string> unique(keys.begin(), keys.end());
  EXPECT_EQ(unique.size(), keys.size()) << "duplicate configuration key";
  for (const auto& k : keys) {
    EXPECT_NE(k.find('.'), std::string::npos) << k;
    EXPECT_NE(k, "base");
    EXPECT_NE(k, "name");
  }
  for (const char* k : {"heart.lv.E_active_mmHg_per_ml", "systemic.artery.C_ml_per_mmHg",
                        "valves.aortic.theta_min_deg", "rhythm.hr_bpm", "simulation.beats",
                        "simulation.closure", "solver.max_steps_per_beat"})
    EXPECT_TRUE(unique.count(k)) << k;
}

TEST_F(ConfigLoader, EveryKeyIsRequiredInAConfigWithoutBase) {
  const auto lines = lines_of(parameters_to_toml(load_parameters(ConfigRequest{})));
  const auto dumped = toml_keys(lines);
  std::set<std::string> dumped_set;
  for (const auto& [k, i] : dumped)
    if (k != "name") dumped_set.insert(k);
  const auto keys = parameter_keys();
  EXPECT_EQ(dumped_set, std::set<std::string>(keys.begin(), keys.end()));
  for (const auto& [key, index] : dumped) {
    if (key == "name") continue;
    SCOPED_TRACE(key);
    std::string text;
    for (std::size_t i = 0; i < lines.size(); ++i)
      if (i != index) text += lines[i] + '\n';
    expect_error(file_request(text), {"missing key '" + key + "'"});
  }
}

// ---------------------------------------------------------------------------------------------
// Errors

TEST_F(ConfigLoader, UnknownKeySuggestsClosest) {
  const ConfigRequest r = based("[heart.lv]\nE_activ_mmHg_per_ml = 2.5\n");
  expect_error(r, {r.file->string() + ":3", "unknown key 'heart.lv.E_activ_mmHg_per_ml'",
                   "did you mean 'heart.lv.E_active_mmHg_per_ml'?"});
  expect_error(with_overrides({"rhythm.hr_bmp = 80"}),
               {"--set", "'rhythm.hr_bmp'", "did you mean 'rhythm.hr_bpm'?"});
  expect_error(with_overrides({"simulation.beat = 80"}), {"'simulation.beats'"});
}

TEST_F(ConfigLoader, WrongTypes) {
  const ConfigRequest r = based("[systemic.artery]\nC_ml_per_mmHg = \"1.6\"\n");
  expect_error(r, {r.file->string() + ":3", "'systemic.artery.C_ml_per_mmHg'", "must be a number",
                   "string"});
  expect_error(with_overrides({"simulation.beats = 10.0"}), {"'simulation.beats'", "integer"});
  expect_error(with_overrides({"simulation.seed = 1.5"}), {"'simulation.seed'", "integer"});
  expect_error(with_overrides({"activation.atria_active = \"yes\""}),
               {"'activation.atria_active'", "true or false"});
  expect_error(with_overrides({"rhythm.kind = 1"}), {"'rhythm.kind'", "af, nsr, fixed"});
  expect_error(with_overrides({"rhythm.kind = \"sinus\""}),
               {"'rhythm.kind'", "\"sinus\"", "af, nsr, fixed"});
  expect_error(with_overrides({"heart.lv.V0_ml = [1.0, 2.0]"}),
               {"'heart.lv.V0_ml'", "unsupported type"});
  expect_error(with_overrides({"heart.lv.V0_ml = 1979-05-27"}),
               {"'heart.lv.V0_ml'", "unsupported type"});
  expect_error(file_request("base = 3\n"), {":1", "'base'", "preset name"});
}

TEST_F(ConfigLoader, ValuesOutOfRange) {
  const ConfigRequest negc = based("[systemic.artery]\nC_ml_per_mmHg = -1\n");
  expect_error(negc, {negc.file->string() + ":3", "'systemic.artery.C_ml_per_mmHg' = -1",
                      "out of range", "> 0 ml/mmHg"});
  expect_error(with_overrides({"pulmonary.artery.C_ml_per_mmHg = 0"}),
               {"'pulmonary.artery.C_ml_per_mmHg' = 0", "> 0"});
  expect_error(with_overrides({"systemic.veins.R_mmHg_s_per_ml = 0"}),
               {"'systemic.veins.R_mmHg_s_per_ml' = 0", "> 0 mmHg s/ml"});
  expect_error(with_overrides({"pulmonary.veins.R_mmHg_s_per_ml = -0.006"}),
               {"'pulmonary.veins.R_mmHg_s_per_ml'", "> 0"});
  expect_error(with_overrides({"systemic.arterioles_R_mmHg_s_per_ml = -0.5"}),
               {"'systemic.arterioles_R_mmHg_s_per_ml'", ">= 0"});
  expect_error(with_overrides({"heart.lv.E_passive_mmHg_per_ml = 0"}),
               {"'heart.lv.E_passive_mmHg_per_ml'", "> 0 mmHg/ml"});
  expect_error(with_overrides({"simulation.beats = 0"}), {"'simulation.beats' = 0", "[1, 1e+08]"});
  expect_error(with_overrides({"simulation.beats = -5"}), {"'simulation.beats' = -5"});
  expect_error(with_overrides({"simulation.transient_beats = -1"}),
               {"'simulation.transient_beats'"});
  expect_error(with_overrides({"simulation.seed = -1"}), {"'simulation.seed' = -1"});
  expect_error(with_overrides({"rhythm.hr_bpm = 19.9"}), {"'rhythm.hr_bpm'", "[20, 250] bpm"});
  expect_error(with_overrides({"rhythm.af_cv = 0"}), {"'rhythm.af_cv'", "(0, 1)"});
  expect_error(with_overrides({"valves.mitral.theta_min_deg = 0"}),
               {"'valves.mitral.theta_min_deg'"});
  expect_error(with_overrides({"valves.mitral.theta_max_deg = 90.5"}),
               {"'valves.mitral.theta_max_deg'"});
  expect_error(with_overrides({"solver.max_steps_per_beat = 99"}), {"'solver.max_steps_per_beat'"});
  // Boundaries that are admissible.
  EXPECT_NO_THROW(load_parameters(with_overrides({"valves.mitral.theta_max_deg = 90.0"})));
  EXPECT_NO_THROW(load_parameters(with_overrides({"systemic.arterioles_R_mmHg_s_per_ml = 0"})));
  EXPECT_NO_THROW(load_parameters(with_overrides({"simulation.transient_beats = 0"})));
  EXPECT_NO_THROW(load_parameters(with_overrides({"simulation.beats = 1"})));
}

TEST_F(ConfigLoader, NonFiniteValues) {
  const ConfigRequest r = based("[heart.lv]\nE_active_mmHg_per_ml = nan\n");
  expect_error(r, {r.file->string() + ":3", "'heart.lv.E_active_mmHg_per_ml' = nan"});
  expect_error(with_overrides({"systemic.artery.C_ml_per_mmHg = inf"}),
               {"'systemic.artery.C_ml_per_mmHg' = inf"});
  expect_error(with_overrides({"systemic.artery.C_ml_per_mmHg = +inf"}),
               {"'systemic.artery.C_ml_per_mmHg' = inf"});
  expect_error(with_overrides({"heart.lv.V0_ml = -nan"}), {"'heart.lv.V0_ml'", "nan"});
  // Keys with an unbounded range still reject non-finite values.
  expect_error(with_overrides({"contractility.offset_mmHg_per_ml = -inf"}),
               {"'contractility.offset_mmHg_per_ml' = -inf", "any finite number"});
  expect_error(with_overrides({"rhythm.af_gamma_slope_per_s2 = nan"}),
               {"'rhythm.af_gamma_slope_per_s2' = nan"});
}

TEST_F(ConfigLoader, ThetaMinMustBeBelowThetaMax) {
  expect_error(based("[valves.aortic]\ntheta_min_deg = 60.0\ntheta_max_deg = 60.0\n"),
               {"valves.aortic", "theta_min_deg", "theta_max_deg"});
  expect_error(with_overrides(
                   {"valves.pulmonary.theta_min_deg = 80", "valves.pulmonary.theta_max_deg = 10"}),
               {"valves.pulmonary", "theta_min_deg (80", "theta_max_deg (10"});
}

TEST_F(ConfigLoader, ClosureAngleNeedsDynamicValves) {
  expect_error(based("[valves]\nmodel = \"ideal\"\n[simulation]\nclosure = \"angle\"\n"),
               {"simulation.closure", "\"angle\"", "valves.model", "\"dynamic\""});
  EXPECT_NO_THROW(load_parameters(
      with_overrides({"valves.model = \"ideal\"", "simulation.closure = \"flow\""})));
  EXPECT_NO_THROW(load_parameters(
      with_overrides({"valves.model = \"dynamic\"", "simulation.closure = \"angle\""})));
}

TEST_F(ConfigLoader, ClosureAutoFollowsTheValveModel) {
  // korakianitis-shi-2006 sets closure = "auto": angle with its dynamic valves, flow with ideal
  // ones (an explicit "angle" with ideal valves stays an error, see above).
  const Parameters ks = load_parameters(with_preset("korakianitis-shi-2006"));
  EXPECT_EQ(ks.valves.model, ValveModel::dynamic);
  EXPECT_EQ(ks.simulation.closure, ClosureDefinition::angle);
  ConfigRequest ideal = with_preset("korakianitis-shi-2006");
  ideal.overrides = {"valves.model = \"ideal\""};
  const Parameters ks_ideal = load_parameters(ideal);
  EXPECT_EQ(ks_ideal.valves.model, ValveModel::ideal);
  EXPECT_EQ(ks_ideal.simulation.closure, ClosureDefinition::flow);
  // "auto" works on any base and in a file; the last layer's valve model decides.
  EXPECT_EQ(
      load_parameters(with_overrides({"simulation.closure = \"auto\"", "valves.model = \"ideal\""}))
          .simulation.closure,
      ClosureDefinition::flow);
  EXPECT_EQ(load_parameters(based("[simulation]\nclosure = \"auto\"\n")).simulation.closure,
            ClosureDefinition::angle);
  // An explicit choice is kept, whatever the valve model.
  ConfigRequest flow = with_preset("korakianitis-shi-2006");
  flow.overrides = {"simulation.closure = \"flow\""};
  EXPECT_EQ(load_parameters(flow).simulation.closure, ClosureDefinition::flow);
  // Wrong values name "auto" among the choices.
  expect_error(with_overrides({"simulation.closure = \"automatic\""}),
               {"'simulation.closure'", "\"automatic\"", "flow, angle, auto"});
  expect_error(with_overrides({"simulation.closure = 1"}),
               {"'simulation.closure'", "flow, angle, auto"});
}

TEST_F(ConfigLoader, ClosureAutoIsDumpedResolvedAndReloads) {
  for (const char* model : {"dynamic", "ideal"}) {
    SCOPED_TRACE(model);
    ConfigRequest r = with_preset("korakianitis-shi-2006");
    r.overrides = {std::string("valves.model = \"") + model + "\""};
    const Parameters p = load_parameters(r);
    const std::string dump = parameters_to_toml(p);
    const std::string resolved = std::string(model) == "ideal" ? "flow" : "angle";
    EXPECT_NE(dump.find("\nclosure = \"" + resolved + "\"\n"), std::string::npos) << dump;
    EXPECT_EQ(dump.find("\"auto\""), std::string::npos);
    Parameters back;
    ASSERT_NO_THROW(back = load_parameters(file_request(dump)));
    EXPECT_EQ(back.simulation.closure, p.simulation.closure);
    EXPECT_EQ(parameters_to_toml(back), dump);
  }
}

// ---------------------------------------------------------------------------------------------
// korakianitis-shi-2006 is Korakianitis & Shi 2006, key by key (docs/korakianitis-shi-2006.md)

/// The keys korakianitis-shi-2006 may inherit from its base: numerics and bookkeeping, and
/// constants of the AF/NSR/recorded rhythm and the contractility modulation that a fixed rhythm
/// without modulation never reads. Every other key is physical and set by the preset itself.
const std::set<std::string> kKsInheritedKeys = {
    "valves.sqrt_regularisation_dP_mmHg",
    "rhythm.af_cv",
    "rhythm.af_gamma_slope_per_s2",
    "rhythm.af_gamma_intercept_per_s",
    "rhythm.af_law",
    "rhythm.af_gamma_constant_per_s",
    "rhythm.af_exponential_variance_share",
    "rhythm.nsr_cv",
    "rhythm.rr_min_s",
    "rhythm.rr_file",
    "rhythm.rr_column",
    "rhythm.rr_unit",
    "contractility.ratio_coefficient_mmHg_per_ml",
    "contractility.offset_mmHg_per_ml",
    "simulation.seed",
    "simulation.end_diastole",
    "simulation.steady_state_tolerance",
};
bool ks_may_inherit(const std::string& key) {
  return key.rfind("solver.", 0) == 0 || kKsInheritedKeys.count(key) > 0;
}

TEST_F(ConfigLoader, KorakianitisShiPresetIsKs2006KeyByKey) {
  // The published Korakianitis & Shi 2006 set as read in TS-CUBED/CirculatorySystemModels.jl
  // test/ShiParam.jl and the Shi & Hose CellML (ParaHeart, ParaSys, ParaPul), in afsim's units.
  // Chambers are given as the papers' E_max / E_min: E_passive = E_min, E_active = E_max - E_min.
  struct Chamber {
    const char* name;
    double E_max, E_min, V0;
  };
  const Chamber chambers[] = {{"la", 0.25, 0.15, 4.0},
                              {"lv", 2.5, 0.1, 5.0},
                              {"ra", 0.25, 0.15, 4.0},
                              {"rv", 1.15, 0.1, 10.0}};
  struct Valve {
    const char* name;
    double CQ, Kv;
  };
  const Valve valves[] = {
      {"mitral", 400, 3.5}, {"aortic", 350, 7.0}, {"tricuspid", 400, 3.5}, {"pulmonary", 350, 3.5}};
  std::map<std::string, double> ks = {
      {"heart.pressure_offset_mmHg", 1.0},
      {"activation.T_vcp_at_1s_s", 0.30},  // Ts1 = 0.3 T
      {"activation.T_vrp_at_1s_s", 0.15},  // Ts2 - Ts1 = (0.45 - 0.3) T
      {"activation.atrial_onset_fraction", 0.92},
      {"activation.atrial_duration_fraction", 0.09},
      {"systemic.sinus.R_mmHg_s_per_ml", 0.003},
      {"systemic.sinus.C_ml_per_mmHg", 0.08},
      {"systemic.sinus.L_mmHg_s2_per_ml", 0.000062},
      {"systemic.artery.R_mmHg_s_per_ml", 0.05},
      {"systemic.artery.C_ml_per_mmHg", 1.6},
      {"systemic.artery.L_mmHg_s2_per_ml", 0.0017},
      {"systemic.arterioles_R_mmHg_s_per_ml", 0.5},
      {"systemic.capillaries_R_mmHg_s_per_ml", 0.52},
      {"systemic.veins.R_mmHg_s_per_ml", 0.075},
      {"systemic.veins.C_ml_per_mmHg", 20.5},
      {"pulmonary.sinus.R_mmHg_s_per_ml", 0.002},
      {"pulmonary.sinus.C_ml_per_mmHg", 0.18},
      {"pulmonary.sinus.L_mmHg_s2_per_ml", 0.000052},
      {"pulmonary.artery.R_mmHg_s_per_ml", 0.01},
      {"pulmonary.artery.C_ml_per_mmHg", 3.8},
      {"pulmonary.artery.L_mmHg_s2_per_ml", 0.0017},
      {"pulmonary.arterioles_R_mmHg_s_per_ml", 0.05},
      {"pulmonary.capillaries_R_mmHg_s_per_ml", 0.25},  // anselmino2015-af: 0.07
      {"pulmonary.veins.R_mmHg_s_per_ml", 0.006},
      {"pulmonary.veins.C_ml_per_mmHg", 20.5},
      {"rhythm.hr_bpm", 60.0},  // T = 1 s
      {"initial.V_la_ml", 20.0},
      {"initial.V_lv_ml", 500.0},
      {"initial.V_ra_ml", 20.0},
      {"initial.V_rv_ml", 500.0},
      {"initial.P_sas_mmHg", 100.0},
      {"initial.P_sat_mmHg", 100.0},
      {"initial.P_svn_mmHg", 0.0},
      {"initial.P_pas_mmHg", 30.0},
      {"initial.P_pat_mmHg", 30.0},
      {"initial.P_pvn_mmHg", 0.0},
      // afsim's run length for this preset (KS fixes none): periodic after ~15 beats.
      {"simulation.beats", 50.0},
      {"simulation.transient_beats", 30.0},
  };
  for (const auto& c : chambers) {
    const std::string pre = std::string("heart.") + c.name + ".";
    ks[pre + "E_active_mmHg_per_ml"] = c.E_max - c.E_min;
    ks[pre + "E_passive_mmHg_per_ml"] = c.E_min;
    ks[pre + "V0_ml"] = c.V0;
  }
  for (const auto& v : valves) {
    const std::string pre = std::string("valves.") + v.name + ".";
    ks[pre + "CQ_ml_per_s_per_sqrt_mmHg"] = v.CQ;
    ks[pre + "Kp_rad_per_s2_per_mmHg"] = 5500.0;
    ks[pre + "Kf_per_s"] = 50.0;
    ks[pre + "Kb_rad_per_s_per_ml"] = 2.0;
    ks[pre + "Kv_rad_per_s_per_ml"] = v.Kv;
    ks[pre + "theta_min_deg"] = 5.0;
    ks[pre + "theta_max_deg"] = 75.0;
  }
  const std::map<std::string, std::string> ks_words = {
      {"activation.systole_scaling", "fixed"},
      {"activation.atria_active", "true"},
      {"valves.model", "dynamic"},
      {"rhythm.kind", "fixed"},
      {"contractility.modulation", "none"},
      {"simulation.closure", "angle"},  // "auto"
  };

  const Parameters p = load_parameters(with_preset("korakianitis-shi-2006"));
  const ValueCollector got = values_of(p);
  for (const auto& [key, want] : ks) {
    ASSERT_TRUE(got.numbers.count(key)) << key;
    EXPECT_NEAR(got.numbers.at(key), want, 1e-12 * std::max(1.0, std::abs(want))) << key;
  }
  for (const auto& [key, want] : ks_words) {
    ASSERT_TRUE(got.words.count(key)) << key;
    EXPECT_EQ(got.words.at(key), want) << key;
  }
  // The table covers every key the preset may not inherit.
  for (const auto& k : parameter_keys()) {
    if (!ks_may_inherit(k)) {
      EXPECT_TRUE(ks.count(k) || ks_words.count(k)) << k << " not pinned";
    }
  }

  // KS's conserved blood volume: sum of chamber volumes + sum C P = 1327.4 ml (SPEC section 8).
  const auto& ic = p.initial;
  const double volume_ml = ic.V_la_ml + ic.V_lv_ml + ic.V_ra_ml + ic.V_rv_ml +
                           p.systemic.sinus.C_ml_per_mmHg * ic.P_sas_mmHg +
                           p.systemic.artery.C_ml_per_mmHg * ic.P_sat_mmHg +
                           p.systemic.veins.C_ml_per_mmHg * ic.P_svn_mmHg +
                           p.pulmonary.sinus.C_ml_per_mmHg * ic.P_pas_mmHg +
                           p.pulmonary.artery.C_ml_per_mmHg * ic.P_pat_mmHg +
                           p.pulmonary.veins.C_ml_per_mmHg * ic.P_pvn_mmHg;
  EXPECT_NEAR(volume_ml, 1327.4, 1e-9);
}

TEST_F(ConfigLoader, KorakianitisShiPresetSetsEveryPhysicalKeyItself) {
  // Nothing physical may come from the anselmino2015-af base: the preset file sets every key
  // except the inheritable ones, so a change to the AF calibration cannot leak into it.
  const auto file =
      lines_of(read_text(fs::path(AFSIM_SOURCE_DIR) / "presets" / "korakianitis-shi-2006.toml"));
  std::set<std::string> set_by_ks;
  for (const auto& [key, i] : toml_keys(file)) set_by_ks.insert(key);
  for (const auto& k : parameter_keys()) {
    if (!ks_may_inherit(k)) {
      EXPECT_TRUE(set_by_ks.count(k)) << k << " inherited from the base";
    }
  }
  // Layering the preset's own lines on a base whose every physical number is changed gives the
  // same parameter set: the preset does not depend on the base's physical values.
  ConfigRequest shifted_af;
  const ValueCollector af = values_of(load_parameters(with_preset("anselmino2015-af")));
  for (const auto& [key, v] : af.numbers)
    if (!ks_may_inherit(key) && key.rfind("simulation.", 0) != 0) {
      std::ostringstream o;
      o.precision(17);
      o << key << " = " << (v * 1.01 + 0.01);  // stays inside every key's range
      shifted_af.overrides.push_back(o.str());
    }
  const Parameters shifted_base = load_parameters(shifted_af);
  ConfigRequest ks_on_shifted = file_request(parameters_to_toml(shifted_base));
  for (const auto& [key, i] : toml_keys(file)) {
    if (key == "base") continue;
    const std::string& line = file[i];
    ks_on_shifted.overrides.push_back(key + " " + line.substr(line.find('=')));
  }
  const Parameters again = load_parameters(ks_on_shifted);
  EXPECT_NE(values_of(shifted_base).numbers.at("pulmonary.capillaries_R_mmHg_s_per_ml"),
            values_of(load_parameters(ConfigRequest{}))
                .numbers.at("pulmonary.capillaries_R_mmHg_s_per_ml"));
  EXPECT_EQ(parameters_to_toml(again),
            parameters_to_toml(load_parameters(with_preset("korakianitis-shi-2006"))));
}

TEST_F(ConfigLoader, AfHeartRateMustBeInsideTheEmgRange) {
  for (const char* hr :
       {"rhythm.hr_bpm = 45", "rhythm.hr_bpm = 49.4", "rhythm.hr_bpm = 161", "rhythm.hr_bpm = 170"})
    expect_error(with_overrides({hr}), {"rhythm.hr_bpm", "49.4", "160.8", "bpm"});
  for (const char* hr : {"rhythm.hr_bpm = 50", "rhythm.hr_bpm = 160"})
    EXPECT_NO_THROW(load_parameters(with_overrides({hr}))) << hr;
  // Other rhythms are not limited by the EMG law.
  EXPECT_NO_THROW(load_parameters(with_overrides({"rhythm.kind = \"nsr\"", "rhythm.hr_bpm = 45"})));
  EXPECT_NO_THROW(
      load_parameters(with_overrides({"rhythm.kind = \"fixed\"", "rhythm.hr_bpm = 170"})));
}

TEST_F(ConfigLoader, AfRateLawAdmissibleAtNoHeartRateIsAConfigError) {
  // Found by fuzz/fuzz_config (corpus/config/regression-af-rate-law-admits-no-hr.toml): the
  // std::invalid_argument of emg_admissible_hr_range_bpm escaped load_parameters.
  const ConfigRequest r = based("[rhythm]\naf_gamma_slope_per_s2 = -17\n");
  expect_error(r, {r.file->string(), "rhythm.af_cv", "af_gamma_slope_per_s2",
                   "af_gamma_intercept_per_s", "admissible at no heart rate"});
  expect_error(
      with_overrides({"rhythm.af_gamma_slope_per_s2 = 0", "rhythm.af_gamma_intercept_per_s = -1"}),
      {"af_gamma_slope_per_s2", "gamma = 0 * mu - 1 with cv", "admissible at no heart rate"});
  expect_error(with_overrides({"rhythm.af_cv = 0.05"}),
               {"rhythm.af_cv", "cv 0.05", "admissible at no heart rate"});
  expect_error(with_overrides({"rhythm.af_gamma_slope_per_s2 = -1e308",
                               "rhythm.af_gamma_intercept_per_s = 1e308"}),
               {"admissible at no heart rate"});
  // Only the AF rhythm uses the rate law.
  EXPECT_NO_THROW(load_parameters(
      with_overrides({"rhythm.kind = \"nsr\"", "rhythm.af_gamma_slope_per_s2 = -17"})));
}

TEST_F(ConfigLoader, RefractoryFloorMustBeBelowMeanRr) {
  expect_error(
      with_overrides({"rhythm.kind = \"fixed\"", "rhythm.hr_bpm = 250", "rhythm.rr_min_s = 0.3"}),
      {"rhythm.rr_min_s", "60/hr_bpm"});
}

TEST_F(ConfigLoader, SyntaxErrorsNameFileAndLine) {
  const ConfigRequest r = based("[heart.lv]\nV0_ml = 5.0\nE_active_mmHg_per_ml = = 2.5\n");
  expect_error(r, {r.file->string() + ":4", "TOML syntax error"});
  const ConfigRequest h = based("[heart.lv\n");
  expect_error(h, {h.file->string() + ":2", "TOML syntax error"});
  expect_error(with_overrides({"heart.lv.V0_ml = abc"}),
               {"--set 'heart.lv.V0_ml = abc'", "TOML syntax error"});
  expect_error(file_request("base = \"nsr\"\nbase = \"nsr\"\n"), {":2", "TOML syntax error"});
}

TEST_F(ConfigLoader, SetWithoutEquals) {
  expect_error(with_overrides({"rhythm.hr_bpm"}), {"--set 'rhythm.hr_bpm'", "KEY=VALUE"});
  expect_error(with_overrides({"rhythm.hr_bpm 90"}), {"--set 'rhythm.hr_bpm 90'", "KEY=VALUE"});
}

TEST_F(ConfigLoader, UnknownPreset) {
  expect_error(with_preset("nosuch"),
               {"unknown preset 'nosuch'", "anselmino2015-af", "nsr", "korakianitis-shi-2006"});
  expect_error(file_request("base = \"AF\"\n"), {"unknown preset 'AF'"});
  // A name with a control character (any text from --preset or Python's preset=, a base
  // string with an escape) is quoted with it as \xHH: the message stays one line (found by
  // feeding the fuzz_config corpus through Python's preset=, tests/python/test_fuzz_corpus.py).
  expect_error(with_preset("a\x01\nb"), {"unknown preset 'a\\x01\\x0Ab' (available: "});
  expect_error(file_request("base = \"a\\nb\"\n"),
               {":1: unknown preset 'a\\x0Ab' as base (did you mean "});
}

TEST_F(ConfigLoader, MissingKeyWithoutBase) {
  expect_error(file_request("[heart.lv]\nE_active_mmHg_per_ml = 2.5\n"),
               {"missing key 'heart.pressure_offset_mmHg'", "base = \"<preset>\""});
}

TEST_F(ConfigLoader, UnreadableConfigFile) {
  ConfigRequest r;
  r.file = root_ / "does-not-exist.toml";
  expect_error(r, {r.file->string(), "cannot read config file"});
}

TEST_F(ConfigLoader, DirectoryAsConfigFileIsAReadError) {
  ConfigRequest r;
  r.file = root_;
  expect_error(r, {root_.string(), "cannot read config file"});
}

// ---------------------------------------------------------------------------------------------
// load_parameters_from_text (the in-memory form of --config, used by fuzz/fuzz_config.cpp)

TEST_F(ConfigLoader, TextLoadsLikeTheSameFile) {
  const std::string text =
      "base = \"nsr\"\n[rhythm]\nhr_bpm = 90.0\n[heart.lv]\nE_passive_mmHg_per_ml = 0.1\n";
  ConfigRequest r = file_request(text);
  r.overrides = {"rhythm.hr_bpm = 95", "heart.lv.V0_ml = 3.0"};
  ConfigRequest t;
  t.overrides = r.overrides;
  const Parameters from_file = load_parameters(r);
  const Parameters from_text = load_parameters_from_text(text, "inline.toml", t);
  EXPECT_EQ(parameters_to_toml(from_text), parameters_to_toml(from_file));
  EXPECT_DOUBLE_EQ(from_text.rhythm.hr_bpm, 95.0);
  // Without base or name the source name stands for the file name, as the path does.
  EXPECT_EQ(load_parameters_from_text(parameters_to_toml(from_text), "x.toml").name, "nsr");
  ConfigRequest p;
  p.preset = "nsr";
  EXPECT_EQ(load_parameters_from_text("[rhythm]\nhr_bpm = 80.0\n", "x.toml", p).rhythm.kind,
            RhythmKind::nsr);
}

TEST_F(ConfigLoader, TextErrorsNameTheSource) {
  try {
    load_parameters_from_text("base = \"nsr\"\n[heart.lv]\nV0_ml = -1.0\n", "inline.toml");
    ADD_FAILURE() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("inline.toml:3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_parameters_from_text("", "empty.toml"), ConfigError);  // every key missing
  ConfigRequest r;
  r.file = "some.toml";
  EXPECT_THROW(load_parameters_from_text("base = \"nsr\"\n", "x.toml", r), std::invalid_argument);
}

TEST_F(ConfigLoader, FuzzDictionaryHasEveryKey) {
  const std::string dict = read_text(fs::path(AFSIM_SOURCE_DIR) / "fuzz" / "config.dict");
  ASSERT_FALSE(dict.empty());
  for (const auto& k : parameter_keys())
    EXPECT_NE(dict.find("\n\"" + k + "\"\n"), std::string::npos) << k << " not in fuzz/config.dict";
}

/// Every name of every choice table the schema uses.
struct ChoiceNameCollector {
  std::set<std::string> names;
  void number(std::string_view, std::string_view, const double&, std::string_view, const Range&) {}
  void integer(std::string_view, std::string_view, const std::int64_t&, std::string_view,
               const Range&) {}
  void seed(std::string_view, std::string_view, const std::uint64_t&) {}
  void flag(std::string_view, std::string_view, const bool&) {}
  template <class E, class T>
  void choice(std::string_view, std::string_view, const E&, const T& table) {
    for (const auto& [name, e] : table) names.emplace(name);
  }
  void text(std::string_view, std::string_view, const std::string&, TextKind) {}
};

TEST_F(ConfigLoader, FuzzDictionaryHasEveryChoiceValue) {
  const std::string dict = read_text(fs::path(AFSIM_SOURCE_DIR) / "fuzz" / "config.dict");
  ChoiceNameCollector c;
  const Parameters p;
  visit_parameters(p, c);
  EXPECT_TRUE(c.names.count("recorded") && c.names.count("ms"));  // the collector sees them
  for (const auto& n : c.names)
    EXPECT_NE(dict.find("\n\"\\\"" + n + "\\\"\"\n"), std::string::npos)
        << "\"" << n << "\" not in fuzz/config.dict";
}

// Inputs that reach known toml++ 3.3.0 bugs (fuzz/README.md): an assertion in debug builds
// and undefined behaviour in release builds, but the Debian library afsim links reports syntax
// errors, as a fixed toml++ does.
TEST_F(ConfigLoader, TableHeaderWithBadKeyStartIsASyntaxError) {
  for (const char* header : {"[+a]", "[#]", "[[[1]]]", "[ =]", "[\nx]"})
    expect_error(based(std::string(header) + "\nC_ml_per_mmHg = 1.6\n"),
                 {":2", "TOML syntax error"});
}

TEST_F(ConfigLoader, CloseBraceAsArrayValueIsASyntaxError) {
  for (const char* value : {"[}", "[1, }", "[\n# c\n}"})
    expect_error(based(std::string("[heart.lv]\nV0_ml = ") + value + "\n"), {"TOML syntax error"});
}

TEST_F(ConfigLoader, MalformedDateTimesAreSyntaxErrors) {
  expect_error(based("[heart.lv]\nV0_ml = 1979-05-27T:\n"), {":3", "TOML syntax error"});
  expect_error(based("[heart.lv]\nV0_ml = 1979-02-27 0\n"), {":3", "TOML syntax error"});
}

TEST_F(ConfigLoader, NonAsciiAfterABareKeyIsASyntaxError) {
  expect_error(based("[heart.lv]\nE_active_mm\xc3\xa9_per_ml = 2.0\n"),
               {":3", "TOML syntax error"});
  expect_error(based("[heart.l\xce\xb1]\nV0_ml = 2.0\n"), {":2", "TOML syntax error"});
}

// ---------------------------------------------------------------------------------------------
// examples/*.toml

TEST_F(ConfigLoader, EveryExampleConfigLoads) {
  const fs::path dir = fs::path(AFSIM_SOURCE_DIR) / "examples";
  std::set<std::string> seen;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".toml") continue;
    SCOPED_TRACE(e.path().string());
    seen.insert(e.path().filename().string());
    ConfigRequest r;
    r.file = e.path();
    Parameters p;
    ASSERT_NO_THROW(p = load_parameters(r));
    EXPECT_EQ(p.name, e.path().stem().string()) << "example's name = should match its file";
    // Loading the resolved dump back gives the same set.
    const std::string dump = parameters_to_toml(p);
    EXPECT_EQ(parameters_to_toml(load_parameters(file_request(dump))), dump);
  }
  for (const char* f : {"af-75bpm.toml", "nsr-75bpm.toml", "virtual-patient-stiff-lv.toml"})
    EXPECT_TRUE(seen.count(f)) << f;
}

TEST_F(ConfigLoader, ExampleConfigsSetWhatTheyDocument) {
  const fs::path dir = fs::path(AFSIM_SOURCE_DIR) / "examples";
  const Parameters af_ref = load_parameters(with_preset("anselmino2015-af"));
  ConfigRequest r;
  r.file = dir / "af-75bpm.toml";
  const Parameters af = load_parameters(r);
  EXPECT_EQ(af.rhythm.kind, RhythmKind::af);
  EXPECT_DOUBLE_EQ(af.rhythm.hr_bpm, 75.0);
  EXPECT_FALSE(af.activation.atria_active);

  r.file = dir / "nsr-75bpm.toml";
  const Parameters nsr = load_parameters(r);
  EXPECT_EQ(nsr.rhythm.kind, RhythmKind::nsr);
  EXPECT_DOUBLE_EQ(nsr.rhythm.hr_bpm, 75.0);
  EXPECT_TRUE(nsr.activation.atria_active);

  r.file = dir / "virtual-patient-stiff-lv.toml";
  const Parameters stiff = load_parameters(r);
  EXPECT_EQ(stiff.rhythm.kind, RhythmKind::af);
  EXPECT_DOUBLE_EQ(stiff.heart.lv.E_passive_mmHg_per_ml,
                   2.0 * af_ref.heart.lv.E_passive_mmHg_per_ml);
  EXPECT_DOUBLE_EQ(stiff.heart.lv.E_active_mmHg_per_ml, af_ref.heart.lv.E_active_mmHg_per_ml);
}

TEST(WithOverrides, ChangesOnlyTheKeysGivenAsTheLoaderWould) {
  ConfigRequest req;
  req.preset = "anselmino2015-af";
  const Parameters af = load_parameters(req);
  EXPECT_EQ(parameters_to_toml(afsim::with_overrides(af, {})), parameters_to_toml(af));
  req.overrides = {"rhythm.hr_bpm = 90.5", "rhythm.kind = \"nsr\""};
  const Parameters loaded = load_parameters(req);
  const Parameters overridden = afsim::with_overrides(
      af, {ConfigOverride("rhythm.hr_bpm", 90.5, "--hr"), ConfigOverride("rhythm.kind = \"nsr\"")});
  // The rhythm brings its atria here too.
  EXPECT_TRUE(overridden.activation.atria_active);
  EXPECT_EQ(parameters_to_toml(overridden), parameters_to_toml(loaded));
}

TEST(WithOverrides, RangesAreTheSchemasAndRelationsNameTheContext) {
  ConfigRequest req;
  req.preset = "anselmino2015-af";
  const Parameters af = load_parameters(req);
  const auto message = [&](double hr) {
    try {
      afsim::with_overrides(af, {ConfigOverride("rhythm.hr_bpm", hr, "AF --hr x")}, "AF --hr x");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no ConfigError");
  };
  EXPECT_EQ(message(300),
            "AF --hr x: key 'rhythm.hr_bpm' = 300 is out of range: must be [20, 250] bpm");
  EXPECT_EQ(
      message(40).rfind("AF --hr x: rhythm.hr_bpm = 40 is outside the range where the AF RR", 0),
      0u)
      << message(40);
}

TEST(WithOverrides, ARecordedSeriesThatIsNoFilePlaysOn) {
  ConfigRequest req;
  req.preset = "anselmino2015-af";
  Parameters p = load_parameters(req);
  use_recorded_series(p, std::make_shared<const RrSeries>(
                             rr_series_from_intervals({0.8, 0.9, 0.7, 0.85}, "rr", "rr")));
  const Parameters q =
      afsim::with_overrides(p, {ConfigOverride("simulation.seed", std::int64_t{7}, "seed")});
  EXPECT_EQ(q.rhythm.recorded, p.rhythm.recorded);
  EXPECT_EQ(q.rhythm.rr_file, "rr");  // not resolved against the working directory
  EXPECT_EQ(q.simulation.beats, 4);
  EXPECT_EQ(q.simulation.seed, 7u);
  EXPECT_THROW(
      afsim::with_overrides(p, {ConfigOverride("simulation.beats", std::int64_t{5}, "beats")}),
      ConfigError);
}

TEST(SetOverrides, ALineWithAControlCharacterIsNamedWhole) {
  // A NUL would end what() inside the line: the message names it as \x00 and says why.
  ConfigRequest req;
  req.overrides = {std::string("[\0a.b = 1", 9)};
  try {
    load_parameters(req);
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("--set '[\\x00a.b = 1'", 0), 0u) << m;
    EXPECT_NE(m.find("TOML syntax error"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace afsim
