#pragma once
/// Small helpers shared by the `run` and `bench` subcommands (apps only): checksums, the
/// terminal (CSV fields: core/csv.h; the output directory: core/output_directory.h).
#include <CLI/CLI.hpp>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/csv.h"
#include "core/output_directory.h"
#include "octoclear/tamp/plan.h"

namespace octoclear::apps {

/// A CLI11 check for seeds and other unsigned options: digits only, at most `max`. (CLI11 alone
/// would wrap "-1" into 2^64 - 1 for an unsigned option.)
CLI::Validator unsignedInteger(std::uint64_t max = UINT64_MAX);

/// A CLI11 check for an output option (--out): an empty value is refused ("--out: WHAT is
/// required, got ''"), as it would quietly mean "no output" or "here".
CLI::Validator nonEmptyOutput(const std::string& what = "an output directory");

/// This machine's host name ("unknown" when it cannot be read).
std::string hostName();

/// The version string written into outputs ("0.1.0").
std::string versionString();

/// True when stderr is a terminal (progress bars only then).
bool stderrIsTerminal();

/// CRC-32 (IEEE 802.3, as zlib's crc32) of `bytes`.
std::uint32_t crc32(const std::string& bytes);

/// `value` printed with `digits` decimals ("%.*f"), "" for NaN.
std::string fixed(double value, int digits);

/// Milliseconds as a readable duration: "850 ms", "12.3 s", "4 min 05 s".
std::string readableDuration(double ms);

/// Parses `--goal-region` "xmin,ymin,xmax,ymax" (metres, W). Throws octoclear::Error naming the flag.
tamp::GoalRegion parseGoalRegion(const std::string& s);

}  // namespace octoclear::apps
