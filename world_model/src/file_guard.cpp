#include "octoclear/world_model/file_guard.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "octoclear/world_model/error.h"

namespace octoclear {
namespace fs = std::filesystem;

bool samePath(const fs::path& a, const fs::path& b) {
  if (a.empty() || b.empty()) return false;
  std::error_code ec1, ec2;
  if (fs::exists(a, ec1) && fs::exists(b, ec2)) {
    std::error_code ec;
    if (fs::equivalent(a, b, ec) && !ec) return true;
  }
  std::error_code ec3, ec4;
  const fs::path ca = fs::weakly_canonical(fs::absolute(a, ec3), ec3);
  const fs::path cb = fs::weakly_canonical(fs::absolute(b, ec4), ec4);
  return !ec3 && !ec4 && ca == cb;
}

void refuseOverwritingInputs(const std::vector<fs::path>& outputs, const std::vector<fs::path>& inputs,
                             const std::string& what) {
  for (const auto& out : outputs)
    for (const auto& in : inputs)
      if (samePath(out, in))
        throw Error(what + ": writing '" + out.string() + "' would replace the input '" + in.string() +
                    "'; inputs are never overwritten (not even with --overwrite); choose another output");
}

void refuseInputDirectory(const fs::path& dir, const std::vector<fs::path>& inputs, const std::string& what) {
  for (const auto& in : inputs) {
    if (in.empty()) continue;
    const fs::path parent = in.has_parent_path() ? in.parent_path() : fs::path(".");
    if (samePath(dir, parent))
      throw Error(what + ": '" + dir.string() + "' is the directory of the input '" + in.string() +
                  "'; its files are never replaced (not even with --overwrite); choose another directory");
  }
}

void requireRegularFile(const fs::path& path, const std::string& what) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw Error(what + " '" + path.string() + "': file not found");
  if (fs::is_directory(st)) throw Error(what + " '" + path.string() + "': is a directory, expected a file");
  if (!fs::is_regular_file(st))
    throw Error(what + " '" + path.string() + "': not a regular file (a FIFO, socket or device); expected a file");
}

void checkJsonText(const std::string& text, const std::string& source) {
  int depth = 0;
  int line = 1;
  std::string last_string, key;
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n; ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
    } else if (c == '"') {
      std::string s;
      ++i;
      while (i < n && text[i] != '"') {
        if (text[i] == '\\' && i + 1 < n) ++i;
        if (text[i] == '\n') ++line;
        if (s.size() < 64) s.push_back(text[i]);
        ++i;
      }
      last_string = s;
    } else if (c == ':') {
      key = last_string;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth)
        throw Error(source + ":" + std::to_string(line) + ": arrays and objects nested more than " +
                    std::to_string(kMaxJsonDepth) + " deep" + (key.empty() ? std::string() : " (in field '" + key + "')") +
                    "; this is not a file octoclear writes");
    } else if (c == ']' || c == '}') {
      if (depth > 0) --depth;
    } else if (c == '-' || (c >= '0' && c <= '9')) {
      std::size_t j = i;
      while (j < n && (std::isdigit(static_cast<unsigned char>(text[j])) || text[j] == '-' || text[j] == '+' ||
                       text[j] == '.' || text[j] == 'e' || text[j] == 'E'))
        ++j;
      const std::string number = text.substr(i, j - i);
      errno = 0;
      const double v = std::strtod(number.c_str(), nullptr);
      if (std::isinf(v) || (errno == ERANGE && std::abs(v) > 1.0)) {
        const std::string shown = number.size() > 40 ? number.substr(0, 40) + "..." : number;
        throw Error(source + ":" + std::to_string(line) + ": " +
                    (key.empty() ? std::string("a number") : "field '" + key + "'") + ": the number " + shown +
                    " is beyond the range of a double (about 1.8e308)");
      }
      i = j - 1;
    }
  }
}

}  // namespace octoclear
