// Sweep designs: the CSV format and its errors (FILE:LINE:COLUMN), the generated grid and Latin
// hypercube, and the parameters of a case (src/afsim/sweep/design.hpp, case_parameters.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "afsim/sweep/case_parameters.hpp"
#include "afsim/sweep/design.hpp"

namespace afsim {
namespace {

std::string design_error(const std::string& text) {
  try {
    parse_design_csv(text, "d.csv");
  } catch (const DesignError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string case_error(const std::string& text, std::size_t row = 0) {
  const Design d = parse_design_csv(text, "d.csv");
  try {
    case_parameters({}, d, row);
  } catch (const DesignError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(DesignCsv, ReadsHeaderRowsCommentsAndCrlf) {
  const Design d = parse_design_csv(
      "\xEF\xBB\xBFhr, heart.lv.E_active_mmHg_per_ml ,rhythm\r\n# a comment\r\n\r\n70,2.5,af\r\n"
      "90, 3 ,\"nsr\"\n",
      "d.csv");
  ASSERT_EQ(d.columns.size(), 3u);
  EXPECT_EQ(d.columns[1], "heart.lv.E_active_mmHg_per_ml");
  ASSERT_EQ(d.rows.size(), 2u);
  EXPECT_EQ(d.rows[1][1], "3");
  EXPECT_EQ(d.rows[1][2], "\"nsr\"");
  EXPECT_EQ(d.lines, (std::vector<std::size_t>{4, 5}));
  const Design back = parse_design_csv(design_to_csv(d), "again.csv");
  EXPECT_EQ(back.columns, d.columns);
  EXPECT_EQ(back.rows, d.rows);
}

// A CR around a cell is whitespace, as a space or a tab: "70,1\r\r\n" (a file converted to CRLF
// twice) is the case 70,1, not the TOML text "1\r"; design_to_csv wrote that cell back as the
// line's CRLF, so design.csv read back another design (found by fuzz_sweep_design).
TEST(DesignCsv, CarriageReturnsAroundACellAreWhitespace) {
  const Design d = parse_design_csv("hr,seed\r\r\n70,1\r\r\n\r\n80 \r,\t2\r\n51\t\r,3\n", "d.csv");
  EXPECT_EQ(d.columns, (std::vector<std::string>{"hr", "seed"}));
  EXPECT_EQ(d.rows, (std::vector<std::vector<std::string>>{{"70", "1"}, {"80", "2"}, {"51", "3"}}));
  EXPECT_EQ(d.lines, (std::vector<std::size_t>{2, 4, 5}));
  const Design back = parse_design_csv(design_to_csv(d), "again.csv");
  EXPECT_EQ(back.columns, d.columns);
  EXPECT_EQ(back.rows, d.rows);
  EXPECT_EQ(design_error("hr,seed\n70,\r\r\n"), "d.csv:2:2: empty value for 'seed'");
}

TEST(DesignCsv, MalformedFilesNameLineAndColumn) {
  EXPECT_EQ(design_error("hr,heart.lv.E_activ_mmHg_per_ml\n70,2\n"),
            "d.csv:1:2: unknown key 'heart.lv.E_activ_mmHg_per_ml' (did you mean "
            "'heart.lv.E_active_mmHg_per_ml'?) (columns are configuration keys or hr, rhythm, "
            "seed, beats, preset)");
  EXPECT_EQ(design_error("hr,seed\n70,1\n80\n"), "d.csv:3:2: 1 cell, but the header has 2");
  EXPECT_EQ(design_error("hr,seed\n70,1,5\n"), "d.csv:2:3: 3 cells, but the header has 2");
  EXPECT_EQ(design_error("hr,seed\n70,\n"), "d.csv:2:2: empty value for 'seed'");
  EXPECT_EQ(design_error("hr,rhythm.hr_bpm\n70,80\n"),
            "d.csv:1:2: column 'rhythm.hr_bpm' sets rhythm.hr_bpm again (column 1: 'hr')");
  EXPECT_EQ(design_error("hr\n"), "d.csv:2: no cases (one line per case)");
}

TEST(CaseParameters, BadValuesNameTheCellWithTheLoadersMessage) {
  EXPECT_EQ(case_error("hr,heart.lv.E_active_mmHg_per_ml\n70,2.5\n80,-1\n", 1),
            "d.csv:3:2: key 'heart.lv.E_active_mmHg_per_ml' = -1 is out of range: must be >= 0 "
            "mmHg/ml");
  EXPECT_EQ(case_error("seed,systemic.artery.C_ml_per_mmHg\n1,\"big\"\n"),
            "d.csv:2:2: key 'systemic.artery.C_ml_per_mmHg' must be a number (ml/mmHg), got a "
            "string");
  EXPECT_EQ(case_error("seed,beats\n1,2.5\n"),
            "d.csv:2:2: key 'simulation.beats' must be an integer, got a float");
  EXPECT_EQ(case_error("seed,heart.lv.V0_ml\n1,abc\n"),
            "d.csv:2:2: TOML syntax error: Error while parsing value: could not determine value "
            "type");
  // A relation (the AF law's range of heart rates) names the column of its key.
  EXPECT_EQ(case_error("seed,hr\n1,45\n").substr(0, 30), "d.csv:2:2: rhythm.hr_bpm = 45 ");
  EXPECT_EQ(case_error("preset,hr\nnosuch,70\n"),
            "d.csv:2:1: unknown preset 'nosuch' (available: anselmino2015-af, nsr, "
            "korakianitis-shi-2006)");
}

// A control character in a quoted column name or cell (which the message quotes) is written as
// \xHH: the message stays one line of text, and whole (as fuzz_sweep_design requires).
TEST(DesignCsv, ControlCharactersInMessagesAreEscaped) {
  EXPECT_EQ(design_error("hr,\"heart.lv.E_active\x01\"\n70,2\n"),
            "d.csv:1:2: unknown key '\"heart.lv.E_active\\x01\"' (columns are configuration keys "
            "or hr, rhythm, seed, beats, preset)");
  EXPECT_EQ(case_error("hr,rhythm\n70,\"a\x02\"\n"),
            "d.csv:2:2: key 'rhythm.kind' = \"a\\x02\" is not one of af, nsr, fixed, recorded");
  // A NUL in a cell: the whole message (it was cut after "= \"a").
  const char nul[] = "hr,rhythm\n70,\"a\0b\"\n";
  EXPECT_EQ(case_error(std::string(nul, sizeof nul - 1)),
            "d.csv:2:2: key 'rhythm.kind' = \"a\\x00b\" is not one of af, nsr, fixed, recorded");
}

TEST(CaseParameters, ColumnsOverrideTheBaseRequest) {
  const Design d = parse_design_csv(
      "hr,rhythm,seed,beats,heart.lv.E_active_mmHg_per_ml,preset\n90,fixed,7,12,3.25,nsr\n",
      "d.csv");
  ConfigRequest base;
  base.overrides = {"rhythm.hr_bpm = 70.0", "simulation.beats = 5", "simulation.seed = 1"};
  const Parameters p = case_parameters(base, d, 0);
  EXPECT_EQ(p.rhythm.hr_bpm, 90.0);
  EXPECT_EQ(p.rhythm.kind, RhythmKind::fixed);
  EXPECT_EQ(p.simulation.seed, 7u);
  EXPECT_EQ(p.simulation.beats, 12);
  EXPECT_EQ(p.heart.lv.E_active_mmHg_per_ml, 3.25);
  EXPECT_EQ(p.name, "nsr");
  // The fingerprint tells the parameter sets apart.
  ConfigRequest other = base;
  other.overrides.push_back("heart.lv.V0_ml = 6.0");
  EXPECT_NE(parameters_fingerprint(p), parameters_fingerprint(case_parameters(other, d, 0)));
  EXPECT_EQ(parameters_fingerprint(p), parameters_fingerprint(case_parameters(base, d, 0)));
}

TEST(GeneratedDesign, GridIsFullFactorialWithTheLastAxisFastest) {
  const Design d = grid_design({parse_design_range("hr=60:120:3", true, "--grid"),
                                parse_design_range("seed=1:2:2", true, "--grid")});
  ASSERT_EQ(d.rows.size(), 6u);
  const std::vector<std::vector<std::string>> want = {
      {"60.0", "1"}, {"60.0", "2"}, {"90.0", "1"}, {"90.0", "2"}, {"120.0", "1"}, {"120.0", "2"}};
  EXPECT_EQ(d.rows, want);
  EXPECT_EQ(d.lines.front(), 2u);
  EXPECT_THROW(parse_design_range("hr=60:50:3", true, "--grid"), DesignError);
  EXPECT_THROW(parse_design_range("hr=60:70", true, "--grid"), DesignError);
  EXPECT_THROW(parse_design_range("hr=60:x", false, "--range"), DesignError);
}

TEST(GeneratedDesign, LatinHypercubeHasOnePointPerStratumAndIsSeeded) {
  const std::vector<DesignRange> ranges = {
      parse_design_range("heart.lv.E_active_mmHg_per_ml=2:3", false, "--range"),
      parse_design_range("hr=60:100", false, "--range")};
  const std::int64_t n = 50;
  const Design d = lhs_design(ranges, n, 11);
  ASSERT_EQ(d.rows.size(), 50u);
  for (std::size_t j = 0; j < ranges.size(); ++j) {
    std::set<long> strata;
    for (const auto& row : d.rows) {
      const double v = std::stod(row[j]);
      ASSERT_GT(v, ranges[j].lo);
      ASSERT_LT(v, ranges[j].hi);
      strata.insert(static_cast<long>(
          std::floor((v - ranges[j].lo) / (ranges[j].hi - ranges[j].lo) * static_cast<double>(n))));
    }
    EXPECT_EQ(strata.size(), 50u) << "column " << j;
  }
  EXPECT_EQ(lhs_design(ranges, n, 11).rows, d.rows);
  EXPECT_NE(lhs_design(ranges, n, 12).rows, d.rows);
  // Shortest round-trip text, always a TOML float.
  EXPECT_EQ(design_value_text("hr", 75), "75.0");
  EXPECT_EQ(design_value_text("hr", 0.1), "0.1");
  EXPECT_EQ(design_value_text("seed", 3.0), "3");
  EXPECT_EQ(std::stod(design_value_text("x", 1.0 / 3.0)), 1.0 / 3.0);
}

// Issue 24, item 8: a generated design names the option that made it, not "design.csv".
TEST(GeneratedDesign, ErrorsNameTheOptionNotAFile) {
  auto grid_error = [](const std::vector<std::string>& axes) {
    try {
      std::vector<DesignRange> rs;
      for (const auto& a : axes) rs.push_back(parse_design_range(a, true, "--grid"));
      const Design d = grid_design(rs);
      for (std::size_t i = 0; i < d.rows.size(); ++i) case_parameters({}, d, i);
    } catch (const DesignError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(grid_error({"heart.lv.E_activ_mmHg_per_ml=2:3:3"}),
            "--grid 'heart.lv.E_activ_mmHg_per_ml=2:3:3': unknown key "
            "'heart.lv.E_activ_mmHg_per_ml' (did you mean 'heart.lv.E_active_mmHg_per_ml'?) (a "
            "KEY is a configuration key or hr, seed, beats)");
  EXPECT_EQ(grid_error({"hr=70:80:2", "heart.lv.E_active_mmHg_per_ml=-1:1:3"}),
            "--grid 'heart.lv.E_active_mmHg_per_ml=-1:1:3': case 1 (-1.0): key "
            "'heart.lv.E_active_mmHg_per_ml' = -1 is out of range: must be >= 0 mmHg/ml");
  // A relation between values names the column of its key and the case.
  const std::string af = grid_error({"hr=45:70:2"});
  EXPECT_EQ(af.rfind("--grid 'hr=45:70:2': case 1 (45.0): rhythm.hr_bpm = 45", 0), 0u) << af;
  EXPECT_EQ(grid_error({"hr=60:70:2", "rhythm.hr_bpm=60:70:2"}),
            "--grid 'rhythm.hr_bpm=60:70:2': sets rhythm.hr_bpm again (as --grid 'hr=60:70:2')");
  // LHS columns name their --range.
  try {
    lhs_design({parse_design_range("heart.lv.V0_mll=1:2", false, "--range")}, 3, 1);
    FAIL() << "no error";
  } catch (const DesignError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("--range 'heart.lv.V0_mll=1:2': unknown key", 0), 0u)
        << e.what();
  }
  // A design file keeps FILE:LINE:COLUMN.
  EXPECT_EQ(case_error("hr,heart.lv.E_active_mmHg_per_ml\n70,-1\n").rfind("d.csv:2:2: ", 0), 0u);
}

}  // namespace
}  // namespace afsim
