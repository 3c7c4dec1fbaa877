// Tests of render_study_figures: a synthetic study directory (hand-written beats.csv and
// trace.csv in the study's per-HR format, Table 1 objects built in code) is rendered with the
// real gnuplot, and failures (no gnuplot, gnuplot failing, missing inputs) must leave neither
// figures/ nor the temporary directory behind.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "afsim/figures/gnuplot_runner.hpp"
#include "afsim/figures/study_figures.hpp"
#include "afsim/model/parameters.hpp"
#include "afsim/output/table1_csv.hpp"
#include "afsim/rhythm/emg_distribution.hpp"
#include "afsim/rhythm/random_stream.hpp"
#include "afsim/rhythm/rr_generator.hpp"
#include "afsim/study/rate_study.hpp"
#include "figures/figure_test_support.hpp"

namespace afsim {
namespace {

using testing_support::PathOverride;

namespace fs = std::filesystem;

constexpr double kPi = 3.14159265358979323846;

const std::vector<std::string> kFigures = {"fig1_rr_distributions",
                                           "fig2a_lv_pressure_vs_hr",
                                           "fig2b_lv_pressure_series",
                                           "fig3a_systemic_pressure_vs_hr",
                                           "fig3b_systemic_pressure_series",
                                           "fig4_lv_mechano_energetics",
                                           "fig4a_sv",
                                           "fig4b_ef",
                                           "fig4c_sw",
                                           "fig4d_rpp",
                                           "fig4e_tti_min",
                                           "fig4f_pva_min",
                                           "fig4g_sw_pva"};

/// Data files of every figure; the *_paper.dat ones exist when the paper has a study HR.
std::vector<std::string> expected_data_files(bool with_paper) {
  std::vector<std::string> files = {"fig1_rr_distributions_hist.dat",
                                    "fig1_rr_distributions_pdf.dat", "fig2b_lv_pressure_series.dat",
                                    "fig3b_systemic_pressure_series.dat"};
  for (const char* f : {"fig2a_lv_pressure_vs_hr", "fig3a_systemic_pressure_vs_hr",
                        "fig4_lv_mechano_energetics", "fig4a_sv", "fig4b_ef", "fig4c_sw",
                        "fig4d_rpp", "fig4e_tti_min", "fig4f_pva_min", "fig4g_sw_pva"}) {
    files.push_back(std::string(f) + ".dat");
    if (with_paper) files.push_back(std::string(f) + "_paper.dat");
  }
  return files;
}

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_all(const fs::path& p, const std::string& s) {
  std::ofstream out(p, std::ios::binary);
  out << s;
  ASSERT_TRUE(out.good()) << p;
}

/// Non-comment, non-blank lines of a .dat file, split on whitespace.
std::vector<std::vector<double>> dat_rows(const fs::path& p) {
  std::vector<std::vector<double>> rows;
  std::istringstream in(read_all(p));
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::vector<double> row;
    std::string tok;
    while (ls >> tok) row.push_back(tok == "NaN" ? std::nan("") : std::stod(tok));
    rows.push_back(row);
  }
  return rows;
}

bool has_gnuplot() { return !gnuplot::find_executable("gnuplot").empty(); }

class StudyFiguresTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("afsim_test_figures_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    base_.rhythm.kind = RhythmKind::af;
    base_.rhythm.af_cv = 0.24;
    base_.rhythm.af_gamma_slope_per_s2 = -9.2;
    base_.rhythm.af_gamma_intercept_per_s = 14.6;
    base_.rhythm.rr_min_s = 0.2;
    write_study({50, 60, 130});
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  // The per-HR files in the study's format, and an afsim Table 1 near the paper's values
  // (60 bpm, absent from the paper, gets the mean of its 50 and 70 bpm columns).
  void write_study(const std::vector<double>& hrs) {
    hrs_ = hrs;
    for (std::size_t i = 0; i < hrs.size(); ++i) {
      const double hr = hrs[i];
      const fs::path sub = dir_ / heart_rate_dir_name(hr);
      fs::create_directories(sub);
      EmgRrGenerator gen(EmgDistribution::from_rate_law(60.0 / hr, 0.24, -9.2, 14.6),
                         RandomStream(7, i), 0.2);
      std::ostringstream beats;
      beats << "# afsim test rhythm=af hr_bpm=" << hr << "\n# parameters={}\n"
            << "beat,onset_s,RR_s,HR_bpm,P_lv,SV\n";
      double onset = 12.0;
      std::vector<double> rr;
      for (int b = 1; b <= 400; ++b) {
        rr.push_back(gen.next_rr_s());
        beats << b << ',' << onset << ',' << rr.back() << ',' << 60.0 / rr.back() << ",40,70\n";
        onset += rr.back();
      }
      write_all(sub / "beats.csv", beats.str());

      // 6 s of trace sampled every 1 ms, beats of the RR intervals above.
      std::ostringstream trace;
      trace << "# afsim test trace dt=0.001\n"
            << "t_s,V_la_ml,V_lv_ml,P_sas_mmHg,Q_sas_mlps,P_lv_mmHg,P_la_mmHg\n";
      std::size_t beat = 0;
      double beat_start = 0;
      for (int k = 0; k <= 6000; ++k) {
        const double t = 0.001 * k;
        while (t >= beat_start + rr[beat]) beat_start += rr[beat++];
        const double phase = (t - beat_start) / rr[beat];
        const double s = std::max(0.0, std::sin(2 * kPi * std::min(phase * 2.5, 0.5)));
        trace << 12.0 + t << ",60,100," << 75 + 40 * s - 10 * phase << ",0," << 6 + 110 * s
              << ",9\n";
      }
      write_all(sub / "trace.csv", trace.str());
    }
    const Table1& ref = reference_table1();
    afsim_ = Table1{};
    afsim_.heart_rates_bpm = hrs;
    for (const auto& row : ref.rows) {
      Table1Row r;
      r.key = row.key;
      r.unit = row.unit;
      for (double hr : hrs) {
        const int c = ref.column_of(hr);
        const auto at = [&](int col, const std::vector<double>& v) {
          return v[static_cast<std::size_t>(col)];
        };
        const double m = c >= 0 ? at(c, row.mean) : 0.5 * (row.mean[0] + row.mean[1]);
        const double sd = c >= 0 ? at(c, row.sd) : 0.5 * (row.sd[0] + row.sd[1]);
        r.mean.push_back(1.05 * m);
        r.sd.push_back(sd);
      }
      afsim_.rows.push_back(r);
    }
  }

  StudyFigureInputs inputs(bool with_paper = true) const {
    StudyFigureInputs in;
    in.hr_bpm = hrs_;
    in.base = base_;
    in.afsim = &afsim_;
    in.paper = with_paper ? &reference_table1() : nullptr;
    return in;
  }

  std::vector<std::string> leftover_temporaries() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir_)) {
      const std::string name = e.path().filename().string();
      if (name.rfind(".figures.tmp", 0) == 0) out.push_back(name);
    }
    return out;
  }

  void expect_complete_figures(bool with_paper) const {
    const fs::path fig = dir_ / "figures";
    ASSERT_TRUE(fs::is_directory(fig));
    for (const auto& name : kFigures) {
      SCOPED_TRACE(name);
      for (const char* ext : {".png", ".svg", ".gp"}) {
        const fs::path p = fig / (name + ext);
        ASSERT_TRUE(fs::is_regular_file(p)) << p;
        EXPECT_GT(fs::file_size(p), 0u) << p;
      }
      const std::string png = read_all(fig / (name + ".png"));
      EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
      EXPECT_NE(read_all(fig / (name + ".svg")).find("<svg"), std::string::npos);
      const std::string gp = read_all(fig / (name + ".gp"));
      EXPECT_EQ(gp.rfind("# ", 0), 0u) << "the script starts with a comment";
      EXPECT_NE(gp.find("re-run `gnuplot " + name + ".gp` inside this directory"),
                std::string::npos);
      EXPECT_NE(gp.find("set terminal pngcairo"), std::string::npos);
      EXPECT_NE(gp.find("set output '" + name + ".png'"), std::string::npos);
      EXPECT_NE(gp.find("set terminal svg"), std::string::npos);
      EXPECT_NE(gp.find("set output '" + name + ".svg'"), std::string::npos);
      EXPECT_EQ(gp.find(dir_.string()), std::string::npos) << "data by relative name only";
      EXPECT_FALSE(fs::exists(fig / (name + ".log"))) << "logs are removed after success";
    }
    for (const auto& f : expected_data_files(with_paper)) {
      SCOPED_TRACE(f);
      const fs::path p = fig / f;
      ASSERT_TRUE(fs::is_regular_file(p)) << p;
      const std::string text = read_all(p);
      EXPECT_EQ(text.rfind("#", 0), 0u) << "header comment";
      EXPECT_FALSE(dat_rows(p).empty());
    }
    if (!with_paper) {
      for (const auto& e : fs::directory_iterator(fig))
        EXPECT_EQ(e.path().filename().string().find("_paper"), std::string::npos) << e.path();
    }
    EXPECT_TRUE(leftover_temporaries().empty());
  }

  fs::path dir_;
  std::vector<double> hrs_;
  Parameters base_;
  Table1 afsim_;
};

TEST_F(StudyFiguresTest, RendersEveryFigureAsPngSvgScriptAndData) {
  if (!has_gnuplot()) GTEST_SKIP() << "gnuplot is not installed";
  render_study_figures(dir_, inputs());
  expect_complete_figures(true);

  // The paper is overlaid only at the study's heart rates that it has (50, 130; not 60).
  const auto paper = dat_rows(dir_ / "figures" / "fig4a_sv_paper.dat");
  ASSERT_EQ(paper.size(), 2u);
  EXPECT_DOUBLE_EQ(paper[0][0], 50.0);
  EXPECT_DOUBLE_EQ(paper[1][0], 130.0);
  EXPECT_DOUBLE_EQ(paper[0][1], reference_table1().find("SV")->mean[0]);
  const auto afsim = dat_rows(dir_ / "figures" / "fig4_lv_mechano_energetics.dat");
  ASSERT_EQ(afsim.size(), 3u);
  EXPECT_EQ(afsim[0].size(), 1u + 2u * 7u) << "hr, then mean and SD of the 7 indexes";
}

TEST_F(StudyFiguresTest, HistogramBlocksAreNormalisedDensities) {
  if (!has_gnuplot()) GTEST_SKIP() << "gnuplot is not installed";
  render_study_figures(dir_, inputs());
  // Blocks are separated by two blank lines; each integrates to 1 (10 ms bins).
  std::istringstream in(read_all(dir_ / "figures" / "fig1_rr_distributions_hist.dat"));
  std::vector<double> integral(1, 0.0);
  std::vector<long> counts(1, 0);
  std::string line;
  int blanks = 0;
  while (std::getline(in, line)) {
    if (line.empty()) {
      if (++blanks == 2) {
        integral.push_back(0);
        counts.push_back(0);
      }
      continue;
    }
    blanks = 0;
    if (line[0] == '#') continue;
    std::istringstream ls(line);
    double left = 0, right = 0, density = 0;
    long count = 0;
    ls >> left >> right >> count >> density;
    EXPECT_NEAR(right - left, 0.010, 1e-9);
    integral.back() += density * (right - left);
    counts.back() += count;
  }
  ASSERT_EQ(integral.size(), hrs_.size());
  for (std::size_t i = 0; i < integral.size(); ++i) {
    EXPECT_NEAR(integral[i], 1.0, 1e-9) << hrs_[i];
    EXPECT_EQ(counts[i], 400) << hrs_[i];
  }
  // The analytic density has one column per heart rate and integrates to about 1 too.
  const auto pdf = dat_rows(dir_ / "figures" / "fig1_rr_distributions_pdf.dat");
  ASSERT_GT(pdf.size(), 100u);
  ASSERT_EQ(pdf[0].size(), 1 + hrs_.size());
  for (std::size_t c = 1; c <= hrs_.size(); ++c) {
    double area = 0;
    for (std::size_t r = 1; r < pdf.size(); ++r)
      area += 0.5 * (pdf[r][c] + pdf[r - 1][c]) * (pdf[r][0] - pdf[r - 1][0]);
    EXPECT_NEAR(area, 1.0, 0.01) << hrs_[c - 1];
  }
}

TEST_F(StudyFiguresTest, SeriesUseFirstAndLastHeartRateFromTraceStart) {
  if (!has_gnuplot()) GTEST_SKIP() << "gnuplot is not installed";
  render_study_figures(dir_, inputs());
  const std::string text = read_all(dir_ / "figures" / "fig2b_lv_pressure_series.dat");
  EXPECT_NE(text.find("50 bpm"), std::string::npos);
  EXPECT_NE(text.find("130 bpm"), std::string::npos);
  EXPECT_EQ(text.find("60 bpm"), std::string::npos);
  const auto rows = dat_rows(dir_ / "figures" / "fig2b_lv_pressure_series.dat");
  ASSERT_EQ(rows.size(), 2u * 5001u) << "two blocks of 5 s at 1 ms";
  EXPECT_DOUBLE_EQ(rows.front()[0], 0.0) << "time from the start of the trace";
  EXPECT_NEAR(rows[5000][0], 5.0, 1e-9);
  EXPECT_DOUBLE_EQ(rows[5001][0], 0.0);
}

TEST_F(StudyFiguresTest, RerunReplacesFiguresDirectory) {
  if (!has_gnuplot()) GTEST_SKIP() << "gnuplot is not installed";
  render_study_figures(dir_, inputs());
  write_all(dir_ / "figures" / "stale.txt", "from an older run\n");
  render_study_figures(dir_, inputs());
  EXPECT_FALSE(fs::exists(dir_ / "figures" / "stale.txt"));
  expect_complete_figures(true);
}

TEST_F(StudyFiguresTest, WorksWithoutPaperAndWithOneHeartRate) {
  if (!has_gnuplot()) GTEST_SKIP() << "gnuplot is not installed";
  fs::remove_all(dir_);
  fs::create_directories(dir_);
  write_study({70});
  render_study_figures(dir_, inputs(false));
  expect_complete_figures(false);
  EXPECT_EQ(dat_rows(dir_ / "figures" / "fig4a_sv.dat").size(), 1u);
}

TEST_F(StudyFiguresTest, ScriptsRerunInsideFiguresDirectory) {
  if (!has_gnuplot()) GTEST_SKIP() << "gnuplot is not installed";
  render_study_figures(dir_, inputs());
  const fs::path fig = dir_ / "figures";
  fs::remove(fig / "fig4_lv_mechano_energetics.png");
  fs::remove(fig / "fig4a_sv.svg");
  const fs::path exe = gnuplot::find_executable("gnuplot");
  const auto out = gnuplot::run_scripts(exe,
                                        {{fig, "fig4_lv_mechano_energetics.gp", dir_ / "a.log"},
                                         {fig, "fig4a_sv.gp", dir_ / "b.log"}},
                                        std::chrono::seconds(60));
  ASSERT_EQ(out.size(), 2u);
  EXPECT_TRUE(out[0].ok) << out[0].reason;
  EXPECT_TRUE(out[1].ok) << out[1].reason;
  EXPECT_GT(fs::file_size(fig / "fig4_lv_mechano_energetics.png"), 0u);
  EXPECT_GT(fs::file_size(fig / "fig4a_sv.svg"), 0u);
}

TEST_F(StudyFiguresTest, MissingGnuplotThrowsAndLeavesNothing) {
  {
    PathOverride path("/nonexistent");
    try {
      render_study_figures(dir_, inputs());
      FAIL() << "expected an exception";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "gnuplot not found: install gnuplot-nox (scripts/install-deps.sh)");
    }
  }
  EXPECT_NE(std::getenv("PATH"), nullptr);
  EXPECT_STRNE(std::getenv("PATH"), "/nonexistent") << "PATH restored";
  EXPECT_FALSE(fs::exists(dir_ / "figures"));
  EXPECT_TRUE(leftover_temporaries().empty());
}

// A stand-in gnuplot (a shell script) that fails or writes nothing.
class FakeGnuplotTest : public StudyFiguresTest {
 protected:
  void install_fake(const std::string& body) {
    const fs::path bin = dir_ / "fakebin";
    fs::create_directories(bin);
    write_all(bin / "gnuplot", "#!/bin/sh\n" + body);
    ::chmod((bin / "gnuplot").c_str(), 0755);
    path_.emplace(bin.string());
  }
  void TearDown() override {
    path_.reset();
    StudyFiguresTest::TearDown();
  }
  std::string render_error() {
    try {
      render_study_figures(dir_, inputs());
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "(no exception)";
  }
  std::optional<PathOverride> path_;
};

TEST_F(FakeGnuplotTest, NonZeroExitNamesFigureStatusAndStderr) {
  install_fake("echo '\"x.gp\" line 3: boom' >&2\nexit 3\n");
  EXPECT_EQ(render_error(),
            "figure fig1_rr_distributions: gnuplot exited with status 3: \"x.gp\" line 3: boom");
  EXPECT_FALSE(fs::exists(dir_ / "figures"));
  EXPECT_TRUE(leftover_temporaries().empty());
}

TEST_F(FakeGnuplotTest, MissingOutputIsAnError) {
  install_fake("exit 0\n");
  EXPECT_EQ(render_error(),
            "figure fig1_rr_distributions: gnuplot wrote no fig1_rr_distributions.png");
  EXPECT_FALSE(fs::exists(dir_ / "figures"));
  EXPECT_TRUE(leftover_temporaries().empty());
}

TEST_F(FakeGnuplotTest, EmptySvgIsAnError) {
  // Writes a real-looking PNG and an empty SVG for every script it is given.
  install_fake("n=${1%.gp}\nprintf 'x' > \"$n.png\"\n: > \"$n.svg\"\nexit 0\n");
  EXPECT_EQ(render_error(),
            "figure fig1_rr_distributions: gnuplot wrote no fig1_rr_distributions.svg");
  EXPECT_TRUE(leftover_temporaries().empty());
}

TEST_F(FakeGnuplotTest, FailureKeepsThePreviousFigures) {
  fs::create_directories(dir_ / "figures");
  write_all(dir_ / "figures" / "fig1_rr_distributions.png", "old");
  install_fake("exit 1\n");
  EXPECT_EQ(render_error().rfind("figure fig1_rr_distributions: gnuplot exited with status 1", 0),
            0u);
  EXPECT_EQ(read_all(dir_ / "figures" / "fig1_rr_distributions.png"), "old");
  EXPECT_TRUE(leftover_temporaries().empty());
}

TEST_F(StudyFiguresTest, MissingTraceNamesTheFigure) {
  if (!has_gnuplot()) GTEST_SKIP() << "gnuplot is not installed";
  fs::remove(dir_ / "hr_130" / "trace.csv");
  try {
    render_study_figures(dir_, inputs());
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("figure fig2b_lv_pressure_series: hr_130/trace.csv not found", 0), 0u) << m;
  }
  EXPECT_FALSE(fs::exists(dir_ / "figures"));
  EXPECT_TRUE(leftover_temporaries().empty());
}

TEST_F(StudyFiguresTest, BadInputsNameTheFigureAndTheFile) {
  if (!has_gnuplot()) GTEST_SKIP() << "gnuplot is not installed";
  const auto message = [&](const StudyFigureInputs& in) {
    try {
      render_study_figures(dir_, in);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("(no exception)");
  };
  write_all(dir_ / "hr_60" / "beats.csv", "# c\nbeat,onset_s,HR_bpm\n1,0,60\n");
  EXPECT_EQ(message(inputs()),
            "figure fig1_rr_distributions: hr_60/beats.csv: no column 'RR_s' in the header line");
  write_all(dir_ / "hr_60" / "beats.csv", "# c\nbeat,onset_s,RR_s\n1,0,abc\n");
  EXPECT_EQ(message(inputs()),
            "figure fig1_rr_distributions: hr_60/beats.csv line 3: bad RR_s value 'abc'");
  write_study({50, 60, 130});

  StudyFigureInputs no_table = inputs();
  no_table.afsim = nullptr;
  EXPECT_EQ(message(no_table).rfind("figure fig2a_lv_pressure_vs_hr: ", 0), 0u);

  afsim_.rows.erase(std::remove_if(afsim_.rows.begin(), afsim_.rows.end(),
                                   [](const Table1Row& r) { return r.key == "SW"; }),
                    afsim_.rows.end());
  EXPECT_EQ(message(inputs()), "figure fig4_lv_mechano_energetics: table1.csv has no row 'SW'");

  StudyFigureInputs outside = inputs();
  write_study({50, 60, 130});
  outside.base.rhythm.af_cv = 0.05;  // the EMG rate law is inadmissible
  EXPECT_EQ(message(outside).rfind("figure fig1_rr_distributions: RR density at 50 bpm: ", 0), 0u)
      << message(outside);
  EXPECT_FALSE(fs::exists(dir_ / "figures"));
  EXPECT_TRUE(leftover_temporaries().empty());
}

}  // namespace
}  // namespace afsim
