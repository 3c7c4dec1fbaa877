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
#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "afsim/analysis/index_catalog.hpp"
#include "afsim/input/config_loader.hpp"
#include "afsim/model/circulation.hpp"
#include "afsim/output/atomic_file.hpp"
#include "afsim/simulation/run.hpp"
#include "afsim/version.hpp"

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
    cases.push_back(std::move(k));
  }
  return cases;
}

/// Every solution method the library offers, each with its own reference file.
struct Method {
  std::string name;
  std::vector<std::string> overrides;
};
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

nlohmann::json load_reference(const Method& m) {
  std::ifstream in(reference_path(m));
  if (!in) throw std::runtime_error("cannot read " + reference_path(m).string());
  return nlohmann::json::parse(in);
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
void expect_matches(const nlohmann::json& run, const nlohmann::json& ref, double rel,
                    const Parameters& p) {
  for (std::size_t i = 0; i < kIndexCount; ++i) {
    const std::string key(index_catalog()[i].key);
    const double mean_ref = ref["indexes"][key]["mean"];
    const double sd_ref = ref["indexes"][key]["sd"];
    EXPECT_TRUE(close(run["indexes"][key]["mean"], mean_ref, 0.0, rel, "mean " + key));
    EXPECT_TRUE(close(run["indexes"][key]["sd"], sd_ref,
                      kSdFloorRelativeToMean * std::fabs(mean_ref), rel, "sd " + key));
  }
  EXPECT_EQ(run["incomplete_beats"], ref["incomplete_beats"]);
  EXPECT_TRUE(close(run["rr_mean_s"], ref["rr_mean_s"], 0.0, rel, "rr_mean_s"));
  const auto& t_run = run["trace"]["t_s"];
  const auto& t_ref = ref["trace"]["t_s"];
  ASSERT_EQ(t_run.size(), t_ref.size()) << "trace sample count";
  for (std::size_t k = 0; k < kStateCount; ++k) {
    const std::string name(state_names()[k]);
    const double scale = kTraceFloorRelativeToScale * typical_magnitude(p.solver.state_scale, k);
    for (std::size_t s = 0; s < t_ref.size(); ++s)
      EXPECT_TRUE(close(run["trace"][name][s], ref["trace"][name][s], scale, rel,
                        name + " at t = " + std::to_string(t_ref[s].get<double>()) + " s"));
  }
}

class FrozenReference : public ::testing::TestWithParam<Case> {};

TEST_P(FrozenReference, SameMethodAgreesTo1e9) {
  if (update_mode()) GTEST_SKIP() << "AFSIM_UPDATE_REFERENCES is set: writing, not comparing";
  const Case& c = GetParam();
  for (const Method& m : methods()) {
    SCOPED_TRACE("method " + m.name);
    const nlohmann::json ref = load_reference(m);
    ASSERT_TRUE(ref["cases"].contains(c.name))
        << "no frozen reference for case '" << c.name << "' in " << reference_path(m)
        << " (run scripts/regenerate-frozen-references.sh)";
    expect_matches(run_case(c, m), ref["cases"][c.name], kSameMethodRelative,
                   case_parameters(c, m));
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
    const nlohmann::json ref = load_reference(m);
    for (const auto& [name, value] : ref["cases"].items()) {
      bool found = false;
      for (const Case& c : cases) found = found || c.name == name;
      EXPECT_TRUE(found) << "reference-" << m.name << ".json has case '" << name
                         << "' that cases.toml no longer lists";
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
constexpr CrossBound kCrossBounds[] = {
    {"rodas4", 5e-3, 1e-1},
    {"rodas5p", 3e-3, 1e-1},
    {"dopri5", 1e-2, 2e-1},
};

TEST(FrozenReferences, OneStepMethodsAgreeWithCvodes) {
  if (update_mode()) GTEST_SKIP();
  const nlohmann::json cv = load_reference({"cvodes", {}});
  for (const CrossBound& b : kCrossBounds) {
    const nlohmann::json other = load_reference({b.method, {}});
    double worst_mean = 0, worst_sd = 0;
    std::string where_mean, where_sd;
    for (const Case& c : load_cases()) {
      const auto& r0 = cv["cases"][c.name]["indexes"];
      const auto& r1 = other["cases"][c.name]["indexes"];
      for (std::size_t i = 0; i < kIndexCount; ++i) {
        const std::string key(index_catalog()[i].key);
        const double m0 = r0[key]["mean"], m1 = r1[key]["mean"];
        const double s0 = r0[key]["sd"], s1 = r1[key]["sd"];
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
    for (const Case& c : load_cases()) out["cases"][c.name] = run_case(c, m);
    write_file_atomically(reference_path(m), out.dump(1) + "\n");
  }
}

}  // namespace
}  // namespace afsim
