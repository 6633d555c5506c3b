#pragma once
/// Small helpers shared by the `run` and `bench` subcommands (apps only): output directories,
/// CSV fields, checksums, the terminal.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "octoclear/tamp/plan.h"

namespace octoclear::apps {

/// How an existing output directory is treated.
enum class ExistingOutput { Refuse, Overwrite, Resume };

/// Makes sure `dir` can take the outputs: creates it when missing; when it exists and is not
/// empty, throws octoclear::Error unless `mode` is Overwrite (then the files named in
/// `owned_outputs` that exist are removed first, so no stale result mixes with new ones; other
/// files are left alone) or Resume (nothing removed). `inputs` are files the run reads: they are
/// never removed, and an output name that is one of them is refused. `flag_hint` names the
/// flags that allow reuse (for the message).
void prepareOutputDir(const std::filesystem::path& dir, ExistingOutput mode,
                      const std::vector<std::string>& owned_outputs,
                      const std::vector<std::filesystem::path>& inputs,
                      const std::string& flag_hint);

/// A CLI11 check for seeds and other unsigned options: digits only, at most `max`. (CLI11 alone
/// would wrap "-1" into 2^64 - 1 for an unsigned option.)
CLI::Validator unsignedInteger(std::uint64_t max = UINT64_MAX);

/// This machine's host name ("unknown" when it cannot be read).
std::string hostName();

/// The version string written into outputs ("0.1.0").
std::string versionString();

/// True when stderr is a terminal (progress bars only then).
bool stderrIsTerminal();

/// One CSV field, quoted when it holds a comma, a quote or a line break (RFC 4180).
std::string csvField(const std::string& s);

/// Splits one CSV line (no trailing newline) into fields (RFC 4180 quoting). Returns false
/// when the quoting is unbalanced.
bool splitCsvLine(const std::string& line, std::vector<std::string>& fields);

/// CRC-32 (IEEE 802.3, as zlib's crc32) of `bytes`.
std::uint32_t crc32(const std::string& bytes);

/// `value` printed with `digits` decimals ("%.*f"), "" for NaN.
std::string fixed(double value, int digits);

/// Milliseconds as a readable duration: "850 ms", "12.3 s", "4 min 05 s".
std::string readableDuration(double ms);

/// Parses `--goal-region` "xmin,ymin,xmax,ymax" (metres, W). Throws octoclear::Error naming the flag.
tamp::GoalRegion parseGoalRegion(const std::string& s);

}  // namespace octoclear::apps
