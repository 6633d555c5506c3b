// libFuzzer target: the PDDL domain and problem reader, then grounding and search under a small budget (0.5 s, 64 MiB). The input is a domain, a NUL byte, a problem. Bad input must end in octoclear::Error (a clear message), never
// a crash, a leak, a hang or a memory blow-up; anything else the sanitizers report.
#include "octoclear/pddl/pddl.h"
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <unistd.h>

#include "octoclear/world_model/atomic_file.h"
#include "octoclear/world_model/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string all(reinterpret_cast<const char*>(data), size);
  const auto nul = all.find('\0');
  const std::string domain = all.substr(0, nul);
  const std::string problem = nul == std::string::npos ? std::string() : all.substr(nul + 1);
  namespace pddl = octoclear::pddl;
  try {
    const pddl::Domain d = pddl::parseDomain(domain, "domain.pddl");
    const pddl::Problem p = pddl::parseProblem(problem, "problem.pddl", d);
    pddl::SearchConfig c;
    c.timeout_s = 0.5;
    c.memory_limit_mb = 64;
    const pddl::SolveResult r = pddl::solve(d, p, c);
    if (r.status == pddl::SolveStatus::Solved && !pddl::validatePlan(d, p, r.plan).valid) __builtin_trap();
  } catch (const octoclear::Error&) {
  }
  return 0;
}
