// `octoclear pddl solve | validate | bench`: the embedded task planner on PDDL files.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

#include "command.h"
#include "octoclear/pddl/pddl.h"
#include "octoclear/world_model/atomic_file.h"
#include "octoclear/world_model/error.h"
#include "octoclear/world_model/file_guard.h"
#include "run_common.h"

namespace octoclear::apps {
namespace {

namespace fs = std::filesystem;
namespace pddl = octoclear::pddl;

struct SolveOptions {
  std::string domain, problem, planner = "ff", plan_file, external, heuristic = "hmax";
  double timeout_s = 60.0;
  std::size_t memory_mb = 2048;
  std::size_t plateau = pddl::SearchConfig{}.ehc_plateau_limit;
  bool overwrite = false;
};

struct BenchOptions {
  std::string ipc_dir, out, planner = "ff", only;
  double timeout_s = 10.0;
  bool overwrite = false;
};

/// Largest --memory, MiB (1 TiB).
constexpr std::size_t kMaxMemoryMb = 1048576;

// Solved -> 0; no plan, timeout, out of memory, external planner failure -> 1.
int exitFor(pddl::SolveStatus s) { return s == pddl::SolveStatus::Solved ? kExitOk : kExitNoResult; }

void printStats(const pddl::SolveResult& r) {
  const auto& s = r.stats;
  std::cerr << "status: " << pddl::toString(r.status) << "\n";
  if (!r.message.empty()) std::cerr << "message: " << r.message << "\n";
  std::cerr << "plan length: " << r.plan.size() << "\n"
            << "grounded: " << s.grounded_facts << " facts, " << s.grounded_actions << " actions\n"
            << "initial h_ff: " << s.initial_h << "\n"
            << "expanded: " << s.expanded << ", evaluated: " << s.evaluated << ", generated: " << s.generated << "\n"
            << "hill-climbing failed (fell back to best-first search): " << (s.ehc_failed ? "yes" : "no") << "\n"
            << std::fixed << std::setprecision(3) << "time: grounding " << s.grounding_time_s << " s, search "
            << s.search_time_s << " s, total " << s.total_time_s << " s\n";
}

int runSolve(const SolveOptions& o) {
  if (o.memory_mb < 1 || o.memory_mb > kMaxMemoryMb)
    throw Error("--memory: must be in [1, " + std::to_string(kMaxMemoryMb) + "] MiB, got " + std::to_string(o.memory_mb));
  pddl::Domain d = pddl::loadDomain(o.domain);
  pddl::Problem p = pddl::loadProblem(o.problem, d);
  if (!o.plan_file.empty()) {
    refuseOverwritingInputs({o.plan_file}, {o.domain, o.problem}, "--plan");
    std::error_code ec;
    if (fs::exists(o.plan_file, ec) && !o.overwrite)
      throw Error("plan file " + o.plan_file + " exists; pass --overwrite to replace it");
  }
  pddl::SearchConfig c;
  c.planner = o.planner;
  c.timeout_s = o.timeout_s;
  c.memory_limit_mb = o.memory_mb;
  c.external_command = o.external;
  c.astar_heuristic = o.heuristic;
  c.ehc_plateau_limit = o.plateau;
  if (o.planner == "external" && o.external.empty())
    throw Error("--planner external needs --external \"COMMAND {domain} {problem}\"");
  pddl::SolveResult r = pddl::solve(d, p, c);
  if (r.status == pddl::SolveStatus::Solved) {
    const pddl::ValidationResult v = pddl::validatePlan(d, p, r.plan);
    if (!v.valid) {
      printStats(r);
      std::cerr << "internal error: the plan found does not validate: " << v.reason << "\n";
      return kExitInternalError;
    }
    const std::string text = pddl::formatPlan(r.plan);
    std::cout << text;
    if (!o.plan_file.empty()) writeFileAtomic(o.plan_file, text);
  }
  printStats(r);
  return exitFor(r.status);
}

int runValidate(const std::string& domain, const std::string& problem, const std::string& plan) {
  pddl::Domain d = pddl::loadDomain(domain);
  pddl::Problem p = pddl::loadProblem(problem, d);
  pddl::Plan pl = pddl::parsePlan(readFile(plan), plan);
  pddl::ValidationResult v = pddl::validatePlan(d, p, pl);
  if (v.valid) {
    std::cout << "plan valid: " << pl.size() << " steps, goal reached\n";
    return kExitOk;
  }
  std::cout << "plan invalid: " << v.reason << "\n";
  return kExitNoResult;
}

struct RefRow {
  std::string status;
  int length = -1;
  double time_s = 0;
};

std::vector<std::string> splitTabs(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == '\t') { out.push_back(cur); cur.clear(); } else if (c != '\r') cur += c;
  }
  out.push_back(cur);
  return out;
}

/// reference.tsv of --ipc (FF's results): (domain dir, problem file) -> its row and its domain file.
struct Reference {
  std::map<std::pair<std::string, std::string>, RefRow> ref;
  std::map<std::pair<std::string, std::string>, std::string> domain_file;
};

Reference readReference(const fs::path& root) {
  Reference out;
  if (fs::exists(root / "reference.tsv")) {
    const fs::path ref_path = root / "reference.tsv";
    std::ifstream f(ref_path);
    std::string line;
    std::getline(f, line);
    int line_no = 1;
    while (std::getline(f, line)) {
      ++line_no;
      auto c = splitTabs(line);
      if (c.size() < 6) continue;
      RefRow r;
      r.status = c[3];
      const std::string where = ref_path.string() + ":" + std::to_string(line_no) + ": ";
      std::size_t used = 0;
      try {
        if (!c[4].empty()) r.length = std::stoi(c[4], &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (!c[4].empty() && (used != c[4].size() || r.length < 0))
        throw Error(where + "column 5 (length): expected a plan length >= 0 or nothing, got '" + c[4] + "'");
      used = 0;
      try {
        if (!c[5].empty()) r.time_s = std::stod(c[5], &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (!c[5].empty() && (used != c[5].size() || !(r.time_s >= 0) || !std::isfinite(r.time_s)))
        throw Error(where + "column 6 (time_s): expected seconds >= 0 or nothing, got '" + c[5] + "'");
      out.ref[{c[0], c[1]}] = r;
      out.domain_file[{c[0], c[1]}] = c[2];
    }
  }
  return out;
}

/// One problem solved by the embedded planner, timed, its plan validated.
struct SolvedProblem {
  std::string status;
  std::size_t len = 0;
  double t = 0;
  std::string valid = "-";
};

SolvedProblem solveProblem(const fs::path& df, const fs::path& pf, const BenchOptions& o) {
  SolvedProblem out;
  try {
    const auto t0 = std::chrono::steady_clock::now();
    pddl::Domain d = pddl::loadDomain(df);
    pddl::Problem p = pddl::loadProblem(pf, d);
    pddl::SearchConfig c;
    c.planner = o.planner;
    c.timeout_s = o.timeout_s;
    pddl::SolveResult r = pddl::solve(d, p, c);
    out.t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    out.status = pddl::toString(r.status);
    if (r.status == pddl::SolveStatus::Solved) {
      out.len = r.plan.size();
      out.valid = pddl::validatePlan(d, p, r.plan).valid ? "yes" : "NO";
    }
  } catch (const Error& e) {
    out.status = "error";
    std::cerr << pf.string() << ": " << e.what() << "\n";
  }
  return out;
}

int runBench(const BenchOptions& o) {
  const fs::path root(o.ipc_dir);
  if (!fs::is_directory(root)) throw Error("--ipc " + o.ipc_dir + " is not a directory");
  if (!o.out.empty()) {
    // Every file under --ipc is an input (reference.tsv, domains, problems).
    std::vector<fs::path> inputs;
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(root, ec); !ec && it != fs::recursive_directory_iterator();
         it.increment(ec))
      if (it->is_regular_file(ec)) inputs.push_back(it->path());
    refuseOverwritingInputs({o.out, o.out + ".md"}, inputs, "--out");
    if (fs::exists(o.out, ec) && !o.overwrite) throw Error("output " + o.out + " exists; pass --overwrite to replace it");
  }
  // (domain dir, problem file) -> reference
  Reference reference = readReference(root);
  auto& ref = reference.ref;
  auto& domain_file = reference.domain_file;
  std::vector<fs::path> dirs;
  for (const auto& e : fs::directory_iterator(root))
    if (e.is_directory()) dirs.push_back(e.path());
  std::sort(dirs.begin(), dirs.end());
  std::ostringstream tsv;
  tsv << "domain\tproblem\tstatus\tlength\ttime_s\tvalid\tff_status\tff_length\tff_time_s\n";
  struct Tot { int n = 0, solved = 0, ff_solved = 0, both = 0; long len = 0, ff_len = 0; double t = 0, ff_t = 0, t_on_ff = 0; int missed = 0; };
  std::map<std::string, Tot> tot;
  Tot all;
  for (const auto& dir : dirs) {
    const std::string dname = dir.filename().string();
    if (!o.only.empty() && dname != o.only) continue;
    std::vector<fs::path> probs;
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string n = e.path().filename().string();
      if (e.path().extension() == ".pddl" && n.find("domain") == std::string::npos) probs.push_back(e.path());
    }
    std::sort(probs.begin(), probs.end());
    for (const auto& pf : probs) {
      const std::string pname = pf.filename().string();
      auto key = std::make_pair(dname, pname);
      fs::path df = dir / (domain_file.count(key) ? domain_file[key] : "domain.pddl");
      const SolvedProblem solved = solveProblem(df, pf, o);
      const std::string& status = solved.status;
      const std::size_t len = solved.len;
      const double t = solved.t;
      const std::string& valid = solved.valid;
      RefRow rr = ref.count(key) ? ref[key] : RefRow{"-", -1, 0};
      tsv << dname << "\t" << pname << "\t" << status << "\t" << (status == "solved" ? std::to_string(len) : "")
          << "\t" << std::fixed << std::setprecision(3) << t << "\t" << valid << "\t" << rr.status << "\t"
          << (rr.length >= 0 ? std::to_string(rr.length) : "") << "\t" << rr.time_s << "\n";
      std::cerr << dname << "/" << pname << ": " << status << " " << len << " " << std::fixed << std::setprecision(3) << t
                << " s (FF: " << rr.status << " " << rr.length << " " << rr.time_s << " s)\n";
      for (Tot* x : {&tot[dname], &all}) {
        ++x->n;
        const bool ok = status == "solved" && valid == "yes";
        const bool ffok = rr.status == "plan";
        x->solved += ok;
        x->ff_solved += ffok;
        x->t += t;
        if (ffok) { x->ff_t += rr.time_s; x->t_on_ff += t; }
        if (ffok && !ok) ++x->missed;
        if (ok && ffok) { ++x->both; x->len += static_cast<long>(len); x->ff_len += rr.length; }
      }
    }
  }
  std::ostringstream md;
  md << "| domain | problems | solved | FF solved | missed (FF solved, we did not) | length (both solved) | FF length | "
        "time s (all) | time s (FF-solved problems) | FF time s |\n"
     << "|---|---|---|---|---|---|---|---|---|---|\n";
  auto row = [&](const std::string& n, const Tot& x) {
    md << "| " << n << " | " << x.n << " | " << x.solved << " | " << x.ff_solved << " | " << x.missed << " | " << x.len
       << " | " << x.ff_len << " | " << std::fixed << std::setprecision(2) << x.t << " | " << x.t_on_ff << " | " << x.ff_t
       << " |\n";
  };
  for (const auto& [n, x] : tot) row(n, x);
  row("**total**", all);
  std::cout << md.str();
  if (!o.out.empty()) {
    writeFileAtomic(o.out, tsv.str());
    writeFileAtomic(o.out + ".md", md.str());
  }
  return all.missed == 0 ? kExitOk : kExitNoResult;
}

}  // namespace

void registerPddlCommands(CLI::App& app, Runner& run) {
  auto* pddl_cmd = app.add_subcommand("pddl", "The embedded PDDL task planner: solve, validate, bench");
  pddl_cmd->require_subcommand(1);

  auto so = std::make_shared<SolveOptions>();
  auto* solve = pddl_cmd->add_subcommand("solve", "Solve a PDDL problem; the plan (IPC format) goes to stdout, statistics to stderr");
  solve->add_option("domain", so->domain, "Domain file (PDDL)")->required()->check(CLI::ExistingFile);
  solve->add_option("problem", so->problem, "Problem file (PDDL)")->required()->check(CLI::ExistingFile);
  solve->add_option("--planner", so->planner,
                    "ff (hill-climbing with helpful actions, then best-first search), gbfs, astar, or external (default: ff)")
      ->check(CLI::IsMember({"ff", "gbfs", "astar", "external"}));
  solve->add_option("--timeout", so->timeout_s, "Time budget for grounding and search, seconds (default: 60)")
      ->check(CLI::PositiveNumber);
  solve->add_option("--memory", so->memory_mb,
                    "Memory budget for grounding and the search's states, MiB, 1 to " + std::to_string(kMaxMemoryMb) +
                        " (default: 2048)")
      ->check(unsignedInteger(kMaxMemoryMb));
  solve->add_option("--heuristic", so->heuristic, "Heuristic of --planner astar: hmax or blind (default: hmax)")
      ->check(CLI::IsMember({"hmax", "blind"}));
  solve->add_option("--ehc-plateau-limit", so->plateau,
                    "ff: states one hill-climbing step may expand before best-first search takes over; 0 = no limit (default: " +
                        std::to_string(pddl::SearchConfig{}.ehc_plateau_limit) + ")");
  solve->add_option("--plan", so->plan_file, "Also write the plan to this file (default: none)");
  solve->add_option("--external", so->external,
                    "Command template for --planner external, with {domain} {problem} {plan}, e.g. "
                    "\"ff -o {domain} -f {problem}\" (default: none)");
  solve->add_flag("--overwrite", so->overwrite, "Replace an existing --plan file (default: off)");
  solve->callback([so, &run] { run = [so] { return runSolve(*so); }; });

  auto vo = std::make_shared<std::array<std::string, 3>>();
  auto* validate = pddl_cmd->add_subcommand("validate", "Check a plan against a domain and problem; says which step fails and why");
  validate->add_option("domain", (*vo)[0], "Domain file (PDDL)")->required()->check(CLI::ExistingFile);
  validate->add_option("problem", (*vo)[1], "Problem file (PDDL)")->required()->check(CLI::ExistingFile);
  validate->add_option("plan", (*vo)[2], "Plan file (IPC format)")->required()->check(CLI::ExistingFile);
  validate->callback([vo, &run] { run = [vo] { return runValidate((*vo)[0], (*vo)[1], (*vo)[2]); }; });

  auto bo = std::make_shared<BenchOptions>();
  auto* bench = pddl_cmd->add_subcommand("bench", "Run every problem of an IPC folder under a budget; table beside FF's reference.tsv");
  bench->add_option("--ipc", bo->ipc_dir, "Folder with one sub-folder per domain and reference.tsv")->required();
  bench->add_option("--timeout", bo->timeout_s, "Budget per problem, seconds (default: 10)")->check(CLI::PositiveNumber);
  bench->add_option("--planner", bo->planner, "Planner (default: ff)")->check(CLI::IsMember({"ff", "gbfs", "astar"}));
  bench->add_option("--domain", bo->only, "Only this domain folder (default: all)");
  bench->add_option("--out", bo->out, "Write the per-problem rows (TSV) here and the summary to OUT.md (default: none)")
      ->check(nonEmptyOutput("an output file name"));
  bench->add_flag("--overwrite", bo->overwrite, "Replace an existing --out file (default: off)");
  bench->callback([bo, &run] { run = [bo] { return runBench(*bo); }; });
}

}  // namespace octoclear::apps
