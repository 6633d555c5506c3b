#include "run_common.h"

#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "octoclear/world_model/error.h"

namespace octoclear::apps {

CLI::Validator unsignedInteger(std::uint64_t max) {
  return CLI::Validator(
      [max](std::string& s) {
        const std::string range = "0 to " + std::to_string(max);
        if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos || s.size() > 20 ||
            (s.size() == 20 && s > "18446744073709551615") || std::stoull(s) > max)
          return "expected an unsigned integer (" + range + "), got '" + s + "'";
        return std::string();
      },
      "UINT");
}

CLI::Validator nonEmptyOutput(const std::string& what) {
  return CLI::Validator([what](std::string& s) { return s.empty() ? what + " is required, got ''" : std::string(); },
                        "");
}

std::string hostName() {
  std::array<char, 256> buf{};
  if (::gethostname(buf.data(), buf.size() - 1) != 0) return "unknown";
  return std::string(buf.data());
}

std::string versionString() { return OCTOCLEAR_VERSION; }

bool stderrIsTerminal() { return ::isatty(STDERR_FILENO) == 1; }

std::uint32_t crc32(const std::string& bytes) {
  static const auto table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? (0xEDB88320u ^ (c >> 1)) : (c >> 1);
      t[i] = c;
    }
    return t;
  }();
  std::uint32_t crc = 0xFFFFFFFFu;
  for (unsigned char ch : bytes) crc = table[(crc ^ ch) & 0xFFu] ^ (crc >> 8);
  return crc ^ 0xFFFFFFFFu;
}

std::string fixed(double value, int digits) {
  if (std::isnan(value)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, value);
  return buf;
}

std::string readableDuration(double ms) {
  if (ms < 1000.0) return fixed(ms, 0) + " ms";
  const double s = ms / 1000.0;
  if (s < 60.0) return fixed(s, 1) + " s";
  const long total = static_cast<long>(std::lround(s));
  char buf[64];
  if (total < 3600) {
    std::snprintf(buf, sizeof buf, "%ld min %02ld s", total / 60, total % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%ld h %02ld min", total / 3600, (total % 3600) / 60);
  }
  return buf;
}

tamp::GoalRegion parseGoalRegion(const std::string& s) {
  std::stringstream ss(s);
  double v[4];
  char comma;
  for (int i = 0; i < 4; ++i) {
    if (!(ss >> v[i])) throw Error("--goal-region: expected xmin,ymin,xmax,ymax in metres, got '" + s + "'");
    if (i < 3 && !(ss >> comma && comma == ','))
      throw Error("--goal-region: expected xmin,ymin,xmax,ymax in metres, got '" + s + "'");
  }
  tamp::GoalRegion g;
  g.min_W = Vec2(v[0], v[1]);
  g.max_W = Vec2(v[2], v[3]);
  return g;
}

}  // namespace octoclear::apps
