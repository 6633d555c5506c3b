#pragma once
/// Running the octoclear executable from a test and reading what it wrote (the `run` and
/// `bench` command-line tests and the regression tests share it).
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/csv.h"
#include "octoclear_test_paths.h"

namespace octoclear::test {

struct CommandResult {
  int exit_code = -1;
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};

inline std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs `octoclear ARGS...` with stdout and stderr captured in files under `scratch`.
inline CommandResult runOctoclear(const std::vector<std::string>& args,
                                  const std::filesystem::path& scratch) {
  std::string cmd = shellQuote(octoclearBinary().string());
  for (const auto& a : args) cmd += " " + shellQuote(a);
  const auto out = scratch / "stdout.txt", err = scratch / "stderr.txt";
  cmd += " >" + shellQuote(out.string()) + " 2>" + shellQuote(err.string()) + " </dev/null";
  const int status = std::system(cmd.c_str());
  CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

/// `octoclear ARGS` with the dynamic loader tracing every library it loads to stderr
/// (LD_DEBUG=files: a "file=NAME" line per library, dlopen included).
inline CommandResult runOctoclearTraced(const std::vector<std::string>& args, const std::filesystem::path& scratch) {
  ::setenv("LD_DEBUG", "files", 1);
  CommandResult r = runOctoclear(args, scratch);
  ::unsetenv("LD_DEBUG");
  return r;
}

/// Lines of a text file.
inline std::vector<std::string> readLines(const std::filesystem::path& p) {
  std::vector<std::string> lines;
  std::ifstream in(p);
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

}  // namespace octoclear::test

namespace octoclear::test {

/// Splits one CSV line (RFC 4180 quoting), with the apps' own reader (core/csv.h, unit-tested).
inline std::vector<std::string> csvSplit(const std::string& line) {
  std::vector<std::string> f;
  apps::splitCsvLine(line, f);
  return f;
}

/// runs.csv without its measured columns (names starting with "t_", and "host"): what must
/// not depend on --jobs, on the machine's load or on an interruption.
inline std::vector<std::string> deterministicCsv(const std::filesystem::path& p) {
  const auto lines = readLines(p);
  std::vector<std::string> out;
  if (lines.empty()) return out;
  const auto header = csvSplit(lines[0]);
  std::vector<bool> keep;
  for (const auto& h : header) keep.push_back(h.rfind("t_", 0) != 0 && h != "host");
  for (const auto& line : lines) {
    const auto f = csvSplit(line);
    std::string row;
    for (std::size_t i = 0; i < f.size(); ++i)
      if (i >= keep.size() || keep[i]) row += f[i] + "|";
    out.push_back(row);
  }
  return out;
}

}  // namespace octoclear::test
