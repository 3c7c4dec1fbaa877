// afsim sweep and afsim sensitivity end to end: threaded and MPI runs write the same cases.csv,
// a sweep killed with SIGKILL resumes to the same cases.csv, a failed case is recorded and the
// sweep goes on (exit 1), and a malformed design is one FILE:LINE:COLUMN message, exit 2, no
// output.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <set>
#include <sstream>
#include <thread>

#include "support/afsim_process.hpp"
#include "support/temp_dir_fixture.hpp"

namespace afsim {
namespace {

using testing_support::read_text;
using testing_support::run_afsim;
using testing_support::RunResult;
using testing_support::write_text;
namespace fs = std::filesystem;

class SweepCli : public testing_support::TempDirFixture {
 protected:
  std::string path(const std::string& name) const { return (root_ / name).string(); }
  RunResult afsim(const std::vector<std::string>& args) { return run_afsim(args, root_); }
};

/// Runs argv_s (argv_s[0] a path, no shell) with stdout and stderr in capture/.mpirun-output
/// and returns its exit code (printing the output when it is not 0).
[[maybe_unused]] int spawn_and_wait(std::vector<std::string> argv_s, const fs::path& capture) {
  std::vector<char*> argv;
  for (auto& s : argv_s) argv.push_back(s.data());
  argv.push_back(nullptr);
  const auto out = capture / ".mpirun-output";
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv_s.at(0).c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) return -1;
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    std::cerr << argv_s[0] << " output:\n" << read_text(out) << '\n';
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// Runs `mpirun ... -n ranks afsim args` (no shell) and returns its exit code.
int run_mpirun([[maybe_unused]] int ranks, [[maybe_unused]] const std::vector<std::string>& args,
               [[maybe_unused]] const fs::path& capture) {
#ifdef AFSIM_TEST_MPIRUN
  std::vector<std::string> argv_s{AFSIM_TEST_MPIRUN, "--oversubscribe", "--allow-run-as-root"};
#if defined(__SANITIZE_ADDRESS__)
  // Open MPI leaks its own buffers at exit (libmpi and its dlopen'ed components, which
  // LeakSanitizer cannot name for a suppression); the sanitizer build checks afsim's leaks in
  // every other test, so the ranks here run without leak detection.
  argv_s.insert(argv_s.end(), {"-x", "ASAN_OPTIONS=detect_leaks=0"});
#endif
  argv_s.insert(argv_s.end(), {"-n", std::to_string(ranks), AFSIM_BINARY});
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  return spawn_and_wait(std::move(argv_s), capture);
#else
  return -1;
#endif
}

const std::vector<std::string> kFew = {"--beats", "5", "--transient", "3", "--quiet"};

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

TEST_F(SweepCli, DesignFileRunsEveryCaseAsAfsimRunWould) {
  write_text(root_ / "d.csv", "hr,heart.lv.E_active_mmHg_per_ml,seed\n70,2.5,11\n95,3.0,12\n");
  const auto r = afsim(with({"sweep", "--design", path("d.csv"), "--out", path("s")}, kFew));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = read_text(root_ / "s" / "cases.csv");
  EXPECT_EQ(
      csv.rfind("case,hr,heart.lv.E_active_mmHg_per_ml,seed,P_la_mean[mmHg],P_la_sd[mmHg],", 0),
      0u);
  EXPECT_TRUE(fs::exists(root_ / "s" / "cases" / "000002.json"));
  EXPECT_TRUE(fs::exists(root_ / "s" / "manifest.json"));
  EXPECT_EQ(read_text(root_ / "s" / "design.csv"),
            "hr,heart.lv.E_active_mmHg_per_ml,seed\n70,2.5,11\n95,3.0,12\n");
  // Case 2 = afsim run with the same values: the same SV mean in summary.json.
  const auto run = afsim(with({"run", "--hr", "95", "--set", "heart.lv.E_active_mmHg_per_ml=3.0",
                               "--seed", "12", "--out", path("r")},
                              kFew));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto summary = read_text(root_ / "r" / "summary.json");
  const auto record = read_text(root_ / "s" / "cases" / "000002.json");
  auto sv_mean = [](const std::string& json) {
    const auto at = json.find("\"SV\"");
    const auto m = json.find("\"mean\":", at);
    return std::stod(json.substr(json.find_first_of("-0123456789", m + 7)));
  };
  EXPECT_EQ(sv_mean(summary), sv_mean(record));
}

TEST_F(SweepCli, ADesignFileCrossedWithAGridRunsEveryRowAtEveryPoint) {
  // As a calibration's samples.csv at several rates: a header, a comment, two parameter sets.
  write_text(root_ / "samples.csv",
             "heart.lv.E_active_mmHg_per_ml\n# afsim calibrate: 2 sets\n2.5\n3.0\n");
  const auto r = afsim(
      with({"sweep", "--design", path("samples.csv"), "--grid", "hr=60:90:2", "--out", path("s")},
           kFew));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_text(root_ / "s" / "design.csv"),
            "heart.lv.E_active_mmHg_per_ml,hr\n2.5,60.0\n2.5,90.0\n3.0,60.0\n3.0,90.0\n");
  // A column in both is refused, naming both, exit 2.
  const auto twice = afsim(with({"sweep", "--design", path("samples.csv"), "--grid",
                                 "heart.lv.E_active_mmHg_per_ml=1:2:2", "--out", path("t")},
                                kFew));
  EXPECT_EQ(twice.exit_code, 2);
  EXPECT_NE(twice.err.find("column 'heart.lv.E_active_mmHg_per_ml' is also in "), std::string::npos)
      << twice.err;
  EXPECT_FALSE(fs::exists(root_ / "t"));
  // A bad value in a crossed design names the file's column and the case.
  write_text(root_ / "bad.csv", "heart.lv.E_active_mmHg_per_ml\n-1.0\n");
  const auto bad = afsim(with(
      {"sweep", "--design", path("bad.csv"), "--grid", "hr=60:90:2", "--out", path("b")}, kFew));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("bad.csv column heart.lv.E_active_mmHg_per_ml: case 1 (-1.0): "),
            std::string::npos)
      << bad.err;
}

TEST_F(SweepCli, ASecondWriterOfARunningSweepIsRefused) {
  const fs::path out = root_ / "s";
  {
    // A sweep long enough to be running while the others try (one thread, 4 long cases).
    testing_support::Process first({"sweep", "--grid", "hr=60:90:4", "--beats", "200000",
                                    "--threads", "1", "--quiet", "--out", out.string()},
                                   root_);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (!fs::exists(out / "manifest.json") && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    ASSERT_TRUE(fs::exists(out / "manifest.json")) << "the first sweep did not start";
    const std::string manifest = read_text(out / "manifest.json");
    const std::string message = out.string() + " is being written by another afsim (pid " +
                                std::to_string(first.pid()) + ")";
    for (const std::vector<std::string>& second :
         {std::vector<std::string>{"sweep", "--resume", out.string(), "--quiet"},
          std::vector<std::string>{"sweep", "--grid", "hr=60:90:2", "--beats", "2", "--quiet",
                                   "--out", out.string()},
          std::vector<std::string>{"run", "--beats", "2", "--quiet", "--out", out.string()}}) {
      const auto r = afsim(second);
      EXPECT_EQ(r.exit_code, 2) << r.err;
      EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    }
    EXPECT_EQ(read_text(out / "manifest.json"), manifest);  // untouched
    ::kill(first.pid(), SIGKILL);
    first.wait();
  }
  // That the kernel releases a killed sweep's lock, so that --resume finishes it, is
  // ResumeAfterSigkillRunsOnlyWhatIsMissing below.
}

TEST_F(SweepCli, ThreadedAndMpiRunsWriteIdenticalCasesCsv) {
#ifndef AFSIM_TEST_MPIRUN
  GTEST_SKIP() << "afsim built without MPI";
#endif
  const std::vector<std::string> lhs = {"sweep",
                                        "--lhs",
                                        "8",
                                        "--range",
                                        "heart.lv.E_active_mmHg_per_ml=2:3",
                                        "--range",
                                        "systemic.artery.C_ml_per_mmHg=1:2",
                                        "--range",
                                        "hr=60:110",
                                        "--design-seed",
                                        "5"};
  const auto t = afsim(with(with(lhs, {"--threads", "2", "--out", path("threads")}), kFew));
  ASSERT_EQ(t.exit_code, 0) << t.err;
  ASSERT_EQ(run_mpirun(2, with(with(lhs, {"--out", path("mpi")}), kFew), root_), 0);
  const std::string a = read_text(root_ / "threads" / "cases.csv");
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 9);
  EXPECT_EQ(a, read_text(root_ / "mpi" / "cases.csv"));
  EXPECT_EQ(read_text(root_ / "threads" / "design.csv"), read_text(root_ / "mpi" / "design.csv"));
  EXPECT_NE(read_text(root_ / "mpi" / "manifest.json").find("\"ranks\": 2"), std::string::npos);
}

TEST_F(SweepCli, ResumeAfterSigkillRunsOnlyWhatIsMissing) {
  const std::vector<std::string> args = {
      "sweep",       "--grid", "hr=60:120:12", "--beats", "30",
      "--transient", "5",      "--threads",    "1",       "--quiet"};
  const auto full = afsim(with(args, {"--out", path("full")}));
  ASSERT_EQ(full.exit_code, 0) << full.err;
  {
    testing_support::Process p(with(args, {"--out", path("killed")}), root_);
    const auto cases = root_ / "killed" / "cases";
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    auto count = [&] {
      std::error_code ec;
      std::size_t n = 0;
      for (const auto& e : fs::directory_iterator(cases, ec))
        if (e.path().extension() == ".json") ++n;
      return n;
    };
    while (count() < 3 && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    ::kill(p.pid(), SIGKILL);
    const auto r = p.wait();
    EXPECT_EQ(r.signal, SIGKILL);
  }
  const auto before = [&] {
    std::size_t n = 0;
    for (const auto& e : fs::directory_iterator(root_ / "killed" / "cases"))
      if (e.path().extension() == ".json") ++n;
    return n;
  }();
  ASSERT_GE(before, 3u);
  ASSERT_LT(before, 12u) << "the sweep finished before it could be killed";
  EXPECT_FALSE(fs::exists(root_ / "killed" / "cases.csv"));
  // What a kill between AtomicFile's naming of a written-out file and its rename leaves: a named
  // temporary, of a case record or of a file the sweep rewrites as it goes (manifest.json,
  // cases.csv); --resume removes both kinds (the second was left: found by the kill test).
  const fs::path top_tmp = root_ / "killed" / ".manifest.json.tmp-999999-7";
  const fs::path case_tmp = root_ / "killed" / "cases" / ".000005.json.tmp-999999-8";
  write_text(top_tmp, "{\n");
  write_text(case_tmp, "{\n");
  const auto resumed = afsim({"sweep", "--resume", path("killed")});
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_FALSE(fs::exists(top_tmp));
  EXPECT_FALSE(fs::exists(case_tmp));
  EXPECT_NE(resumed.out.find("resumed"), std::string::npos) << resumed.out;
  EXPECT_EQ(read_text(root_ / "killed" / "cases.csv"), read_text(root_ / "full" / "cases.csv"));
  // Nothing is rerun a second time.
  const auto again = afsim({"sweep", "--resume", path("killed")});
  EXPECT_NE(again.out.find("(0 run, 12 resumed)"), std::string::npos) << again.out;
}

TEST_F(SweepCli, InterruptKeepsTheFinishedCasesForResume) {
  testing_support::Process p({"sweep", "--grid", "hr=60:120:12", "--beats", "30", "--transient",
                              "5", "--threads", "1", "--quiet", "--out", path("s")},
                             root_);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(root_ / "s" / "cases" / "000001.json") &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ::kill(p.pid(), SIGINT);
  const auto r = p.wait();
  ASSERT_EQ(r.exit_code, 130) << r.err;
  EXPECT_NE(r.err.find("afsim sweep --resume " + path("s")), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(root_ / "s" / "cases.csv"));
  EXPECT_TRUE(fs::exists(root_ / "s" / "cases" / "000001.json"));
  const auto resumed = afsim({"sweep", "--resume", path("s"), "--quiet"});
  EXPECT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_TRUE(fs::exists(root_ / "s" / "cases.csv"));
}

TEST_F(SweepCli, FailedCaseIsRecordedAndTheSweepGoesOn) {
  write_text(root_ / "d.csv",
             "hr,solver.max_steps_per_beat,solver.rtol,solver.atol\n70,20000,1e-4,1e-4\n"
             "80,100,1e-9,1e-9\n90,20000,1e-4,1e-4\n");
  const auto r = afsim(with({"sweep", "--design", path("d.csv"), "--out", path("s")}, kFew));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("1 case failed"), std::string::npos) << r.err;
  const std::string csv = read_text(root_ / "s" / "cases.csv");
  EXPECT_NE(csv.find("\n2,80,100,1e-9,1e-9,,,"), std::string::npos);
  EXPECT_NE(csv.find(",failed,\"simulation failed: more than solver.max_steps_per_beat = 100"),
            std::string::npos);
  EXPECT_NE(csv.find("\n3,90,"), std::string::npos);
  EXPECT_EQ(csv.substr(csv.size() - 5), ",ok,\n");
}

TEST_F(SweepCli, MalformedDesignIsOneMessageExitTwoAndNoOutput) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"hr,heart.lv.E_activ_mmHg_per_ml\n70,2\n",
       ":1:2: unknown key 'heart.lv.E_activ_mmHg_per_ml' (did you mean "
       "'heart.lv.E_active_mmHg_per_ml'?)"},
      {"hr,heart.lv.E_active_mmHg_per_ml\n70,2.5\n80,-1\n",
       ":3:2: key 'heart.lv.E_active_mmHg_per_ml' = -1 is out of range: must be >= 0 mmHg/ml"},
      {"hr,heart.lv.E_active_mmHg_per_ml\n70,2.5\n80\n", ":3:2: 1 cell, but the header has 2"},
  };
  for (const auto& [text, message] : cases) {
    write_text(root_ / "bad.csv", text);
    const auto r = afsim(with({"sweep", "--design", path("bad.csv"), "--out", path("o")}, kFew));
    EXPECT_EQ(r.exit_code, 2) << text;
    EXPECT_EQ(r.err.rfind("afsim: error: " + path("bad.csv") + message, 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(root_ / "o")) << text;
  }
  // A second sweep into the same directory is refused; --resume finishes it instead.
  write_text(root_ / "d.csv", "hr\n70\n");
  ASSERT_EQ(afsim(with({"sweep", "--design", path("d.csv"), "--out", path("s")}, kFew)).exit_code,
            0);
  const auto again = afsim(with({"sweep", "--design", path("d.csv"), "--out", path("s")}, kFew));
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.err.find("already holds a sweep"), std::string::npos) << again.err;
}

TEST_F(SweepCli, SensitivityWritesSobolTable) {
  const auto r =
      afsim({"sensitivity", "--range", "heart.lv.E_active_mmHg_per_ml=2:3", "--range",
             "systemic.artery.R_mmHg_s_per_ml=0.5:1.0", "--n", "6", "--bootstrap", "50", "--beats",
             "3", "--transient", "2", "--no-figures", "--quiet", "--out", path("sa")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = read_text(root_ / "sa" / "sobol.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "output,unit,parameter,S1,S1_lo,S1_hi,ST,ST_lo,ST_hi,variance,n_used");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 29 * 2);
  const std::string cases = read_text(root_ / "sa" / "cases.csv");
  EXPECT_EQ(std::count(cases.begin(), cases.end(), '\n'), 1 + 6 * 4);
  EXPECT_TRUE(fs::exists(root_ / "sa" / "sobol.md"));
}

// The Sobol figure (drawn by the sensitivity command from figures/sobol_figure: sweep/ does not
// stand on figures/): one panel's data per chosen output beside the tables; an unknown output is
// refused before anything runs.
TEST_F(SweepCli, SensitivityDrawsTheSobolFigureOfTheChosenOutputs) {
  const std::vector<std::string> run = {"sensitivity",
                                        "--range",
                                        "heart.lv.E_active_mmHg_per_ml=2:3",
                                        "--range",
                                        "systemic.artery.R_mmHg_s_per_ml=0.5:1.0",
                                        "--n",
                                        "6",
                                        "--bootstrap",
                                        "50",
                                        "--beats",
                                        "3",
                                        "--transient",
                                        "2",
                                        "--quiet"};
  auto with_out = [&](std::vector<std::string> extra, const std::string& out) {
    std::vector<std::string> a = run;
    a.insert(a.end(), extra.begin(), extra.end());
    a.push_back("--out");
    a.push_back(path(out));
    return a;
  };
  const auto r = afsim(with_out({"--figure", "SV", "--figure", "EF"}, "sa"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(root_ / "sa" / "sobol.csv"));
  EXPECT_TRUE(fs::exists(root_ / "sa" / "figures" / "sobol.gp"));
  const std::string sv = read_text(root_ / "sa" / "figures" / "sobol_SV.dat");
  EXPECT_NE(sv.find("E_active"), std::string::npos) << sv;
  EXPECT_TRUE(fs::exists(root_ / "sa" / "figures" / "sobol_EF.dat"));
  EXPECT_FALSE(fs::exists(root_ / "sa" / "figures" / "sobol_CO.dat"));

  const auto bad = afsim(with_out({"--figure", "sv"}, "sb"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--figure: no index 'sv'"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(root_ / "sb" / "sobol.csv"));
}

// Issue 24, item 2: a case whose heart does not eject (every per-beat index undefined) is a
// failed case with its message, never an ok row of NaN.
TEST_F(SweepCli, CaseWithoutAValidBeatFails) {
  write_text(root_ / "d.csv", "heart.lv.E_passive_mmHg_per_ml\n0.07\n14\n");
  const auto r = afsim(with({"sweep", "--design", path("d.csv"), "--out", path("s")}, kFew));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("1 case failed"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("case 2: "), std::string::npos) << r.err;
  const std::string csv = read_text(root_ / "s" / "cases.csv");
  EXPECT_EQ(csv.find("nan"), std::string::npos) << csv;
  const auto row2 = csv.substr(csv.find("\n2,14,"));
  EXPECT_EQ(row2.rfind("\n2,14,,,", 0), 0u) << row2;
  EXPECT_NE(row2.find(",failed,"), std::string::npos) << row2;
  // The message says what did not happen.
  EXPECT_NE(row2.find("no collected beat is complete"), std::string::npos) << row2;
  EXPECT_NE(csv.find("\n1,0.07,"), std::string::npos);
  EXPECT_NE(csv.find(",ok,\n2,14,"), std::string::npos) << csv;  // case 1 is fine
  const std::string record = read_text(root_ / "s" / "cases" / "000002.json");
  EXPECT_NE(record.find("\"status\": \"failed\""), std::string::npos) << record;
}

// Issue 24, item 20: the index columns of cases.csv carry their units, the catalog's.
TEST_F(SweepCli, CasesCsvHeaderCarriesUnits) {
  const auto r = afsim(with({"sweep", "--grid", "hr=70:80:2", "--out", path("s")}, kFew));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = read_text(root_ / "s" / "cases.csv");
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_EQ(header.rfind("case,hr,P_la_mean[mmHg],P_la_sd[mmHg],P_laes_mean[mmHg],", 0), 0u)
      << header;
  for (const char* col : {",SV_mean[ml],SV_sd[ml],", ",EF_mean[%],", ",CO_mean[l/min],",
                          ",TTI_min_mean[mmHg s/min],", ",SW_PVA_sd[%],status,message"})
    EXPECT_NE(header.find(col), std::string::npos) << col << " in " << header;
  // 1 + 1 + 2 * 29 + 2 columns, and every data row has as many cells.
  EXPECT_EQ(std::count(header.begin(), header.end(), ','), 61);
  const std::string row =
      csv.substr(header.size() + 1, csv.find('\n', header.size() + 1) - header.size() - 1);
  EXPECT_EQ(std::count(row.begin(), row.end(), ','), 61) << row;
}

// Issue 24, item 8: a generated design's error names the option the user typed, not a
// design.csv they never wrote.
TEST_F(SweepCli, GeneratedDesignErrorsNameTheOption) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"sweep", "--grid", "heart.lv.E_activ_mmHg_per_ml=2:3:3"},
       "afsim: error: --grid 'heart.lv.E_activ_mmHg_per_ml=2:3:3': unknown key "
       "'heart.lv.E_activ_mmHg_per_ml' (did you mean 'heart.lv.E_active_mmHg_per_ml'?)"},
      {{"sweep", "--grid", "hr=70:80:2", "--grid", "heart.lv.E_active_mmHg_per_ml=-1:1:3"},
       "afsim: error: --grid 'heart.lv.E_active_mmHg_per_ml=-1:1:3': case 1 (-1.0): key "
       "'heart.lv.E_active_mmHg_per_ml' = -1 is out of range: must be >= 0 mmHg/ml"},
      {{"sweep", "--lhs", "4", "--range", "hr=60:70", "--range", "rhythm.hr_bpm=60:70"},
       "afsim: error: --range 'rhythm.hr_bpm=60:70': sets rhythm.hr_bpm again (as --range "
       "'hr=60:70')"},
      {{"sensitivity", "--range", "heart.lv.E_activ_mmHg_per_ml=2:3", "--range", "hr=60:70", "--n",
        "2"},
       "afsim: error: --range 'heart.lv.E_activ_mmHg_per_ml=2:3': unknown key "
       "'heart.lv.E_activ_mmHg_per_ml' (did you mean 'heart.lv.E_active_mmHg_per_ml'?)"},
  };
  for (const auto& [args, message] : cases) {
    const auto r = afsim(with(with(args, {"--out", path("o")}), kFew));
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.err.rfind(message, 0), 0u) << r.err;
    EXPECT_EQ(r.err.find("design.csv"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(root_ / "o"));
  }
}

// Issue 24, item 2: Sobol says how many runs failed, why, and which base samples that dropped.
TEST_F(SweepCli, SensitivityWithEveryRunFailedWritesNoSobolTable) {
  const auto r = afsim({"sensitivity", "--range", "heart.lv.E_passive_mmHg_per_ml=12:14", "--range",
                        "hr=70:80", "--n", "2", "--bootstrap", "10", "--beats", "3", "--transient",
                        "2", "--no-figures", "--quiet", "--out", path("sa")});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(r.err.rfind("afsim: no Sobol indices: 8 of 8 runs failed (the first, case 1: ", 0), 0u)
      << r.err;
  EXPECT_NE(r.err.find("2 of the 2 base samples left out, the indices use 0 (at least 2 are "
                       "needed)"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(root_ / "sa" / "sobol.csv"));
  EXPECT_FALSE(fs::exists(root_ / "sa" / "sobol.md"));
  EXPECT_TRUE(fs::exists(root_ / "sa" / "cases.csv"));  // the cases stay, to look at
}

TEST_F(SweepCli, SensitivityCountsTheBaseSamplesAFailedRunDrops) {
  // E_passive above about 1.5 mmHg/ml leaves the ventricle unable to eject: with seed 3 some
  // points of [0.05, 3] fail and some base samples keep all their runs.
  const auto r = afsim({"sensitivity", "--range", "heart.lv.E_passive_mmHg_per_ml=0.05:1.2",
                        "--range", "hr=70:80", "--n", "8", "--sobol-seed", "3", "--bootstrap", "20",
                        "--beats", "3", "--transient", "2", "--no-figures", "--out", path("sa")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Which runs failed, from cases.csv, and the base samples (4 runs each) they drop.
  const std::string cases = read_text(root_ / "sa" / "cases.csv");
  std::istringstream lines(cases);
  std::string line;
  std::getline(lines, line);
  std::size_t failed = 0, first = 0;
  std::set<std::size_t> dropped;
  while (std::getline(lines, line)) {
    if (line.find(",failed,") == std::string::npos) continue;
    const std::size_t c = std::stoul(line);
    ++failed;
    if (!first) first = c;
    dropped.insert((c - 1) / 4);
  }
  ASSERT_GT(failed, 0u) << "no run failed: choose another range or seed";
  ASSERT_LE(dropped.size(), 6u) << "fewer than 2 base samples left: choose another seed";
  const std::string used = std::to_string(8 - dropped.size());
  const std::string summary = std::to_string(failed) + " of 32 runs failed (the first, case " +
                              std::to_string(first) + ": ";
  const std::string left_out =
      std::to_string(dropped.size()) + " of the 8 base samples left out, the indices use " + used;
  EXPECT_NE(r.err.find("afsim: warning: " + summary), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(left_out + " (n_used in sobol.csv)"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("32 runs (" + std::to_string(failed) + " failed, " +
                       std::to_string(dropped.size()) + " of 8 base samples left out)"),
            std::string::npos)
      << r.out;
  const std::string md = read_text(root_ / "sa" / "sobol.md");
  EXPECT_NE(md.find("Failed runs: " + summary), std::string::npos) << md;
  EXPECT_NE(md.find(left_out + ".\n"), std::string::npos) << md;
  EXPECT_NE(md.find(", " + used + " base samples used"), std::string::npos) << md;
  const std::string csv = read_text(root_ / "sa" / "sobol.csv");
  EXPECT_NE(csv.find("\nSV,ml,heart.lv.E_passive_mmHg_per_ml,"), std::string::npos);
  EXPECT_EQ(csv.find("nan"), std::string::npos) << csv;  // no NaN shown as an estimate
  std::istringstream rows(csv);
  std::getline(rows, line);
  while (std::getline(rows, line)) EXPECT_EQ(line.substr(line.rfind(',') + 1), used) << line;
}

TEST_F(SweepCli, SensitivityRefusesAnUnknownFigureIndexBeforeRunning) {
  const auto r = afsim({"sensitivity", "--range", "heart.lv.E_active_mmHg_per_ml=2:3", "--range",
                        "hr=70:80", "--n", "2", "--figure", "SV,S_V", "--out", path("sa")});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err.rfind("afsim: error: --figure: no index 'S_V' (the indexes: P_la, ", 0), 0u)
      << r.err;
  EXPECT_FALSE(fs::exists(root_ / "sa"));
}

// Issue 24, item 16: --threads takes what study and compare take.
TEST_F(SweepCli, ThreadsCapIsTheOtherCommands) {
  for (const char* cmd : {"sweep", "sensitivity"}) {
    const auto r = afsim({cmd, "--threads", "300", "--out", path("o")});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("--threads: must be a whole number from 1 to 256, got 300"),
              std::string::npos)
        << r.err;
  }
  for (const char* cmd : {"study", "compare"}) {
    const auto r = afsim({cmd, "--threads", "300", "--out", path("o")});
    EXPECT_NE(r.err.find("--threads: must be a whole number from 1 to 256, got 300"),
              std::string::npos)
        << cmd << ": " << r.err << " (the commands' caps differ again)";
  }
}

// Issue 24, item 20: README's mpirun line runs on this machine (Open MPI refuses more ranks
// than cores without --oversubscribe, and a 2-core machine is common).
TEST_F(SweepCli, ReadmeMpirunCommandRunsHere) {
#ifndef AFSIM_TEST_MPIRUN
  GTEST_SKIP() << "afsim built without MPI";
#else
  ASSERT_EQ(afsim(with({"sweep", "--grid", "hr=70:80:2", "--out", path("lhs")}, kFew)).exit_code,
            0);
  const std::string readme = read_text(fs::path(AFSIM_SOURCE_DIR) / "README.md");
  std::istringstream lines(readme);
  std::size_t found = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("mpirun ", 0) != 0) continue;
    ++found;
    std::istringstream words(line);
    std::vector<std::string> argv{AFSIM_TEST_MPIRUN};
    std::string w;
    words >> w;  // mpirun
    while (words >> w) {
      if (w == "build/afsim") w = AFSIM_BINARY;
      if (w == "out/lhs") w = path("lhs");
      argv.push_back(w);
    }
    // As root (CI containers) Open MPI also needs its consent, which no README reader needs.
    if (::geteuid() == 0) argv.insert(argv.begin() + 1, "--allow-run-as-root");
#if defined(__SANITIZE_ADDRESS__)
    // Open MPI's exit-time leaks, as in run_mpirun.
    argv.insert(argv.begin() + 1, {"-x", "ASAN_OPTIONS=detect_leaks=0"});
#endif
    EXPECT_EQ(spawn_and_wait(argv, root_), 0) << line;
  }
  EXPECT_EQ(found, 1u);
#endif
}

}  // namespace
}  // namespace afsim
