// Tests of render_run_figures: a synthetic run directory (beats.csv and trace.csv in the
// formats of output/run_output.hpp, beats of known RR on a 1 ms trace grid) and a real
// `afsim run` directory are rendered with the real gnuplot; the .dat files must hold the
// beats and samples of the inputs, and a failure must leave no figures/ directory.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "afsim/figures/gnuplot_script.hpp"
#include "afsim/figures/run_figures.hpp"
#include "afsim/input/config_loader.hpp"
#include "afsim/model/parameters.hpp"
#include "afsim/rhythm/emg_distribution.hpp"
#include "figures/figure_test_support.hpp"
#include "support/afsim_process.hpp"
#include "support/temp_dir_fixture.hpp"

namespace afsim {
namespace {

namespace fs = std::filesystem;
using namespace testing_support;

constexpr double kPi = 3.14159265358979323846;
const std::vector<std::string> kFigures = {"pv_loops", "rr_series", "rr_histogram"};

// RR intervals of 12 beats in whole ms; the trace covers the first `traced` of them.
const std::vector<int> kRrMs = {800, 650, 900, 1020, 730, 780, 610, 870, 950, 700, 820, 760};

Parameters af_parameters() {
  Parameters p;
  p.rhythm.kind = RhythmKind::af;
  p.rhythm.hr_bpm = 75;
  p.rhythm.af_cv = 0.24;
  p.rhythm.af_gamma_slope_per_s2 = -9.2;
  p.rhythm.af_gamma_intercept_per_s = 14.6;
  p.rhythm.rr_min_s = 0.2;
  return p;
}

class RunFiguresTest : public TempDirFixture {
 protected:
  /// beats.csv of kRrMs from onset 10 s; trace.csv sampled every 1 ms from each onset, plus
  /// the sample at the end of the last traced beat. V_lv falls by 50 ml during the first 40 %
  /// of a beat and refills after; P_lv is a half sine during the same 40 %.
  void write_run(std::size_t traced) {
    std::ostringstream beats, trace;
    beats.precision(12);
    trace.precision(12);
    beats << "# afsim test run\nbeat,onset_s,RR_s,HR_bpm,P_lv,SV\n";
    trace << "# afsim test trace\nt_s,V_la_ml,V_lv_ml,P_sas_mmHg,P_lv_mmHg\n";
    int onset_ms = 10000;
    for (std::size_t b = 0; b < kRrMs.size(); ++b) {
      const int rr = kRrMs[b];
      beats << b + 1 << ',' << onset_ms / 1000.0 << ',' << rr / 1000.0 << ',' << 60000.0 / rr
            << ",40,70\n";
      if (b < traced) {
        for (int j = 0; j < rr || (b + 1 == traced && j == rr); ++j) {
          const double phase = static_cast<double>(j) / rr;
          const double sys = phase < 0.4 ? std::sin(kPi * phase / 0.4) : 0.0;
          const double v = phase < 0.4 ? 120 - 50 * phase / 0.4 : 70 + 50 * (phase - 0.4) / 0.6;
          trace << (onset_ms + j) / 1000.0 << ",60," << v << ",80," << 8 + 110 * sys << '\n';
        }
      }
      onset_ms += rr;
    }
    write_text(root_ / "beats.csv", beats.str());
    write_text(root_ / "trace.csv", trace.str());
  }

  std::string render_error(const Parameters& p) {
    try {
      render_run_figures(root_, p);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "(no exception)";
  }

  fs::path fig() const { return root_ / "figures"; }
};

TEST_F(RunFiguresTest, RendersThreeFiguresWithTheBeatsOfTheInputs) {
  if (!has_gnuplot()) GTEST_SKIP() << "gnuplot is not installed";
  write_run(5);
  Parameters p = af_parameters();
  p.simulation.transient_beats = 20;  // the first beat starts at 10 s
  render_run_figures(root_, p);
  for (const auto& name : kFigures) expect_rendered(fig(), name);
  EXPECT_EQ(entries(fig()),
            (std::vector<std::string>{"pv_loops.dat", "pv_loops.gp", "pv_loops.png", "pv_loops.svg",
                                      "rr_histogram.dat", "rr_histogram.gp", "rr_histogram.png",
                                      "rr_histogram.svg", "rr_histogram_pdf.dat", "rr_series.dat",
                                      "rr_series.gp", "rr_series.png", "rr_series.svg"}));
  EXPECT_TRUE(leftover_temporaries(root_).empty());

  // PV loops: one block per traced beat, from its onset to its end (the next onset) inclusive,
  // RR/1 ms + 1 samples, V and P as written.
  const auto blocks = dat_blocks(fig() / "pv_loops.dat");
  ASSERT_EQ(blocks.size(), 5u);
  double onset = 10.0;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    SCOPED_TRACE(b);
    const auto& rows = blocks[b];
    ASSERT_EQ(rows.size(), static_cast<std::size_t>(kRrMs[b]) + 1);
    EXPECT_NEAR(rows.front()[3], onset, 1e-9);
    onset += kRrMs[b] / 1000.0;
    EXPECT_NEAR(rows.back()[3], onset, 1e-9);
    EXPECT_DOUBLE_EQ(rows.front()[0], 120.0) << "V_lv at the onset";
    EXPECT_DOUBLE_EQ(rows.front()[1], 8.0) << "P_lv at the onset";
    for (const auto& r : rows) EXPECT_DOUBLE_EQ(r[2], static_cast<double>(b + 1)) << "beat";
  }
  const std::string pv = read_text(fig() / "pv_loops.gp");
  EXPECT_EQ(pv.rfind("# pv_loops.gp: left ventricular pressure-volume loops", 0), 0u) << pv;
  // Each loop is keyed by the interval that filled it, the RR before it (beat 3's is beat
  // 2's, 0.65 s), not by its own (0.9 s); the first beat's is not in beats.csv.
  EXPECT_NE(pv.find("title 'beat 3, preceding RR 0.65 s'"), std::string::npos) << pv;
  EXPECT_NE(pv.find("title 'beat 1, after the transient'"), std::string::npos) << pv;
  EXPECT_EQ(pv.find(", RR 0.9 s"), std::string::npos) << pv;
  EXPECT_NE(pv.find("set xlabel 'V_{lv} [ml]'"), std::string::npos);
  EXPECT_NE(pv.find("set ylabel 'P_{lv} [mmHg]'"), std::string::npos);
  EXPECT_EQ(pv.find("lc palette"), std::string::npos) << "up to 8 beats: one colour each";
  keep_for_inspection(fig(), "run_figures_synthetic");

  // RR series: every beat of beats.csv.
  const auto series = dat_rows(fig() / "rr_series.dat");
  ASSERT_EQ(series.size(), kRrMs.size());
  double sum = 0;
  for (std::size_t i = 0; i < series.size(); ++i) {
    EXPECT_DOUBLE_EQ(series[i][0], static_cast<double>(i + 1));
    EXPECT_DOUBLE_EQ(series[i][1], kRrMs[i] / 1000.0);
    sum += kRrMs[i] / 1000.0;
  }
  EXPECT_NE(read_text(fig() / "rr_series.gp").find("mean_rr = " + gnuplot::num(sum / 12)),
            std::string::npos);
}

TEST_F(RunFiguresTest, HistogramIsANormalisedDensityWithTheEmgOfTheRateLaw) {
  if (!has_gnuplot()) GTEST_SKIP() << "gnuplot is not installed";
  write_run(5);
  render_run_figures(root_, af_parameters());
  const auto hist = dat_rows(fig() / "rr_histogram.dat");
  double area = 0;
  long count = 0;
  for (const auto& r : hist) {
    EXPECT_NEAR(r[1] - r[0], 0.010, 1e-12);
    area += r[3] * (r[1] - r[0]);
    count += static_cast<long>(r[2]);
  }
  EXPECT_EQ(count, 12);
  EXPECT_NEAR(area, 1.0, 1e-9);
  // 0.9 s falls in the bin [0.90, 0.91): one beat, density 1 / (12 * 0.01).
  bool found = false;
  for (const auto& r : hist)
    if (std::fabs(r[0] - 0.9) < 1e-9) {
      found = true;
      EXPECT_EQ(r[2], 1.0);
      EXPECT_NEAR(r[3], 1.0 / 0.12, 1e-6);
    }
  EXPECT_TRUE(found);

  const auto pdf = dat_rows(fig() / "rr_histogram_pdf.dat");
  ASSERT_EQ(pdf.size(), 1001u);
  const EmgDistribution emg = EmgDistribution::from_rate_law(0.8, 0.24, -9.2, 14.6);
  double pdf_area = 0;
  for (std::size_t r = 0; r < pdf.size(); ++r) {
    EXPECT_NEAR(pdf[r][1], emg.pdf(pdf[r][0]), 1e-8 * emg.pdf(pdf[r][0]) + 1e-12);
    if (r) pdf_area += 0.5 * (pdf[r][1] + pdf[r - 1][1]) * (pdf[r][0] - pdf[r - 1][0]);
  }
  EXPECT_NEAR(pdf_area, 1.0, 0.01) << "mean - 4 SD to mean + 6 SD holds nearly all of it";
  EXPECT_NE(read_text(fig() / "rr_histogram.gp").find("title 'analytic EMG pdf'"),
            std::string::npos);
}

TEST_F(RunFiguresTest, SinusRhythmHasAGaussianAndFixedRrNone) {
  if (!has_gnuplot()) GTEST_SKIP() << "gnuplot is not installed";
  write_run(3);
  Parameters nsr = af_parameters();
  nsr.rhythm.kind = RhythmKind::nsr;
  nsr.rhythm.nsr_cv = 0.075;
  render_run_figures(root_, nsr);
  const auto pdf = dat_rows(fig() / "rr_histogram_pdf.dat");
  double peak = 0, at = 0;
  for (const auto& r : pdf)
    if (r[1] > peak) peak = r[1], at = r[0];
  const double sigma = 0.075 * 0.8;
  EXPECT_NEAR(peak, 1.0 / (sigma * std::sqrt(2 * kPi)), 1e-3 * peak);
  EXPECT_NEAR(at, 0.8, 0.002);
  EXPECT_NE(read_text(fig() / "rr_histogram.gp").find("analytic Gaussian pdf"), std::string::npos);
  EXPECT_EQ(dat_blocks(fig() / "pv_loops.dat").size(), 3u);

  Parameters fixed = af_parameters();
  fixed.rhythm.kind = RhythmKind::fixed;
  render_run_figures(root_, fixed);
  for (const auto& name : kFigures) expect_rendered(fig(), name);
  EXPECT_FALSE(fs::exists(fig() / "rr_histogram_pdf.dat"));
  EXPECT_EQ(read_text(fig() / "rr_histogram.gp").find("pdf"), std::string::npos);
  EXPECT_NE(read_text(fig() / "rr_histogram.gp").find("fixed RR, 75 bpm"), std::string::npos);
}

TEST_F(RunFiguresTest, ManyTracedBeatsUseAColourScale) {
  if (!has_gnuplot()) GTEST_SKIP() << "gnuplot is not installed";
  write_run(12);
  render_run_figures(root_, af_parameters());
  expect_rendered(fig(), "pv_loops");
  EXPECT_EQ(dat_blocks(fig() / "pv_loops.dat").size(), 12u);
  const std::string pv = read_text(fig() / "pv_loops.gp");
  EXPECT_NE(pv.find("lc palette"), std::string::npos);
  EXPECT_NE(pv.find("set cbrange [1:12]"), std::string::npos);
  keep_for_inspection(fig(), "run_figures_many_beats");
}

TEST_F(RunFiguresTest, MissingTraceThrowsBeforeWritingAnything) {
  write_run(5);
  fs::remove(root_ / "trace.csv");
  const std::string m = render_error(af_parameters());
  if (!has_gnuplot()) GTEST_SKIP() << "gnuplot is not installed";
  EXPECT_EQ(m, "figures: " + (root_ / "trace.csv").string() +
                   " not found: the PV loops need --trace-beats > 0");
  EXPECT_FALSE(fs::exists(fig()));
  EXPECT_TRUE(leftover_temporaries(root_).empty());
}

TEST_F(RunFiguresTest, BadInputsNameTheFigureAndKeepOldFigures) {
  if (!has_gnuplot()) GTEST_SKIP() << "gnuplot is not installed";
  write_run(5);
  fs::create_directories(fig());
  write_text(fig() / "pv_loops.png", "old");
  write_text(root_ / "trace.csv", "# t\nt_s,P_lv_mmHg\n10,8\n10.001,8\n");
  EXPECT_EQ(render_error(af_parameters()),
            "figure pv_loops: trace.csv: no column 'V_lv_ml' in the header line");
  // A trace that starts after the first beat and ends inside it covers no complete beat.
  write_text(root_ / "trace.csv", "# t\nt_s,V_lv_ml,P_lv_mmHg\n10.1,100,8\n10.2,90,50\n");
  EXPECT_EQ(render_error(af_parameters()),
            "figure pv_loops: trace.csv (t_s 10.1 to 10.2 s) covers no complete beat of "
            "beats.csv");
  write_text(root_ / "beats.csv", "# b\nbeat,onset_s\n1,10\n");
  EXPECT_EQ(render_error(af_parameters()),
            "figures: beats.csv: no column 'RR_s' in the header line");
  EXPECT_EQ(read_text(fig() / "pv_loops.png"), "old");
  EXPECT_EQ(entries(fig()), std::vector<std::string>{"pv_loops.png"});
  EXPECT_TRUE(leftover_temporaries(root_).empty());
}

// The files of a real `afsim run` (20 beats at 75 bpm, 5 traced).
TEST_F(RunFiguresTest, RealRunDirectory) {
  if (!has_gnuplot()) GTEST_SKIP() << "gnuplot is not installed";
  const fs::path run = root_ / "run";
  const RunResult r = run_afsim({"run", "--hr", "75", "--beats", "20", "--trace-beats", "5",
                                 "--out", run.string(), "--quiet"},
                                root_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ConfigRequest req;
  req.preset = "anselmino2015-af";
  req.overrides = {"rhythm.hr_bpm=75"};
  const Parameters p = load_parameters(req);
  render_run_figures(run, p);
  for (const auto& name : kFigures) expect_rendered(run / "figures", name);
  const auto blocks = dat_blocks(run / "figures" / "pv_loops.dat");
  ASSERT_EQ(blocks.size(), 5u) << "the five traced beats";
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    const auto& b = blocks[i];
    double vmin = 1e9, vmax = 0, pmax = 0;
    for (const auto& row : b) {
      vmin = std::min(vmin, row[0]);
      vmax = std::max(vmax, row[0]);
      pmax = std::max(pmax, row[1]);
    }
    EXPECT_GT(vmax - vmin, 30.0) << "a stroke volume of tens of ml";
    EXPECT_GT(pmax, 80.0) << "systolic LV pressure";
    // In AF the loops do not close (each beat ends at another volume), but they join: a beat's
    // last sample is the next beat's first.
    if (i + 1 < blocks.size()) {
      for (std::size_t c : {0u, 1u, 3u}) EXPECT_EQ(b.back()[c], blocks[i + 1].front()[c]) << c;
    }
  }
  EXPECT_EQ(dat_rows(run / "figures" / "rr_series.dat").size(), 20u);
  keep_for_inspection(run / "figures", "run_figures_real");
}

}  // namespace
}  // namespace afsim
