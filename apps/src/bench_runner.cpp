#include "bench_runner.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "command.h"
#include "core/bench_schedule.h"
#include "octoclear/world_model/atomic_file.h"
#include "octoclear/world_model/error.h"
#include "report_summary.h"

namespace octoclear::apps {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

// /2: rows end in the repeat and plan_seed columns (bench --repeats).
constexpr const char* kJournalMagic = "octoclear.bench.journal/2";
constexpr const char* kBenchFormat = "octoclear.bench/1";

std::atomic<bool> g_interrupted{false};
extern "C" void onInterrupt(int) {
  g_interrupted.store(true);
  std::signal(SIGINT, SIG_DFL);  // a second Ctrl-C ends the process at once
  std::signal(SIGTERM, SIG_DFL);
}

std::string num(double v) {
  if (std::isnan(v)) return "";
  return fixed(v, 3);
}

double parseDouble(const std::string& s, const std::string& what) {
  if (s.empty()) return NAN;
  try {
    std::size_t pos = 0;
    const double v = std::stod(s, &pos);
    if (pos != s.size()) throw std::invalid_argument(s);
    return v;
  } catch (const std::exception&) {
    throw Error(what + ": '" + s + "' is not a number");
  }
}

std::uint64_t parseUnsigned(const std::string& s, const std::string& what) {
  if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos)
    throw Error(what + ": '" + s + "' is not an unsigned integer");
  try {
    return std::stoull(s);
  } catch (const std::exception&) {
    throw Error(what + ": '" + s + "' is larger than 18446744073709551615");
  }
}

long long parseInt(const std::string& s, const std::string& what) {
  try {
    std::size_t pos = 0;
    const long long v = std::stoll(s, &pos);
    if (pos != s.size()) throw std::invalid_argument(s);
    return v;
  } catch (const std::exception&) {
    throw Error(what + ": '" + s + "' is not an integer");
  }
}

std::string joinCsv(const std::vector<std::string>& fields) {
  std::string line;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i) line += ',';
    line += csvField(fields[i]);
  }
  return line;
}

std::string hex8(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%08x", v);
  return buf;
}

Json benchJson(const BenchConfig& c) {
  Json j;
  j["format"] = kBenchFormat;
  j["version"] = versionString();
  j["preset"] = c.preset;
  j["objects"] = c.objects;
  j["scenes"] = c.scenes;
  j["methods"] = c.methods;
  j["perceive"] = c.perceive;
  j["seed_base"] = c.seed_base;
  j["seed_rule"] = "seed = seed_base + 1000 * objects + scene + 1";
  j["repeats"] = c.repeats;
  j["plan_seed_rule"] = "plan_seed = seed + 1000003 * repeat (repeat 0 plans with the scene's seed)";
  j["motion"] = c.planning.motion;
  j["grasps"] = c.planning.grasps;
  j["time_budget_s"] = c.planning.time_budget_s;
  j["max_motion_calls"] = c.planning.max_motion_calls;
  j["max_replans"] = c.planning.max_replans;
  j["drive_around"] = c.planning.drive_around;
  j["grasp_base_by_blockers"] = c.planning.base_by_blockers;
  if (c.shard_count > 1) j["shard"] = std::to_string(c.shard_index) + "/" + std::to_string(c.shard_count);
  return j;
}

struct JobKey {
  int objects;
  int scene;
  int repeat;
  int method_index;
  bool operator<(const JobKey& o) const {
    return std::tie(objects, scene, repeat, method_index) <
           std::tie(o.objects, o.scene, o.repeat, o.method_index);
  }
};

/// Appends whole lines to the journal, one write() per line, flushed to disk.
class Journal {
 public:
  explicit Journal(const fs::path& path) : path_(path) {
    fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw Error("cannot open journal '" + path.string() + "' for appending");
  }
  ~Journal() {
    if (fd_ >= 0) ::close(fd_);
  }
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;
  void append(const RunRow& row) {
    const std::string body = joinCsv(rowFields(row));
    const std::string line = body + "," + hex8(crc32(body)) + "\n";
    std::size_t done = 0;
    while (done < line.size()) {
      const ssize_t n = ::write(fd_, line.data() + done, line.size() - done);
      if (n < 0) {
        if (errno == EINTR) continue;
        throw Error("cannot append to journal '" + path_.string() + "' (disk full?)");
      }
      done += static_cast<std::size_t>(n);
    }
    ::fdatasync(fd_);
  }

 private:
  fs::path path_;
  int fd_ = -1;
};

/// Reads the finished rows of a journal. Lines that are cut off (no newline), fail their
/// checksum or do not parse are dropped (their jobs run again); `dropped` counts them.
std::vector<RunRow> readJournal(const fs::path& path, const std::string& expected_header,
                                int& dropped) {
  dropped = 0;
  std::vector<RunRow> rows;
  if (!fs::exists(path)) return rows;
  const std::string text = readFile(path);
  std::size_t pos = 0;
  bool first = true;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) {  // half-written last line
      ++dropped;
      break;
    }
    const std::string line = text.substr(pos, nl - pos);
    pos = nl + 1;
    if (first) {
      first = false;
      if (line != expected_header)
        throw Error("journal '" + path.string() + "' was written by other bench settings ('" +
                    line + "', expected '" + expected_header +
                    "'); use --overwrite to start again");
      continue;
    }
    const std::size_t comma = line.rfind(',');
    if (comma == std::string::npos || hex8(crc32(line.substr(0, comma))) != line.substr(comma + 1)) {
      ++dropped;
      continue;
    }
    std::vector<std::string> fields;
    if (!splitCsvLine(line.substr(0, comma), fields)) {
      ++dropped;
      continue;
    }
    try {
      rows.push_back(rowFromFields(fields, path.string()));
    } catch (const Error&) {
      ++dropped;
    }
  }
  return rows;
}

/// The progress display: a bar redrawn in place on a terminal, one line per job otherwise.
class Progress {
 public:
  Progress(std::size_t total, std::size_t already_done, int jobs, int repeats)
      : total_(total), done_(already_done), start_done_(already_done), jobs_(jobs),
        repeats_(repeats), tty_(stderrIsTerminal()), start_(std::chrono::steady_clock::now()) {
    if (already_done > 0)
      std::cerr << "bench: resuming, " << already_done << " of " << total
                << " jobs already in the journal\n";
  }
  void finished(const RunRow& row) {
    ++done_;
    if (row.validated) ++ok_;
    const double elapsed_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const std::size_t ran = done_ - start_done_;
    const double eta_s = ran ? elapsed_s / ran * static_cast<double>(total_ - done_) : 0.0;
    if (tty_) {
      const int width = 30;
      const int filled = static_cast<int>(width * done_ / std::max<std::size_t>(total_, 1));
      std::string bar(filled, '#');
      bar += std::string(width - filled, '.');
      std::fprintf(stderr, "\r[%s] %zu/%zu jobs  validated %zu  elapsed %s  eta %s   ",
                   bar.c_str(), done_, total_, ok_,
                   readableDuration(elapsed_s * 1000).c_str(),
                   readableDuration(eta_s * 1000).c_str());
      if (done_ == total_) std::fprintf(stderr, "\n");
      std::fflush(stderr);
    } else {
      const std::string repeat = repeats_ > 1 ? " repeat=" + std::to_string(row.repeat) : "";
      std::fprintf(stderr,
                   "bench: %zu/%zu objects=%d scene=%d%s method=%s status=%s moved=%d "
                   "moved_twice=%d (%s)\n",
                   done_, total_, row.objects, row.scene_index, repeat.c_str(), row.method.c_str(),
                   row.status.c_str(), row.obstacles_moved, row.moved_twice,
                   readableDuration(row.times.total_ms).c_str());
    }
  }
  void endLine() {
    if (tty_ && done_ != total_) std::fprintf(stderr, "\n");
  }

 private:
  std::size_t total_, done_, start_done_, ok_ = 0;
  int jobs_;
  int repeats_;
  bool tty_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace

const std::vector<std::string>& runColumns() {
  static const std::vector<std::string> cols{
      "objects", "scene", "method", "seed", "perceive", "status", "success", "validated",
      "target_id", "objects_in_scene", "objects_found", "obstacles_moved", "moved_twice",
      "obstacle_moves", "replans", "task_planner_calls", "motion_planner_calls", "plan_actions", "reason",
      "t_generate_ms", "t_render_ms", "t_perceive_ms", "t_plan_ms", "t_task_planner_ms",
      "t_motion_planner_ms", "t_validate_ms", "t_total_ms", "version", "host",
      // Appended later (older files end at "host"; they are still read).
      "time_capped", "obstructions_dropped", "base_moves_merged",
      // bench --repeats (older files end at "base_moves_merged": repeat 0, planned with "seed").
      "repeat", "plan_seed",
      // method optimal (empty for the other methods), then put-downs relaxed to the target's NGR
      // (older files end at "plan_seed": read as empty / 0).
      "opt_lower", "opt_upper", "opt_proven", "relaxed_put_downs"};
  return cols;
}

std::vector<std::string> rowFields(const RunRow& r) {
  const auto& t = r.times;
  return {std::to_string(r.objects), std::to_string(r.scene_index), r.method,
          std::to_string(r.seed), r.perceive ? "1" : "0", r.status, r.success ? "1" : "0",
          r.validated ? "1" : "0", std::to_string(r.target_id),
          std::to_string(r.objects_in_scene), std::to_string(r.objects_found),
          std::to_string(r.obstacles_moved), std::to_string(r.moved_twice),
          std::to_string(r.obstacle_moves), std::to_string(r.replans), std::to_string(r.task_planner_calls),
          std::to_string(r.motion_planner_calls), std::to_string(r.plan_actions), r.reason,
          num(t.generate_ms), num(t.render_ms), num(t.perceive_ms), num(t.plan_ms),
          num(t.task_planner_ms), num(t.motion_planner_ms), num(t.validate_ms),
          num(t.total_ms), versionString(), hostName(), r.time_capped ? "1" : "0",
          std::to_string(r.obstructions_dropped), std::to_string(r.base_moves_merged),
          std::to_string(r.repeat), std::to_string(r.plan_seed),
          r.method == "optimal" ? std::to_string(r.opt_lower) : std::string(),
          r.method == "optimal" ? std::to_string(r.opt_upper) : std::string(),
          r.method == "optimal" ? (r.opt_proven ? "1" : "0") : std::string(),
          std::to_string(r.relaxed_put_downs)};
}

std::uint64_t benchPlanSeed(std::uint64_t scene_seed, int repeat) {
  return scene_seed + 1000003ull * static_cast<std::uint64_t>(repeat);
}

namespace {
/// Columns of runs.csv up to "host": rows written before the appended columns.
constexpr std::size_t kFirstColumns = 29;
/// Columns up to "base_moves_merged": rows written before bench --repeats.
constexpr std::size_t kBeforeRepeatColumns = 32;
/// Columns up to "plan_seed": rows written before the optimum's columns and relaxed_put_downs.
constexpr std::size_t kBeforeOptimumColumns = 34;
}  // namespace

RunRow rowFromFields(const std::vector<std::string>& f, const std::string& source) {
  const auto& cols = runColumns();
  if (f.size() != cols.size() && f.size() != kBeforeOptimumColumns && f.size() != kBeforeRepeatColumns &&
      f.size() != kFirstColumns)
    throw Error(source + ": a row has " + std::to_string(f.size()) + " fields, expected " +
                std::to_string(cols.size()) + " (or " + std::to_string(kBeforeOptimumColumns) + ", " +
                std::to_string(kBeforeRepeatColumns) + " or " + std::to_string(kFirstColumns) +
                " from an older version)");
  auto I = [&](std::size_t i) { return static_cast<int>(parseInt(f[i], source + " " + cols[i])); };
  auto D = [&](std::size_t i) { return parseDouble(f[i], source + " " + cols[i]); };
  RunRow r;
  r.objects = I(0);
  r.scene_index = I(1);
  r.method = f[2];
  r.seed = parseUnsigned(f[3], source + " seed");
  r.perceive = f[4] == "1";
  r.status = f[5];
  r.success = f[6] == "1";
  r.validated = f[7] == "1";
  r.target_id = I(8);
  r.objects_in_scene = I(9);
  r.objects_found = I(10);
  r.obstacles_moved = I(11);
  r.moved_twice = I(12);
  r.obstacle_moves = I(13);
  r.replans = I(14);
  r.task_planner_calls = I(15);
  r.motion_planner_calls = I(16);
  r.plan_actions = I(17);
  r.reason = f[18];
  r.times.generate_ms = D(19);
  r.times.render_ms = D(20);
  r.times.perceive_ms = D(21);
  r.times.plan_ms = D(22);
  r.times.task_planner_ms = D(23);
  r.times.motion_planner_ms = D(24);
  r.times.validate_ms = D(25);
  r.times.total_ms = D(26);
  if (f.size() > kFirstColumns) {
    r.time_capped = f[29] == "1";
    r.obstructions_dropped = I(30);
    r.base_moves_merged = I(31);
  }
  r.plan_seed = r.seed;
  if (f.size() > kBeforeRepeatColumns) {
    r.repeat = I(32);
    if (r.repeat < 0)
      throw Error(source + " repeat: '" + f[32] + "' is negative (expected a repeat number from 0)");
    r.plan_seed = parseUnsigned(f[33], source + " plan_seed");
  }
  if (f.size() > kBeforeOptimumColumns) {
    if (!f[34].empty()) r.opt_lower = I(34);
    if (!f[35].empty()) r.opt_upper = I(35);
    r.opt_proven = f[36] == "1";
    r.relaxed_put_downs = I(37);
  }
  return r;
}

namespace {

/// Refuses a bench configuration the command line could not have checked (sizes, methods,
/// repeats, jobs, shard).
void checkBenchConfig(const BenchConfig& c) {
  if (c.objects.empty()) throw Error("--objects: give at least one size");
  for (int n : c.objects)
    if (n < 1) throw Error("--objects: " + std::to_string(n) + " is not a positive count");
  if (c.scenes < 1) throw Error("--scenes: " + std::to_string(c.scenes) + " must be >= 1");
  if (c.methods.empty()) throw Error("--methods: give at least one method");
  for (const auto& m : c.methods)
    if (std::find(knownMethods().begin(), knownMethods().end(), m) == knownMethods().end())
      throw Error("--methods: unknown method '" + m + "' (known: ngr, srivastava, dogar, dogar-waiting, optimal)");
  if (std::set<std::string>(c.methods.begin(), c.methods.end()).size() != c.methods.size())
    throw Error("--methods: a method is listed twice");
  if (std::set<int>(c.objects.begin(), c.objects.end()).size() != c.objects.size())
    throw Error("--objects: a size is listed twice");
  if (c.jobs < 1) throw Error("--jobs: " + std::to_string(c.jobs) + " must be >= 1");
  if (c.repeats < 1) throw Error("--repeats: " + std::to_string(c.repeats) + " must be >= 1");
  if (c.shard_count < 1 || c.shard_index < 1 || c.shard_index > c.shard_count)
    throw Error("--shard: " + std::to_string(c.shard_index) + "/" + std::to_string(c.shard_count) +
                " is not a shard; expected I/N with 1 <= I <= N");
}

/// --resume: the bench.json of the interrupted run must hold the same settings.
void checkResumedSettings(const fs::path& bench_path, const Json& config_json) {
  Json old;
  try {
    old = Json::parse(readFile(bench_path));
  } catch (const nlohmann::json::exception& e) {
    throw Error("'" + bench_path.string() + "' is not valid JSON: " + e.what());
  }
  for (auto it = config_json.begin(); it != config_json.end(); ++it) {
    if (!old.contains(it.key()) || old[it.key()] != it.value())
      throw Error("--resume: '" + bench_path.string() + "' was made with " + it.key() + " = " +
                  (old.contains(it.key()) ? old[it.key()].dump() : std::string("(absent)")) +
                  ", this command has " + it.value().dump() +
                  "; use the same settings, or --overwrite to start again");
  }
}

/// The job list of this shard, in the order runs.csv lists them (size, scene, repeat, method).
void benchJobs(const BenchConfig& c, std::vector<SceneJob>& jobs, std::vector<JobKey>& keys) {
  for (std::size_t ni = 0; ni < c.objects.size(); ++ni)
    for (int s = 0; s < c.scenes; ++s) {
      if (benchShardOf(static_cast<int>(ni), s, c.scenes, c.shard_count) != c.shard_index) continue;
      const int n = c.objects[ni];
      for (int rep = 0; rep < c.repeats; ++rep)
        for (std::size_t m = 0; m < c.methods.size(); ++m) {
          SceneJob job;
          job.preset = c.preset;
          job.objects = n;
          job.scene_index = s;
          job.seed = benchSceneSeed(n, s, c.seed_base);
          job.method = c.methods[m];
          job.perceive = c.perceive;
          job.planning = c.planning;
          jobs.push_back(job);
          keys.push_back({n, s, rep, static_cast<int>(m)});
        }
    }
}

/// With --resume, the finished jobs of the journal into `results` (returns how many); then the
/// journal rewritten with only its good lines, so that appending starts on a clean line.
std::size_t resumeFromJournal(const BenchConfig& c, const fs::path& journal_path, const std::string& header,
                              const std::map<JobKey, std::size_t>& index_of,
                              std::vector<std::optional<RunRow>>& results) {
  std::size_t already = 0;
  if (c.existing == ExistingOutput::Resume) {
    int dropped = 0;
    const auto rows = readJournal(journal_path, header, dropped);
    for (const auto& r : rows) {
      const auto m = std::find(c.methods.begin(), c.methods.end(), r.method) - c.methods.begin();
      const auto it = index_of.find({r.objects, r.scene_index, r.repeat, static_cast<int>(m)});
      if (it == index_of.end() || results[it->second]) continue;
      results[it->second] = r;
      ++already;
    }
    if (dropped > 0)
      std::cerr << "bench: " << dropped
                << " incomplete line(s) in the journal (an interrupted write); those jobs run "
                   "again\n";
  }
  {
    std::string text = header + "\n";
    for (const auto& r : results)
      if (r) {
        const std::string body = joinCsv(rowFields(*r));
        text += body + "," + hex8(crc32(body)) + "\n";
      }
    writeFileAtomic(journal_path, text);
  }
  return already;
}

/// Work units: the unfinished jobs of one scene, so that the scene is generated (and
/// perceived) once for all its methods and repeats; in the order the workers start them, the
/// expected-longest first (benchStartOrder), so that both workers stay busy to the end.
std::vector<std::vector<std::size_t>> workUnits(const std::vector<SceneJob>& jobs,
                                                const std::vector<std::optional<RunRow>>& results) {
  std::vector<std::vector<std::size_t>> units;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (results[i]) continue;
    if (!units.empty() && jobs[units.back().front()].objects == jobs[i].objects &&
        jobs[units.back().front()].scene_index == jobs[i].scene_index)
      units.back().push_back(i);
    else
      units.push_back({i});
  }
  std::vector<BenchUnit> costs;
  for (const auto& u : units) costs.push_back({jobs[u.front()].objects, static_cast<int>(u.size())});
  std::vector<std::vector<std::size_t>> todo;
  for (std::size_t k : benchStartOrder(costs)) todo.push_back(std::move(units[k]));
  return todo;
}

/// The summary's input of a bench's rows: its sizes, methods, scenes and repeats as `c` says.
SummaryInput summaryInputOf(const BenchConfig& c, const std::vector<RunRow>& rows, const std::string& command_line) {
  SummaryInput in;
  in.rows = rows;
  in.sizes = c.objects;
  in.methods = c.methods;
  in.perceive = c.perceive;
  in.preset = c.preset;
  in.scenes = c.scenes;
  in.repeats = c.repeats;
  in.command_line = command_line;
  return in;
}

/// summary.md, summary.png and the terminal table of a whole bench's rows.
void writeBenchSummaries(const BenchConfig& c, const std::vector<RunRow>& rows, std::size_t already, double wall_s) {
  SummaryInput in = summaryInputOf(c, rows, c.command_line);
  in.wall_s = already == 0 ? wall_s : NAN;
  in.jobs = c.jobs;
  in.host = hostName();
  writeFileAtomic(c.out / "summary.md", summaryMarkdown(in));
  writeSummaryImage(c.out / "summary.png", in);

  std::cout << summaryTerminal(in);
  std::cout << "wrote " << (c.out / "runs.csv").string() << ", summary.md, summary.png ("
            << rows.size() << " runs, " << readableDuration(wall_s * 1000) << ")\n";
}

}  // namespace

int runBench(const BenchConfig& c) {
  checkBenchConfig(c);
  const std::vector<std::string> outputs{"bench.json", "runs.journal", "runs.csv", "summary.md",
                                         "summary.png", "shard.json"};
  prepareOutputDirectory(c.out, c.existing, outputs, {}, "--overwrite (start again) or --resume");

  const Json config_json = benchJson(c);
  const std::string config_text = config_json.dump(2) + "\n";
  const fs::path bench_path = c.out / "bench.json";
  if (c.existing == ExistingOutput::Resume && fs::exists(bench_path)) checkResumedSettings(bench_path, config_json);
  writeFileAtomic(bench_path, config_text);

  // The job list, in the order runs.csv lists them.
  std::vector<SceneJob> jobs;
  std::vector<JobKey> keys;
  benchJobs(c, jobs, keys);
  std::map<JobKey, std::size_t> index_of;
  for (std::size_t i = 0; i < keys.size(); ++i) index_of[keys[i]] = i;

  // Finished jobs from an interrupted run.
  const fs::path journal_path = c.out / "runs.journal";
  const std::string header = std::string(kJournalMagic) + " config=" + hex8(crc32(config_text));
  std::vector<std::optional<RunRow>> results(jobs.size());
  const std::size_t already = resumeFromJournal(c, journal_path, header, index_of, results);
  const std::vector<std::vector<std::size_t>> todo = workUnits(jobs, results);

  const auto wall_start = std::chrono::steady_clock::now();
  Journal journal(journal_path);
  Progress progress(jobs.size(), already, c.jobs, c.repeats);
  std::mutex mutex;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> internal_error{false};
  g_interrupted.store(false);
  auto old_int = std::signal(SIGINT, onInterrupt);
  auto old_term = std::signal(SIGTERM, onInterrupt);
  std::string journal_error;

  auto worker = [&]() {
    while (!g_interrupted.load()) {
      const std::size_t k = next.fetch_add(1);
      if (k >= todo.size()) return;
      std::vector<PlanRun> runs;
      for (std::size_t i : todo[k])
        runs.push_back({jobs[i].method, keys[i].repeat, benchPlanSeed(jobs[i].seed, keys[i].repeat)});
      const std::vector<RunRow> rows = runScenePlans(jobs[todo[k].front()], runs);
      std::lock_guard<std::mutex> lock(mutex);
      for (std::size_t r = 0; r < rows.size(); ++r) {
        if (rows[r].status == "internal_error") internal_error.store(true);
        try {
          journal.append(rows[r]);
        } catch (const Error& e) {
          journal_error = e.what();
          g_interrupted.store(true);
          return;
        }
        results[todo[k][r]] = rows[r];
        progress.finished(rows[r]);
      }
    }
  };
  const int threads = std::max(1, std::min<int>(c.jobs, static_cast<int>(todo.size())));
  if (!todo.empty()) {
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
    worker();
    for (auto& th : pool) th.join();
  }
  std::signal(SIGINT, old_int);
  std::signal(SIGTERM, old_term);
  progress.endLine();
  if (!journal_error.empty()) throw Error(journal_error);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  std::size_t finished = 0;
  for (const auto& r : results) finished += r ? 1 : 0;
  if (finished < results.size()) {
    std::cerr << "bench: interrupted after " << finished << " of " << results.size()
              << " jobs; the journal keeps them. Continue with the same command and --resume.\n";
    return kExitNoResult;
  }

  std::vector<RunRow> rows;
  rows.reserve(results.size());
  for (auto& r : results) rows.push_back(*r);  // in job order: objects, scene, repeat, method

  std::string csv = joinCsv(runColumns()) + "\n";
  for (const auto& r : rows) csv += joinCsv(rowFields(r)) + "\n";
  writeFileAtomic(c.out / "runs.csv", csv);

  if (c.shard_count > 1) {
    Json shard;
    shard["shard"] = std::to_string(c.shard_index) + "/" + std::to_string(c.shard_count);
    shard["runs"] = rows.size();
    shard["jobs"] = c.jobs;
    shard["host"] = hostName();
    if (already == 0) shard["wall_s"] = wall_s;
    else shard["wall_s"] = nullptr;
    shard["command"] = c.command_line;
    writeFileAtomic(c.out / "shard.json", shard.dump(2) + "\n");
    std::cout << "bench: shard " << c.shard_index << "/" << c.shard_count << " wrote "
              << (c.out / "runs.csv").string() << " (" << rows.size() << " runs, "
              << readableDuration(wall_s * 1000)
              << "); combine the shards with `octoclear bench merge DIR... --out D`\n";
    return internal_error.load() ? kExitInternalError : kExitOk;
  }

  writeBenchSummaries(c, rows, already, wall_s);
  return internal_error.load() ? kExitInternalError : kExitOk;
}

int benchShardOf(int size_position, int scene, int scenes_per_size, int shard_count) {
  const long long unit = static_cast<long long>(size_position) * scenes_per_size + scene;
  return static_cast<int>(unit % shard_count) + 1;
}

namespace {

Json readBenchJson(const fs::path& dir) {
  const fs::path path = dir / "bench.json";
  if (!fs::exists(path))
    throw Error("bench merge: " + dir.string() + " has no bench.json (expected the --out of a `bench --shard I/N` run)");
  try {
    return Json::parse(readFile(path));
  } catch (const nlohmann::json::exception& e) {
    throw Error("bench merge: '" + path.string() + "' is not valid JSON: " + e.what());
  }
}

std::pair<int, int> parseShard(const std::string& text, const std::string& what) {
  int i = 0, n = 0;
  char slash = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &i, &slash, &n, &extra) != 3 || slash != '/' || n < 1 || i < 1 || i > n)
    throw Error(what + ": '" + text + "' is not a shard; expected I/N with 1 <= I <= N, e.g. 2/8");
  return {i, n};
}

}  // namespace

std::pair<int, int> parseBenchShard(const std::string& text) { return parseShard(text, "--shard"); }

namespace {

/// One shard's directory, its bench.json and shard.json, and its index I of I/N.
struct Shard {
  fs::path dir;
  Json bench;
  int index = 0;
  Json info;
};

/// The shards of mc.shards, checked: each a shard of the same bench (every setting equal), none
/// twice, none missing, each finished; `count` is their N.
std::vector<Shard> readShards(const BenchMergeConfig& mc, int& count) {
  std::vector<Shard> shards;
  count = 0;
  for (const auto& dir : mc.shards) {
    Shard sh;
    sh.dir = dir;
    sh.bench = readBenchJson(dir);
    if (!sh.bench.contains("shard") || !sh.bench["shard"].is_string())
      throw Error("bench merge: " + (dir / "bench.json").string() +
                  " is a whole bench, not a shard (expected a run with --shard I/N)");
    const auto [i, n] = parseShard(sh.bench["shard"].get<std::string>(), (dir / "bench.json").string() + " shard");
    sh.index = i;
    if (count == 0) count = n;
    if (n != count)
      throw Error("bench merge: " + dir.string() + " is shard " + std::to_string(i) + "/" + std::to_string(n) + ", but " +
                  shards.front().dir.string() + " is one of " + std::to_string(count) + " shards");
    for (const auto& other : shards)
      if (other.index == i)
        throw Error("bench merge: " + dir.string() + " and " + other.dir.string() + " are both shard " +
                    std::to_string(i) + "/" + std::to_string(n));
    if (!shards.empty()) {
      const Json& first = shards.front().bench;
      std::set<std::string> keys;
      for (auto it = first.begin(); it != first.end(); ++it) keys.insert(it.key());
      for (auto it = sh.bench.begin(); it != sh.bench.end(); ++it) keys.insert(it.key());
      for (const auto& k : keys) {
        if (k == "shard") continue;
        const std::string a = first.contains(k) ? first[k].dump() : "(absent)";
        const std::string b = sh.bench.contains(k) ? sh.bench[k].dump() : "(absent)";
        if (a != b)
          throw Error("bench merge: " + (dir / "bench.json").string() + " has " + k + " = " + b + ", but " +
                      (shards.front().dir / "bench.json").string() + " has " + a +
                      "; the shards of one bench must share every setting");
      }
    }
    const fs::path info = dir / "shard.json";
    if (!fs::exists(dir / "runs.csv") || !fs::exists(info))
      throw Error("bench merge: shard " + std::to_string(i) + "/" + std::to_string(n) + " in " + dir.string() +
                  " has not finished (no runs.csv / shard.json); run it again with --resume");
    try {
      sh.info = Json::parse(readFile(info));
    } catch (const nlohmann::json::exception& e) {
      throw Error("bench merge: '" + info.string() + "' is not valid JSON: " + e.what());
    }
    shards.push_back(std::move(sh));
  }
  for (int i = 1; i <= count; ++i)
    if (std::none_of(shards.begin(), shards.end(), [&](const Shard& s) { return s.index == i; }))
      throw Error("bench merge: shard " + std::to_string(i) + "/" + std::to_string(count) +
                  " is missing (give the directories of all " + std::to_string(count) + " shards)");

  return shards;
}

/// The bench's settings from a shard's bench.json (`dir` names it in messages).
BenchConfig mergedSettings(const Json& j, const fs::path& dir) {
  BenchConfig c;
  try {
    c.preset = j.at("preset").get<std::string>();
    c.objects = j.at("objects").get<std::vector<int>>();
    c.scenes = j.at("scenes").get<int>();
    c.methods = j.at("methods").get<std::vector<std::string>>();
    c.perceive = j.at("perceive").get<bool>();
    c.repeats = j.at("repeats").get<int>();
    c.seed_base = j.at("seed_base").get<std::uint64_t>();
  } catch (const nlohmann::json::exception& e) {
    throw Error("bench merge: " + (dir / "bench.json").string() + ": " + e.what());
  }
  return c;
}

}  // namespace

int runBenchMerge(const BenchMergeConfig& mc) {
  if (mc.shards.empty()) throw Error("bench merge: give the shards' directories");
  int count = 0;
  const std::vector<Shard> shards = readShards(mc, count);

  // The settings, from the shards' bench.json.
  const Json& j = shards.front().bench;
  const BenchConfig c = mergedSettings(j, shards.front().dir);
  std::map<JobKey, std::optional<RunRow>> rows_by_key;
  for (std::size_t ni = 0; ni < c.objects.size(); ++ni)
    for (int s = 0; s < c.scenes; ++s)
      for (int rep = 0; rep < c.repeats; ++rep)
        for (std::size_t m = 0; m < c.methods.size(); ++m)
          rows_by_key[{c.objects[ni], s, rep, static_cast<int>(m)}] = std::nullopt;
  std::map<int, std::size_t> position_of_size;
  for (std::size_t ni = 0; ni < c.objects.size(); ++ni) position_of_size[c.objects[ni]] = ni;

  double wall_s = 0;
  std::set<std::string> hosts;
  int jobs = 0;
  for (const auto& sh : shards) {
    const fs::path csv_path = sh.dir / "runs.csv";
    const std::string text = readFile(csv_path);
    std::size_t pos = 0;
    int line_no = 0;
    while (pos < text.size()) {
      std::size_t nl = text.find('\n', pos);
      if (nl == std::string::npos) nl = text.size();
      const std::string line = text.substr(pos, nl - pos);
      pos = nl + 1;
      ++line_no;
      const std::string where = csv_path.string() + ":" + std::to_string(line_no);
      if (line_no == 1) {
        if (line != joinCsv(runColumns()))
          throw Error("bench merge: " + where + ": the header is not this version's runs.csv columns");
        continue;
      }
      std::vector<std::string> fields;
      if (!splitCsvLine(line, fields)) throw Error("bench merge: " + where + ": malformed CSV line");
      const RunRow r = rowFromFields(fields, where);
      const auto m = std::find(c.methods.begin(), c.methods.end(), r.method) - c.methods.begin();
      const auto it = rows_by_key.find({r.objects, r.scene_index, r.repeat, static_cast<int>(m)});
      if (it == rows_by_key.end())
        throw Error("bench merge: " + where + ": a run (objects " + std::to_string(r.objects) + ", scene " +
                    std::to_string(r.scene_index) + ", method " + r.method + ") that is not in the bench's settings");
      if (benchShardOf(static_cast<int>(position_of_size[r.objects]), r.scene_index, c.scenes, count) != sh.index)
        throw Error("bench merge: " + where + ": the run of objects " + std::to_string(r.objects) + " scene " +
                    std::to_string(r.scene_index) + " belongs to another shard than " + std::to_string(sh.index) + "/" +
                    std::to_string(count));
      if (it->second)
        throw Error("bench merge: " + where + ": the run of objects " + std::to_string(r.objects) + " scene " +
                    std::to_string(r.scene_index) + " method " + r.method + " is listed twice");
      it->second = r;
    }
    const Json& w = sh.info["wall_s"];
    if (w.is_number() && !std::isnan(wall_s)) wall_s = std::max(wall_s, w.get<double>());
    else wall_s = NAN;
    if (sh.info.contains("host") && sh.info["host"].is_string()) hosts.insert(sh.info["host"].get<std::string>());
    if (sh.info.contains("jobs") && sh.info["jobs"].is_number_integer()) jobs = std::max(jobs, sh.info["jobs"].get<int>());
  }
  std::vector<RunRow> rows;
  for (const auto& [key, r] : rows_by_key) {
    if (!r)
      throw Error("bench merge: no run of objects " + std::to_string(key.objects) + " scene " + std::to_string(key.scene) +
                  " repeat " + std::to_string(key.repeat) + " method " + c.methods[key.method_index] + " in shard " +
                  std::to_string(benchShardOf(static_cast<int>(position_of_size[key.objects]), key.scene, c.scenes, count)) +
                  "/" + std::to_string(count));
  }
  // In job order: objects in the order of the size list, scene, repeat, method.
  for (int n : c.objects)
    for (int s = 0; s < c.scenes; ++s)
      for (int rep = 0; rep < c.repeats; ++rep)
        for (std::size_t m = 0; m < c.methods.size(); ++m) rows.push_back(*rows_by_key[{n, s, rep, static_cast<int>(m)}]);

  for (const auto& sh : shards) {
    std::error_code ec;
    if (fs::equivalent(sh.dir, mc.out, ec))
      throw Error("bench merge: --out " + mc.out.string() + " is the shard directory " + sh.dir.string() +
                  " (inputs are never overwritten)");
  }
  prepareOutputDirectory(mc.out, mc.overwrite ? ExistingOutput::Overwrite : ExistingOutput::Refuse,
                   {"bench.json", "runs.csv", "summary.md", "summary.png"}, {}, "--overwrite");
  Json merged = j;
  merged.erase("shard");
  writeFileAtomic(mc.out / "bench.json", merged.dump(2) + "\n");
  std::string csv = joinCsv(runColumns()) + "\n";
  for (const auto& r : rows) csv += joinCsv(rowFields(r)) + "\n";
  writeFileAtomic(mc.out / "runs.csv", csv);

  SummaryInput in = summaryInputOf(c, rows, mc.command_line);
  for (const auto& sh : shards)
    if (sh.index == 1 && sh.info.contains("command") && sh.info["command"].is_string())
      in.command_line += "` of `" + sh.info["command"].get<std::string>();
  in.wall_s = wall_s;
  in.jobs = std::max(jobs, 1);
  std::string host_list;
  for (const auto& h : hosts) host_list += (host_list.empty() ? "" : ",") + h;
  in.host = host_list.empty() ? hostName() : host_list;
  writeFileAtomic(mc.out / "summary.md", summaryMarkdown(in));
  writeSummaryImage(mc.out / "summary.png", in);
  std::cout << summaryTerminal(in);
  std::cout << "wrote " << (mc.out / "runs.csv").string() << ", summary.md, summary.png (" << rows.size()
            << " runs from " << count << " shards)\n";
  return kExitOk;
}

}  // namespace octoclear::apps
