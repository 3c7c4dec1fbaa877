// Frozen fixed-seed references: every case of data/regression/cases.toml (each preset and each
// switch that changes what is computed) is run for 10 transient + 20 collected beats, and the
// mean and SD of all 29 indexes, the mean RR, the count of incomplete beats and the 22 states
// sampled every 0.1 s through the first collected beat are compared with
// data/regression/reference-<method>.json.
//
// Same method as the reference: agreement to 1e-9 relative (a refactor that moves a number
// fails; the runs are deterministic, so the bound only absorbs compiler differences such as
// the -O1 sanitizer build). A number that is legitimately moved by a model change is
// regenerated with scripts/regenerate-frozen-references.sh, and the commit says which number
// moved and why.
//
// Regenerate: AFSIM_UPDATE_REFERENCES=1 test_frozen_references (what the script does).
//
// The files are read through read_frozen_case, which checks every lookup: a case or an index
// that a file lacks (cases.toml or the index catalogue grew) is a test failure naming it and the
// script, not undefined behaviour. FrozenReferenceReading tests that reading on small
// hand-written files.
#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "afsim/analysis/index_catalog.hpp"
#include "afsim/input/config_loader.hpp"
#include "afsim/model/circulation.hpp"
#include "afsim/output/atomic_file.hpp"
#include "afsim/simulation/run.hpp"
#include "afsim/version.hpp"
#include "support/temp_dir_fixture.hpp"

namespace afsim {
namespace {

const std::filesystem::path kDataDir = std::filesystem::path(AFSIM_SOURCE_DIR) / "data/regression";
constexpr std::int64_t kTransientBeats = 10;
constexpr std::int64_t kCollectedBeats = 20;
constexpr double kTraceDt_s = 0.1;

// Same method: 1e-9 relative to the value, or to a floor where the value is near zero (an SD of a
// periodic run is solver noise; a leaflet at rest has omega = 0 exactly).
constexpr double kSameMethodRelative = 1e-9;
constexpr double kSdFloorRelativeToMean = 1e-6;
constexpr double kTraceFloorRelativeToScale = 1e-3;

struct Case {
  std::string name;
  std::string preset;
  std::vector<std::string> overrides;
  std::vector<std::string> methods;  ///< the methods it applies to; empty: every method
};

// CTest lists a parameterised test with its parameter: the case's name, not its bytes.
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

std::vector<Case> load_cases() {
  const toml::table t = toml::parse_file((kDataDir / "cases.toml").string());
  std::vector<Case> cases;
  const toml::array* arr = t["case"].as_array();
  if (!arr) throw std::runtime_error("cases.toml: no [[case]] entries");
  for (const toml::node& n : *arr) {
    const toml::table& c = *n.as_table();
    Case k;
    k.name = c["name"].value<std::string>().value();
    k.preset = c["preset"].value<std::string>().value();
    if (const toml::array* s = c["set"].as_array())
      for (const toml::node& v : *s) k.overrides.push_back(v.value<std::string>().value());
    if (const toml::array* m = c["methods"].as_array())
      for (const toml::node& v : *m) k.methods.push_back(v.value<std::string>().value());
    cases.push_back(std::move(k));
  }
  return cases;
}

/// Every solution method the library offers, each with its own reference file.
struct Method {
  std::string name;
  std::vector<std::string> overrides;
};

/// Whether case c runs with method m (cases.toml's `methods`; every method when absent).
bool applies(const Case& c, const Method& m) {
  return c.methods.empty() ||
         std::find(c.methods.begin(), c.methods.end(), m.name) != c.methods.end();
}
std::vector<Method> methods() {
  // Each at the tolerances it is validated at: rodas4 at the preset's, CVODES (the reference)
  // and the others at rtol 1e-5, atol 3e-6 (docs/model-choices.md, "Integration method").
  const std::vector<std::string> tight = {"solver.rtol = 1e-5", "solver.atol = 3e-6"};
  auto with = [&](const char* method, bool tighten) {
    std::vector<std::string> o = {std::string("solver.method = \"") + method + "\""};
    if (tighten) o.insert(o.end(), tight.begin(), tight.end());
    return Method{method, o};
  };
  return {with("cvodes", true), with("rodas4", false), with("rodas5p", true), with("dopri5", true)};
}

class TraceRecorder final : public TraceSink {
 public:
  void sample(double t_s, const State& y, const AlgebraicQuantities&) override {
    t.push_back(t_s);
    states.push_back(y);
  }
  std::vector<double> t;
  std::vector<State> states;
};

Parameters case_parameters(const Case& c, const Method& m) {
  ConfigRequest req;
  req.preset = c.preset;
  req.overrides.assign(c.overrides.begin(), c.overrides.end());
  req.overrides.push_back("simulation.transient_beats = " + std::to_string(kTransientBeats));
  req.overrides.push_back("simulation.beats = " + std::to_string(kCollectedBeats));
  for (const auto& o : m.overrides) req.overrides.push_back(o);
  return load_parameters(req);
}

nlohmann::json run_case(const Case& c, const Method& m) {
  const Parameters p = case_parameters(c, m);
  TraceRecorder trace;
  RunOptions opt;
  opt.trace = &trace;
  opt.trace_beats = 1;
  opt.trace_dt_s = kTraceDt_s;
  const RunSummary s = run_simulation(p, opt);

  nlohmann::json j;
  j["preset"] = c.preset;
  j["set"] = c.overrides;
  for (std::size_t i = 0; i < kIndexCount; ++i) {
    const auto& info = index_catalog()[i];
    j["indexes"][std::string(info.key)] = {{"mean", s.indexes[i].mean}, {"sd", s.indexes[i].sd}};
  }
  j["rr_mean_s"] = s.rr_mean_s;
  j["incomplete_beats"] = s.incomplete_beats;
  j["trace"]["t_s"] = trace.t;
  for (std::size_t k = 0; k < kStateCount; ++k) {
    std::vector<double> col;
    for (const State& y : trace.states) col.push_back(y[k]);
    j["trace"][std::string(state_names()[k])] = col;
  }
  return j;
}

std::filesystem::path reference_path(const Method& m) {
  return kDataDir / ("reference-" + m.name + ".json");
}

// Reading a reference file. Every lookup is checked: a case or an index that the file lacks
// (cases.toml or the index catalogue grew, the file was not regenerated) is a test failure that
// names what is missing and the script that regenerates the files, never an exception or
// undefined behaviour (operator[] of a const json on a missing key).
constexpr const char* kRegenerate =
    "Regenerate the references with scripts/regenerate-frozen-references.sh (and say in the "
    "commit which number moved and why)";

/// The numbers of one case (of a reference file or of a run).
struct FrozenCase {
  struct MeanSd {
    double mean = 0, sd = 0;
  };
  std::array<MeanSd, kIndexCount> indexes{};  ///< index_catalog() order
  double rr_mean_s = 0;
  std::int64_t incomplete_beats = 0;
  std::vector<double> t_s;
  std::array<std::vector<double>, kStateCount> trace;  ///< state_names() order
};

/// Member `key` of `j`, or null when j is not an object or has no such member.
const nlohmann::json* member(const nlohmann::json& j, const std::string& key) {
  if (!j.is_object()) return nullptr;
  const auto it = j.find(key);
  return it == j.end() ? nullptr : &*it;
}

/// Collects what is missing or malformed while a case is read.
class Problems {
 public:
  explicit Problems(std::string where) : where_(std::move(where)) {}
  void add(const std::string& p) {
    if (std::find(list_.begin(), list_.end(), p) == list_.end()) list_.push_back(p);
  }
  /// Member `path` (a chain of keys) of `j` as a number into `out`, or a problem.
  void number(const nlohmann::json& j, std::initializer_list<std::string> path, double& out) {
    const nlohmann::json* v = &j;
    std::string name;
    for (const std::string& key : path) {
      name += (name.empty() ? "" : ".") + key;
      v = member(*v, key);
      if (!v) return add("no " + name);
    }
    if (v->is_null()) return add(name + " is null (NaN when it was written)");
    if (!v->is_number()) return add(name + " is not a number");
    out = v->get<double>();
  }
  /// `j` as an array of numbers of length `n` (any length if n < 0), or a problem.
  void numbers(const nlohmann::json* j, const std::string& name, std::ptrdiff_t n,
               std::vector<double>& out) {
    if (!j) return add("no " + name);
    if (!j->is_array()) return add(name + " is not an array");
    if (n >= 0 && j->size() != static_cast<std::size_t>(n))
      return add(name + " has " + std::to_string(j->size()) + " samples, not " + std::to_string(n));
    out.clear();
    for (const nlohmann::json& v : *j) {
      if (!v.is_number()) return add(name + " has an element that is not a number");
      out.push_back(v.get<double>());
    }
  }
  ::testing::AssertionResult result() const {
    if (list_.empty()) return ::testing::AssertionSuccess();
    auto failure = ::testing::AssertionFailure();
    failure << where_ << ": ";
    constexpr std::size_t kShown = 8;
    for (std::size_t i = 0; i < list_.size() && i < kShown; ++i)
      failure << (i ? "; " : "") << list_[i];
    if (list_.size() > kShown) failure << "; and " << list_.size() - kShown << " more";
    return failure << ". " << kRegenerate;
  }

 private:
  std::string where_;
  std::vector<std::string> list_;
};

/// The numbers of case object `c`; `where` names it in a failure.
::testing::AssertionResult read_case_numbers(const nlohmann::json& c, const std::string& where,
                                             FrozenCase& out) {
  Problems problems(where);
  if (!c.is_object()) {
    problems.add("not a JSON object");
    return problems.result();
  }
  for (std::size_t i = 0; i < kIndexCount; ++i) {
    const std::string key(index_catalog()[i].key);
    problems.number(c, {"indexes", key, "mean"}, out.indexes[i].mean);
    problems.number(c, {"indexes", key, "sd"}, out.indexes[i].sd);
  }
  problems.number(c, {"rr_mean_s"}, out.rr_mean_s);
  double incomplete = -1;
  problems.number(c, {"incomplete_beats"}, incomplete);
  out.incomplete_beats = static_cast<std::int64_t>(incomplete);
  const nlohmann::json* trace = member(c, "trace");
  if (!trace) {
    problems.add("no trace");
  } else {
    problems.numbers(member(*trace, "t_s"), "trace.t_s", -1, out.t_s);
    const auto n = static_cast<std::ptrdiff_t>(out.t_s.size());
    for (std::size_t k = 0; k < kStateCount; ++k) {
      const std::string name(state_names()[k]);
      problems.numbers(member(*trace, name), "trace." + name, n, out.trace[k]);
    }
  }
  return problems.result();
}

/// Case `name` of the parsed reference file `file`.
::testing::AssertionResult read_frozen_case(const nlohmann::json& ref, const std::string& name,
                                            const std::string& file, FrozenCase& out) {
  const nlohmann::json* cases = member(ref, "cases");
  if (!cases || !cases->is_object())
    return ::testing::AssertionFailure() << file << " has no \"cases\" object. " << kRegenerate;
  const nlohmann::json* c = member(*cases, name);
  if (!c)
    return ::testing::AssertionFailure()
           << "no frozen reference for case '" << name << "' in " << file
           << " (a case of data/regression/cases.toml that the file lacks). " << kRegenerate;
  return read_case_numbers(*c, file + ", case '" + name + "'", out);
}

/// The names of the cases of the parsed reference file `file`.
::testing::AssertionResult reference_case_names(const nlohmann::json& ref, const std::string& file,
                                                std::vector<std::string>& names) {
  const nlohmann::json* cases = member(ref, "cases");
  if (!cases || !cases->is_object())
    return ::testing::AssertionFailure() << file << " has no \"cases\" object. " << kRegenerate;
  names.clear();
  for (const auto& [name, value] : cases->items()) names.push_back(name);
  return ::testing::AssertionSuccess();
}

/// Parses reference file `path` into `out` (no exception: an unreadable or malformed file is a
/// failure).
::testing::AssertionResult load_reference_file(const std::filesystem::path& path,
                                               nlohmann::json& out) {
  std::ifstream in(path);
  if (!in) return ::testing::AssertionFailure() << "cannot read " << path << ". " << kRegenerate;
  out = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (out.is_discarded())
    return ::testing::AssertionFailure() << path << " is not valid JSON. " << kRegenerate;
  return ::testing::AssertionSuccess();
}

bool update_mode() {
  const char* v = std::getenv("AFSIM_UPDATE_REFERENCES");
  return v && *v && std::string(v) != "0";
}

::testing::AssertionResult close(double actual, double expected, double scale, double rel,
                                 const std::string& what) {
  const double tol = rel * std::fmax(std::fabs(expected), scale);
  if (std::fabs(actual - expected) <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << what << ": " << actual << " vs frozen " << expected << " (difference "
         << actual - expected << ", allowed " << tol << ")";
}

/// Field-by-field comparison of a run with its reference at relative tolerance `rel`.
void expect_matches(const FrozenCase& run, const FrozenCase& ref, double rel, const Parameters& p) {
  for (std::size_t i = 0; i < kIndexCount; ++i) {
    const std::string key(index_catalog()[i].key);
    const double mean_ref = ref.indexes[i].mean;
    EXPECT_TRUE(close(run.indexes[i].mean, mean_ref, 0.0, rel, "mean " + key));
    EXPECT_TRUE(close(run.indexes[i].sd, ref.indexes[i].sd,
                      kSdFloorRelativeToMean * std::fabs(mean_ref), rel, "sd " + key));
  }
  EXPECT_EQ(run.incomplete_beats, ref.incomplete_beats);
  EXPECT_TRUE(close(run.rr_mean_s, ref.rr_mean_s, 0.0, rel, "rr_mean_s"));
  ASSERT_EQ(run.t_s.size(), ref.t_s.size()) << "trace sample count";
  for (std::size_t k = 0; k < kStateCount; ++k) {
    const std::string name(state_names()[k]);
    const double scale = kTraceFloorRelativeToScale * typical_magnitude(p.solver.state_scale, k);
    for (std::size_t s = 0; s < ref.t_s.size(); ++s)
      EXPECT_TRUE(close(run.trace[k][s], ref.trace[k][s], scale, rel,
                        name + " at t = " + std::to_string(ref.t_s[s]) + " s"));
  }
}

class FrozenReference : public ::testing::TestWithParam<Case> {};

TEST_P(FrozenReference, SameMethodAgreesTo1e9) {
  if (update_mode()) GTEST_SKIP() << "AFSIM_UPDATE_REFERENCES is set: writing, not comparing";
  const Case& c = GetParam();
  for (const Method& m : methods()) {
    if (!applies(c, m)) continue;
    SCOPED_TRACE("method " + m.name);
    nlohmann::json file;
    ASSERT_TRUE(load_reference_file(reference_path(m), file));
    FrozenCase ref, run;
    ASSERT_TRUE(read_frozen_case(file, c.name, reference_path(m).string(), ref));
    ASSERT_TRUE(read_case_numbers(run_case(c, m), "this run of case '" + c.name + "'", run));
    expect_matches(run, ref, kSameMethodRelative, case_parameters(c, m));
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, FrozenReference, ::testing::ValuesIn(load_cases()),
                         [](const ::testing::TestParamInfo<Case>& param) {
                           std::string n = param.param.name;
                           for (char& ch : n)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return n;
                         });

TEST(FrozenReferences, EveryReferenceCaseIsStillACase) {
  // A case removed from cases.toml must also leave the reference files (no stale numbers).
  const std::vector<Case> cases = load_cases();
  for (const Method& m : methods()) {
    if (update_mode()) GTEST_SKIP();
    nlohmann::json ref;
    ASSERT_TRUE(load_reference_file(reference_path(m), ref));
    std::vector<std::string> names;
    ASSERT_TRUE(reference_case_names(ref, reference_path(m).string(), names));
    for (const std::string& name : names) {
      bool found = false;
      for (const Case& c : cases) found = found || (c.name == name && applies(c, m));
      EXPECT_TRUE(found) << "reference-" << m.name << ".json has case '" << name
                         << "' that cases.toml no longer lists for " << m.name;
    }
  }
}

// Different methods at their tolerances agree with CVODES (the reference method) to what
// the tolerances allow, not to 1e-9. The frozen references of each method are compared with
// each other (each run already matches its own reference to 1e-9 above). Bounds per method:
// the worst relative difference measured over all cases (printed by this test), with margin.
struct CrossBound {
  const char* method;
  double mean_relative;
  double sd_relative;
};
// Measured (2026-12-16): worst mean / SD difference over the 15 cases, 20 beats each
//   rodas4 (1e-4)     3.5e-3 / 5.9e-2  (P_lves with ideal valves, flow closure; the dynamic-
//                                       valve cases <= 1.1e-3, SW at 130 bpm)
//   rodas5p (1e-5)    1.4e-3 / 5.3e-2   dopri5 (1e-5) 4.6e-3 / 4.1e-2
// (an end-systole on the zero of dP_ao with ideal valves is the instant most sensitive to the
// solution's error: docs/model-choices.md, "Integration method").
// The worst SD is round-off spread, not a property of the method (2026-12-25): rodas4 on
// korakianitis-shi-2006-ideal-valves gives 0.063, 0.065, 0.077, 0.079 and 0.109 with rtol
// 0.9999e-4, 1.0001e-4, 1.00001e-4, 0.99999e-4 and 1e-4 (the static sparse LU; 0.069 with the
// run-time one), and CVODES at rtol 1e-7 gives 0.055 against this CVODES reference: the SDs of
// that periodic run are on the scale of the reference's own error. The bound covers that spread.
constexpr CrossBound kCrossBounds[] = {
    {"rodas4", 5e-3, 1.5e-1},
    {"rodas5p", 3e-3, 1e-1},
    {"dopri5", 1e-2, 2e-1},
};

TEST(FrozenReferences, OneStepMethodsAgreeWithCvodes) {
  if (update_mode()) GTEST_SKIP();
  const Method cvodes{"cvodes", {}};
  nlohmann::json cv;
  ASSERT_TRUE(load_reference_file(reference_path(cvodes), cv));
  for (const CrossBound& b : kCrossBounds) {
    const Method method{b.method, {}};
    nlohmann::json other;
    ASSERT_TRUE(load_reference_file(reference_path(method), other));
    double worst_mean = 0, worst_sd = 0;
    std::string where_mean, where_sd;
    for (const Case& c : load_cases()) {
      if (!applies(c, cvodes) || !applies(c, method)) continue;
      FrozenCase r0, r1;
      ASSERT_TRUE(read_frozen_case(cv, c.name, reference_path(cvodes).string(), r0));
      ASSERT_TRUE(read_frozen_case(other, c.name, reference_path(method).string(), r1));
      for (std::size_t i = 0; i < kIndexCount; ++i) {
        const std::string key(index_catalog()[i].key);
        const double m0 = r0.indexes[i].mean, m1 = r1.indexes[i].mean;
        const double s0 = r0.indexes[i].sd, s1 = r1.indexes[i].sd;
        const double em = std::fabs(m1 - m0) / std::fabs(m0);
        // SDs far below 1 % of the mean (periodic runs: the decaying transient) on the scale of 1 %
        // of the mean.
        const double es = std::fabs(s1 - s0) / std::fmax(std::fabs(s0), 1e-2 * std::fabs(m0));
        if (em > worst_mean) worst_mean = em, where_mean = c.name + " " + key;
        if (es > worst_sd) worst_sd = es, where_sd = c.name + " " + key;
      }
    }
    std::printf("%-8s vs cvodes: worst mean %.3e (%s), worst sd %.3e (%s)\n", b.method, worst_mean,
                where_mean.c_str(), worst_sd, where_sd.c_str());
    EXPECT_LT(worst_mean, b.mean_relative) << b.method << ": " << where_mean;
    EXPECT_LT(worst_sd, b.sd_relative) << b.method << ": " << where_sd;
  }
}

TEST(FrozenReferences, Regenerate) {
  if (!update_mode()) GTEST_SKIP() << "set AFSIM_UPDATE_REFERENCES=1 to rewrite the references";
  for (const Method& m : methods()) {
    nlohmann::json out;
    out["afsim_version"] = kVersion;
    out["method"] = m.name;
    out["generated_by"] = "scripts/regenerate-frozen-references.sh";
    out["transient_beats"] = kTransientBeats;
    out["collected_beats"] = kCollectedBeats;
    out["trace_dt_s"] = kTraceDt_s;
    for (const Case& c : load_cases())
      if (applies(c, m)) out["cases"][c.name] = run_case(c, m);
    write_file_atomically(reference_path(m), out.dump(1) + "\n");
  }
}

// The reading of a reference file (read_frozen_case and the functions it uses) on small
// hand-written files: a complete case is read back number for number; a case, an index, a
// member or a trace column that the file lacks, or a value that is not a number, is a failure
// whose message names it and scripts/regenerate-frozen-references.sh.
class FrozenReferenceReading : public testing_support::TempDirFixture {
 protected:
  /// A complete case: index i has mean 1 + i and sd i/2; RR 0.8 s, 2 incomplete beats; the
  /// trace has t = 0 and 0.1 s, and state k the samples k and k + 0.5.
  static nlohmann::json complete_case() {
    nlohmann::json c;
    for (std::size_t i = 0; i < kIndexCount; ++i)
      c["indexes"][std::string(index_catalog()[i].key)] = {{"mean", 1.0 + static_cast<double>(i)},
                                                           {"sd", 0.5 * static_cast<double>(i)}};
    c["rr_mean_s"] = 0.8;
    c["incomplete_beats"] = 2;
    c["trace"]["t_s"] = {0.0, 0.1};
    for (std::size_t k = 0; k < kStateCount; ++k)
      c["trace"][std::string(state_names()[k])] = {static_cast<double>(k),
                                                   static_cast<double>(k) + 0.5};
    return c;
  }
  /// Writes `j` (or `text`) to a file and reads it back through load_reference_file.
  std::filesystem::path write(const std::string& text) {
    const std::filesystem::path path = root_ / "reference-test.json";
    std::ofstream(path) << text;
    return path;
  }
  /// The failure message of reading case `name` of file `j`, "" if it was read.
  std::string read_failure(const nlohmann::json& j, const std::string& name) {
    const std::filesystem::path path = write(j.dump(1));
    nlohmann::json parsed;
    const ::testing::AssertionResult loaded = load_reference_file(path, parsed);
    if (!loaded) return loaded.message();
    FrozenCase out;
    const ::testing::AssertionResult r = read_frozen_case(parsed, name, path.string(), out);
    return r ? "" : r.message();
  }
};

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}
constexpr const char* kScript = "scripts/regenerate-frozen-references.sh";

TEST_F(FrozenReferenceReading, ACompleteCaseIsReadBackNumberForNumber) {
  nlohmann::json file;
  file["cases"]["good"] = complete_case();
  const std::filesystem::path path = write(file.dump(1));
  nlohmann::json parsed;
  ASSERT_TRUE(load_reference_file(path, parsed));
  FrozenCase c;
  ASSERT_TRUE(read_frozen_case(parsed, "good", path.string(), c));
  EXPECT_EQ(c.indexes[0].mean, 1.0);
  EXPECT_EQ(c.indexes[3].mean, 4.0);
  EXPECT_EQ(c.indexes[3].sd, 1.5);
  EXPECT_EQ(c.indexes[kIndexCount - 1].sd, 0.5 * static_cast<double>(kIndexCount - 1));
  EXPECT_EQ(c.rr_mean_s, 0.8);
  EXPECT_EQ(c.incomplete_beats, 2);
  EXPECT_EQ(c.t_s, (std::vector<double>{0.0, 0.1}));
  EXPECT_EQ(c.trace[state::V_lv], (std::vector<double>{1.0, 1.5}));
  EXPECT_EQ(c.trace[state::omega_po], (std::vector<double>{21.0, 21.5}));
  std::vector<std::string> names;
  ASSERT_TRUE(reference_case_names(parsed, path.string(), names));
  EXPECT_EQ(names, std::vector<std::string>{"good"});
}

TEST_F(FrozenReferenceReading, AMissingCaseIsAFailureNamingItAndTheScript) {
  // A case added to cases.toml that the files do not have yet.
  nlohmann::json file;
  file["cases"]["good"] = complete_case();
  const std::string m = read_failure(file, "af-new");
  EXPECT_TRUE(contains(m, "no frozen reference for case 'af-new'")) << m;
  EXPECT_TRUE(contains(m, "reference-test.json")) << m;
  EXPECT_TRUE(contains(m, kScript)) << m;
}

TEST_F(FrozenReferenceReading, AMissingIndexIsAFailureNamingItAndTheScript) {
  // An index added to the catalogue that the file does not have yet (here: one removed from
  // the file), and a member missing in another index.
  const std::string added(index_catalog()[5].key);
  const std::string other(index_catalog()[0].key);
  nlohmann::json c = complete_case();
  c["indexes"].erase(added);
  c["indexes"][other].erase("sd");
  nlohmann::json file;
  file["cases"]["partial"] = c;
  const std::string m = read_failure(file, "partial");
  EXPECT_TRUE(contains(m, "case 'partial'")) << m;
  EXPECT_TRUE(contains(m, "no indexes." + added)) << m;
  EXPECT_TRUE(contains(m, "no indexes." + other + ".sd")) << m;
  EXPECT_FALSE(contains(m, "no indexes." + added + "; no indexes." + added)) << "once: " << m;
  EXPECT_TRUE(contains(m, kScript)) << m;
}

TEST_F(FrozenReferenceReading, AMalformedValueOrTraceIsAFailure) {
  const std::string key(index_catalog()[2].key);
  const std::string last(state_names()[kStateCount - 1]);
  const std::string first(state_names()[0]);
  nlohmann::json c = complete_case();
  c["indexes"][key]["mean"] = "12.5";
  c["rr_mean_s"] = nullptr;
  c["trace"][last] = {1.0};
  c["trace"].erase(first);
  c.erase("incomplete_beats");
  nlohmann::json file;
  file["cases"]["bad"] = c;
  const std::string m = read_failure(file, "bad");
  EXPECT_TRUE(contains(m, "indexes." + key + ".mean is not a number")) << m;
  EXPECT_TRUE(contains(m, "rr_mean_s is null")) << m;
  EXPECT_TRUE(contains(m, "trace." + last + " has 1 samples, not 2")) << m;
  EXPECT_TRUE(contains(m, "no trace." + first)) << m;
  EXPECT_TRUE(contains(m, "no incomplete_beats")) << m;
  EXPECT_TRUE(contains(m, kScript)) << m;
}

TEST_F(FrozenReferenceReading, AFileWithoutCasesOrNotJsonIsAFailure) {
  nlohmann::json no_cases;
  no_cases["method"] = "cvodes";
  std::string m = read_failure(no_cases, "af-50");
  EXPECT_TRUE(contains(m, "has no \"cases\" object")) << m;
  EXPECT_TRUE(contains(m, kScript)) << m;
  std::vector<std::string> names;
  const ::testing::AssertionResult listed = reference_case_names(no_cases, "x.json", names);
  EXPECT_FALSE(listed);
  EXPECT_TRUE(contains(listed.message(), kScript));

  nlohmann::json parsed;
  const ::testing::AssertionResult bad = load_reference_file(write("{\"cases\": {"), parsed);
  EXPECT_FALSE(bad);
  EXPECT_TRUE(contains(bad.message(), "is not valid JSON")) << bad.message();
  const ::testing::AssertionResult absent = load_reference_file(root_ / "absent.json", parsed);
  EXPECT_FALSE(absent);
  EXPECT_TRUE(contains(absent.message(), "cannot read")) << absent.message();
  EXPECT_TRUE(contains(absent.message(), kScript)) << absent.message();
}

}  // namespace
}  // namespace afsim
