#pragma once
/// CSV fields as runs.csv and the eval tables write them (RFC 4180 quoting), and the reader the
/// bench and its tests use for them.
#include <string>
#include <vector>

namespace octoclear::apps {

/// One CSV field, quoted when it holds a comma, a quote or a line break (RFC 4180).
std::string csvField(const std::string& s);

/// Splits one CSV line (no trailing newline) into fields (RFC 4180 quoting). Returns false
/// when the quoting is unbalanced.
bool splitCsvLine(const std::string& line, std::vector<std::string>& fields);

}  // namespace octoclear::apps
