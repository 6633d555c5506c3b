// External planner adapter: writes the task, runs the command template through /bin/sh in its
// own process group with a time limit, reads the plan back and validates it.
#include "octoclear/pddl/external_planner.h"

#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "octoclear/pddl/validator.h"
#include "octoclear/pddl/writer.h"
#include "octoclear/world_model/atomic_file.h"
#include "octoclear/world_model/error.h"

namespace octoclear::pddl {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') q += "'\\''"; else q += c;
  }
  return q + "'";
}

std::string replaceAll(std::string s, const std::string& from, const std::string& to) {
  std::size_t pos = 0;
  while ((pos = s.find(from, pos)) != std::string::npos) {
    s.replace(pos, from.size(), to);
    pos += to.size();
  }
  return s;
}

// The program a command starts with (first word, skipping VAR=value assignments).
std::string programOf(const std::string& cmd) {
  std::istringstream is(cmd);
  std::string w;
  while (is >> w) {
    if (w.find('=') != std::string::npos && w[0] != '/' && w[0] != '.') continue;
    if (w.size() >= 2 && (w.front() == '\'' || w.front() == '"')) w = w.substr(1, w.size() - 2);
    return w;
  }
  return "";
}

bool executable(const fs::path& p) { return ::access(p.c_str(), X_OK) == 0 && fs::is_regular_file(p); }

bool onPath(const std::string& prog) {
  if (prog.find('/') != std::string::npos) return executable(prog);
  const char* path = std::getenv("PATH");
  std::istringstream is(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(is, dir, ':'))
    if (!dir.empty() && executable(fs::path(dir) / prog)) return true;
  return false;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream os;
  os << f.rdbuf();
  return os.str();
}

}  // namespace

SolveResult solveExternal(const Domain& domain, const Problem& problem, const SearchConfig& config) {
  const auto start = Clock::now();
  if (config.external_command.empty())
    throw Error("planner 'external' needs a command template (e.g. \"ff -o {domain} -f {problem}\")");
  const std::string prog = programOf(config.external_command);
  if (prog.empty() || !onPath(prog))
    throw Error("external planner '" + prog + "' is not installed or not executable (command: " +
                config.external_command + "); install it or put it on PATH");
  fs::path base = config.external_work_dir.empty() ? fs::temp_directory_path() : fs::path(config.external_work_dir);
  fs::create_directories(base);
  std::string tmpl = (base / "octoclear-planner-XXXXXX").string();
  std::vector<char> buf(tmpl.begin(), tmpl.end());
  buf.push_back('\0');
  if (!::mkdtemp(buf.data())) throw Error("cannot create a work directory under " + base.string());
  const fs::path dir(buf.data());
  const fs::path dom = dir / "domain.pddl", prob = dir / "problem.pddl", plan = dir / "plan.txt";
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  writeFileAtomic(dom, writeDomain(domain));
  writeFileAtomic(prob, writeProblem(problem));
  std::string cmd = replaceAll(config.external_command, "{domain}", quote(dom.string()));
  cmd = replaceAll(cmd, "{problem}", quote(prob.string()));
  cmd = replaceAll(cmd, "{plan}", quote(plan.string()));

  SolveResult r;
  const pid_t pid = ::fork();
  if (pid < 0) throw Error("cannot start the external planner: fork failed");
  if (pid == 0) {
    ::setpgid(0, 0);
    if (::chdir(dir.c_str()) != 0) _exit(127);
    const std::string full = "exec >" + quote(out.string()) + " 2>" + quote(err.string()) + " </dev/null; " + cmd;
    ::execl("/bin/sh", "sh", "-c", full.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  ::setpgid(pid, pid);
  const auto deadline = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(config.timeout_s));
  int status = 0;
  bool timed_out = false;
  while (true) {
    const pid_t w = ::waitpid(pid, &status, WNOHANG);
    if (w == pid) break;
    if (w < 0) break;
    if (Clock::now() > deadline) {
      ::kill(-pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  r.stats.total_time_s = r.stats.search_time_s = std::chrono::duration<double>(Clock::now() - start).count();
  auto cleanup = [&] {
    std::error_code ec;
    fs::remove_all(dir, ec);
  };
  if (timed_out) {
    r.status = SolveStatus::Timeout;
    r.message = "external planner timed out after " + std::to_string(config.timeout_s) + " s: " + config.external_command;
    cleanup();
    return r;
  }
  const std::string stdout_text = slurp(out);
  std::string plan_text;
  std::string source;
  Plan p;
  try {
    if (fs::exists(plan)) {
      source = "the plan file";
      p = parsePlan(slurp(plan), plan.string());
    } else if (fs::exists(dir / "sas_plan")) {
      source = "Fast Downward's sas_plan";
      p = parsePlan(slurp(dir / "sas_plan"), (dir / "sas_plan").string());
    } else if (stdout_text.find("step") != std::string::npos && !(p = parseFfOutput(stdout_text)).empty()) {
      source = "FF's output";
    } else {
      // IPC plan lines on stdout: keep the lines that look like steps.
      std::istringstream is(stdout_text);
      std::string line, steps;
      while (std::getline(is, line)) {
        auto i = line.find_first_not_of(" \t");
        if (i != std::string::npos && line[i] == '(') steps += line + "\n";
      }
      source = "standard output";
      p = parsePlan(steps, "standard output");
    }
  } catch (const Error& e) {
    r.status = SolveStatus::Error;
    r.message = std::string("cannot read the external planner's plan: ") + e.what();
    cleanup();
    return r;
  }
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  const bool solved_trivially = p.empty() && (stdout_text.find("goal can be simplified to TRUE") != std::string::npos);
  if (p.empty() && !solved_trivially) {
    const std::string lower_out = stdout_text;
    r.status = SolveStatus::Error;
    if (lower_out.find("unsolvable") != std::string::npos || lower_out.find("goal can be simplified to FALSE") != std::string::npos ||
        lower_out.find("problem proven unsolvable") != std::string::npos || lower_out.find("Search stopped without finding a solution") != std::string::npos) {
      r.status = SolveStatus::Unsolvable;
      r.message = "the external planner reports the problem unsolvable";
    } else {
      r.message = "the external planner (exit code " + std::to_string(code) + ") produced no plan; stderr: " + slurp(err).substr(0, 500);
    }
    cleanup();
    return r;
  }
  ValidationResult v = validatePlan(domain, problem, p);
  cleanup();
  if (!v.valid) {
    r.status = SolveStatus::Error;
    r.message = "the external planner's plan (from " + source + ") is invalid: " + v.reason;
    return r;
  }
  r.status = SolveStatus::Solved;
  r.plan = p;
  r.message = "plan read from " + source;
  return r;
}

}  // namespace octoclear::pddl
