#include "afsim/sweep/sweep_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <exception>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>
#include <variant>

#include "afsim/analysis/index_catalog.hpp"
#include "afsim/input/rr_file.hpp"
#include "afsim/output/atomic_file.hpp"
#include "afsim/output/output_directory.hpp"
#include "afsim/output/run_output.hpp"
#include "afsim/output/worker_pool.hpp"
#include "afsim/sweep/case_parameters.hpp"
#include "afsim/sweep/cases_table.hpp"
#include "afsim/version.hpp"

namespace afsim {

namespace {
nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; }
double number_from(const nlohmann::json& j) {
  return j.is_null() ? std::numeric_limits<double>::quiet_NaN() : j.get<double>();
}
}  // namespace

nlohmann::json case_record_to_json(const CaseRecord& r) {
  nlohmann::json idx = nlohmann::json::object();
  for (std::size_t i = 0; i < kIndexCount; ++i)
    idx[std::string(index_catalog()[i].key)] = {{"mean", number_or_null(r.indexes[i].mean)},
                                                {"sd", number_or_null(r.indexes[i].sd)}};
  return {{"case", r.index + 1},
          {"inputs", r.inputs},
          {"fingerprint", r.fingerprint},
          {"seed", r.seed},
          {"status", r.ok ? "ok" : "failed"},
          {"message", r.message},
          {"indexes", idx},
          {"beats", r.beats},
          {"incomplete_beats", r.incomplete_beats},
          {"rr_mean_s", number_or_null(r.rr_mean_s)},
          {"wall_seconds", r.wall_seconds}};
}

CaseRecord case_record_from_json(const nlohmann::json& j) {
  try {
    CaseRecord r;
    const auto number = j.at("case").get<std::size_t>();
    if (number < 1) throw std::runtime_error("case number below 1");
    r.index = number - 1;
    r.inputs = j.at("inputs").get<std::vector<std::string>>();
    r.fingerprint = j.at("fingerprint").get<std::string>();
    r.seed = j.at("seed").get<std::uint64_t>();
    const auto status = j.at("status").get<std::string>();
    if (status != "ok" && status != "failed") throw std::runtime_error("bad status");
    r.ok = status == "ok";
    r.message = j.at("message").get<std::string>();
    const auto& idx = j.at("indexes");
    for (std::size_t i = 0; i < kIndexCount; ++i) {
      const auto& e = idx.at(std::string(index_catalog()[i].key));
      r.indexes[i].mean = number_from(e.at("mean"));
      r.indexes[i].sd = number_from(e.at("sd"));
    }
    r.beats = j.at("beats").get<std::int64_t>();
    r.incomplete_beats = j.at("incomplete_beats").get<std::int64_t>();
    r.rr_mean_s = number_from(j.at("rr_mean_s"));
    r.wall_seconds = j.at("wall_seconds").get<double>();
    return r;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(std::string("malformed case record: ") + e.what());
  }
}

std::string undefined_indexes(const RunSummary& s) {
  std::string names;
  std::size_t count = 0;
  for (std::size_t i = 0; i < kIndexCount; ++i) {
    if (std::isfinite(s.indexes[i].mean)) continue;
    if (count < 4) names += (count ? ", " : "") + std::string(index_catalog()[i].key);
    ++count;
  }
  if (count == 0) return {};
  if (count > 4) names += ", ...";
  const bool none_complete = s.incomplete_beats >= s.beats;
  return std::string(none_complete ? "no collected beat ejected: " : "no valid result: ") +
         std::to_string(count) + " of the " + std::to_string(kIndexCount) +
         " indexes have no value (" + names + "); " + std::to_string(s.incomplete_beats) +
         " of the " + std::to_string(s.beats) +
         " collected beats lack an end-systole or an end-diastole";
}

std::string case_name(std::size_t index) {
  std::string s = std::to_string(index + 1);
  if (s.size() < 6) s.insert(0, 6 - s.size(), '0');
  return s;
}

std::filesystem::path case_record_path(const std::filesystem::path& out, std::size_t index) {
  return out / "cases" / (case_name(index) + ".json");
}

nlohmann::json request_to_json(const ConfigRequest& r) {
  nlohmann::json j;
  j["preset"] = r.preset ? nlohmann::json(*r.preset) : nlohmann::json(nullptr);
  j["config"] = r.file ? nlohmann::json(std::filesystem::absolute(*r.file).string())
                       : nlohmann::json(nullptr);
  // A --set override is its TOML text; a typed shortcut {"key", "value", "origin"}.
  j["overrides"] = nlohmann::json::array();
  for (const auto& o : r.overrides) {
    if (!o.typed()) {
      j["overrides"].push_back(o.text);
      continue;
    }
    nlohmann::json value;
    std::visit([&](const auto& x) { value = x; }, o.value);
    j["overrides"].push_back({{"key", o.key}, {"value", value}, {"origin", o.origin}});
  }
  return j;
}

ConfigRequest request_from_json(const nlohmann::json& j) {
  ConfigRequest r;
  if (!j.at("preset").is_null()) r.preset = j.at("preset").get<std::string>();
  if (!j.at("config").is_null()) r.file = j.at("config").get<std::string>();
  for (const auto& o : j.at("overrides")) {
    if (o.is_string()) {
      r.overrides.emplace_back(o.get<std::string>());
      continue;
    }
    const auto& v = o.at("value");
    ConfigOverride::Value value;
    if (v.is_boolean())
      value = v.get<bool>();
    else if (v.is_number_integer())
      value = v.get<std::int64_t>();
    else if (v.is_number())
      value = v.get<double>();
    else
      value = v.get<std::string>();
    r.overrides.emplace_back(o.at("key").get<std::string>(), std::move(value),
                             o.at("origin").get<std::string>());
  }
  return r;
}

std::vector<Parameters> resolve_sweep_cases(const SweepPlan& plan) {
  std::vector<Parameters> cases;
  cases.reserve(plan.design.rows.size());
  for (std::size_t i = 0; i < plan.design.rows.size(); ++i)
    cases.push_back(case_parameters(plan.base, plan.design, i));
  return cases;
}

std::optional<CaseRecord> run_sweep_case(const SweepPlan& plan, std::size_t index,
                                         const Parameters& p, const std::atomic<bool>* cancel) {
  CaseRecord r;
  r.index = index;
  r.inputs = plan.design.rows.at(index);
  r.fingerprint = parameters_fingerprint(p);
  r.seed = p.simulation.seed;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    std::unique_ptr<BeatsCsvWriter> beats;
    if (plan.keep_beats)
      beats = std::make_unique<BeatsCsvWriter>(
          plan.out / "cases" / (case_name(index) + ".beats.csv"), p);
    RunOptions opt;
    opt.stream_id = 0;  // as afsim run
    opt.cancel = cancel;
    if (beats) opt.on_beat = [&beats](const BeatRecord& b) { beats->write(b); };
    const RunSummary s = run_simulation(p, opt);
    if (const std::string why = undefined_indexes(s); !why.empty())
      throw SolverError(why);  // no valid beat: a failed case, its NaN never reaches cases.csv
    if (beats) beats->commit();
    r.ok = true;
    r.indexes = s.indexes;
    r.beats = s.beats;
    r.incomplete_beats = s.incomplete_beats;
    r.rr_mean_s = s.rr_mean_s;
  } catch (const Interrupted&) {
    return std::nullopt;
  } catch (const SolverError& e) {
    r.message = std::string("simulation failed: ") + e.what();
  } catch (const std::exception& e) {
    r.message = e.what();
  }
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

void commit_case_record(const std::filesystem::path& out, const CaseRecord& r) {
  write_file_atomically(case_record_path(out, r.index), case_record_to_json(r).dump(1) + "\n");
}

std::vector<std::optional<CaseRecord>> load_finished_cases(
    const SweepPlan& plan, const std::vector<std::string>& fingerprints) {
  std::vector<std::optional<CaseRecord>> finished(plan.design.rows.size());
  for (std::size_t i = 0; i < finished.size(); ++i) {
    const auto path = case_record_path(plan.out, i);
    std::ifstream in(path);
    if (!in) continue;
    try {
      CaseRecord r = case_record_from_json(nlohmann::json::parse(in));
      if (r.index == i && r.inputs == plan.design.rows[i] && r.fingerprint == fingerprints[i])
        finished[i] = std::move(r);
    } catch (const std::exception&) {
      // An unreadable record is rerun (and overwritten).
    }
  }
  return finished;
}

void run_case_threads(const std::vector<std::size_t>& todo, int threads_requested,
                      const CaseRunner& run, const RecordSink& sink,
                      const std::function<std::optional<std::size_t>()>& claim) {
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex sink_mutex;
  std::exception_ptr error;
  auto take = [&]() -> std::optional<std::size_t> {
    if (claim) return claim();
    const std::size_t k = next.fetch_add(1);
    if (k >= todo.size()) return std::nullopt;
    return todo[k];
  };
  auto worker = [&] {
    while (!stop.load()) {
      const auto i = take();
      if (!i) return;
      try {
        std::optional<CaseRecord> r = run(*i);
        if (!r) return;  // interrupted
        std::lock_guard lock(sink_mutex);
        sink(std::move(*r));
      } catch (...) {
        std::lock_guard lock(sink_mutex);
        if (!error) error = std::current_exception();
        stop.store(true);
        return;
      }
    }
  };
  // Each worker takes the next case (from `claim` under MPI) until none is left or one failed.
  run_on_threads(std::max(1, threads_requested), worker);
  if (error) std::rethrow_exception(error);
}

namespace {

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw OutputError(path.string() + ": cannot read");
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

nlohmann::json manifest(const SweepPlan& plan, const std::vector<Parameters>& cases,
                        const SweepSettings& settings, const std::string& status,
                        const SweepResult* result) {
  nlohmann::json m;
  m["afsim_version"] = kVersion;
  m["afsim_commit"] = build_commit();
  m["status"] = status;
  nlohmann::json design = plan.origin.is_object() ? plan.origin : nlohmann::json::object();
  design["columns"] = plan.design.columns;
  design["cases"] = plan.design.rows.size();
  design["file"] = "design.csv";
  design["sha256"] = sha256_hex(design_to_csv(plan.design));
  m["design"] = design;
  m["request"] = request_to_json(plan.base);
  m["keep_beats"] = plan.keep_beats;
  nlohmann::json seeds = nlohmann::json::array();
  for (const auto& p : cases) seeds.push_back(p.simulation.seed);
  m["seeds"] = seeds;
  m["random_stream"] = 0;
  m["threads"] = settings.threads;
  m["ranks"] = settings.ranks;
  if (result) {
    double total = 0, lo = 0, hi = 0;
    std::size_t ran = 0;
    for (const auto& r : result->records) {
      total += r.wall_seconds;
      lo = ran ? std::min(lo, r.wall_seconds) : r.wall_seconds;
      hi = std::max(hi, r.wall_seconds);
      ++ran;
    }
    m["cases_ok"] = result->records.size() - result->failed;
    m["cases_failed"] = result->failed;
    m["cases_resumed"] = result->resumed;
    m["cases_run"] = result->ran;
    m["timings"] = {
        {"wall_seconds", result->wall_seconds},
        {"case_seconds_total", total},
        {"case_seconds_mean", ran ? total / static_cast<double>(ran) : 0.0},
        {"case_seconds_min", lo},
        {"case_seconds_max", hi},
        {"cases_per_second",
         result->wall_seconds > 0 ? static_cast<double>(result->ran) / result->wall_seconds : 0.0},
        {"note",
         "wall_seconds and cases_per_second: this invocation (cases_run cases); the case "
         "seconds: every case record, resumed ones included"}};
  }
  return m;
}

}  // namespace

SweepResult run_sweep(const SweepPlan& plan, const SweepSettings& settings) {
  const auto wall0 = std::chrono::steady_clock::now();
  const std::vector<Parameters> cases = resolve_sweep_cases(plan);
  std::vector<std::string> fingerprints;
  for (const auto& p : cases) fingerprints.push_back(parameters_fingerprint(p));
  const auto manifest_path = plan.out / "manifest.json";
  std::vector<std::optional<CaseRecord>> records(cases.size());
  // One writer per directory (output_directory.hpp): a second sweep, or a --resume of this one
  // while it runs, is refused before it reads or changes anything; the kernel releases the lock
  // however this process ends, so a killed sweep resumes. Only here, on rank 0 under MPI: the
  // other ranks send their records to it.
  if (!settings.resume) prepare_output_directory(plan.out);
  const OutputDirectoryLock lock(plan.out);
  if (settings.resume) {
    records = load_finished_cases(plan, fingerprints);
    std::filesystem::create_directories(plan.out / "cases");
    // Temporaries of files that a kill interrupted between naming and renaming them
    // (AtomicFile's ".<name>.tmp-*"): the records in cases/, and cases.csv and manifest.json,
    // which the sweep rewrites as it goes (found by the kill test, tests/app/test_cli_kills.cpp).
    // The lock is held: no other afsim writes here.
    remove_dead_writers_temporaries(plan.out);
  } else {
    std::error_code ec;
    if (std::filesystem::exists(manifest_path, ec))
      throw OutputError(plan.out.string() +
                        ": already holds a sweep (manifest.json): finish it with afsim sweep "
                        "--resume " +
                        plan.out.string() + ", or choose another --out");
    std::filesystem::create_directories(plan.out / "cases", ec);
    if (ec) throw OutputError((plan.out / "cases").string() + ": " + ec.message());
    write_file_atomically(plan.out / "design.csv", design_to_csv(plan.design));
  }
  write_file_atomically(manifest_path,
                        manifest(plan, cases, settings, "running", nullptr).dump(2) + "\n");

  SweepResult result;
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < cases.size(); ++i)
    if (!records[i]) todo.push_back(i);
  result.resumed = cases.size() - todo.size();
  SweepProgress progress;
  progress.total = todo.size();
  progress.resumed = result.resumed;
  const CaseRunner runner = [&](std::size_t i) {
    return run_sweep_case(plan, i, cases.at(i), settings.cancel);
  };
  const RecordSink sink = [&](CaseRecord&& r) {
    if (r.index >= cases.size() || records[r.index]) return;  // not ours, or a duplicate
    commit_case_record(plan.out, r);
    ++progress.done;
    if (!r.ok) ++progress.failed;
    progress.elapsed_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    records[r.index] = std::move(r);
    if (settings.progress) settings.progress(progress);
  };
  if (settings.progress) settings.progress(progress);
  if (settings.executor)
    settings.executor(todo, runner, sink);
  else
    run_case_threads(todo, settings.threads, runner, sink);
  if (settings.cancel && settings.cancel->load()) throw Interrupted();
  for (std::size_t i = 0; i < records.size(); ++i) {
    if (!records[i]) throw std::runtime_error("case " + std::to_string(i + 1) + " did not finish");
    if (!records[i]->ok) ++result.failed;
    result.records.push_back(std::move(*records[i]));
  }
  result.ran = progress.done;
  write_file_atomically(plan.out / "cases.csv", cases_csv(plan.design, result.records));
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  write_file_atomically(manifest_path,
                        manifest(plan, cases, settings, "complete", &result).dump(2) + "\n");
  return result;
}

SweepPlan read_sweep_plan(const std::filesystem::path& out) {
  const auto manifest_path = out / "manifest.json";
  std::error_code ec;
  if (!std::filesystem::exists(manifest_path, ec))
    throw ConfigError("--resume " + out.string() +
                      ": no manifest.json there (not the output directory of afsim sweep)");
  SweepPlan plan;
  plan.out = out;
  try {
    const auto m = nlohmann::json::parse(read_text(manifest_path));
    plan.base = request_from_json(m.at("request"));
    plan.keep_beats = m.at("keep_beats").get<bool>();
    plan.origin = m.at("design");
    for (const char* k : {"columns", "cases", "file", "sha256"}) plan.origin.erase(k);
  } catch (const nlohmann::json::exception& e) {
    throw ConfigError(manifest_path.string() + ": malformed manifest: " + e.what());
  }
  plan.design = read_design_csv(out / "design.csv");
  return plan;
}

}  // namespace afsim
