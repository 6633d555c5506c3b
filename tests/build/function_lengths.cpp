// Lists the functions in C++ sources that are longer than a line limit (docs/architecture.md:
// no function outside tests over 120 lines; the loop's and perception's top-level functions
// under 80).
//   function_lengths LIMIT ROOT DIR... [--file-limit PATH:LIMIT ...]
// PATH (relative to ROOT) gets its own, smaller limit for every function in it.
// Every .cpp/.h below ROOT/DIR is scanned (comments, strings and preprocessor lines are
// blanked first); a function is a brace block whose head holds a parameter list and that is
// not a class, struct, union, enum or namespace. Lambdas and local classes count as part of
// their enclosing function. The length is from the head's first line to the closing brace.
// Prints one line per function over its limit and exits 1 if there is one, 0 if none.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

// Comments, string and character literals and preprocessor lines become blanks; newlines stay.
std::string blank(const std::string& in) {
  std::string out = in;
  std::size_t i = 0;
  const std::size_t n = in.size();
  bool line_start = true;
  auto wipe = [&](std::size_t from, std::size_t to) {
    for (std::size_t k = from; k < to && k < n; ++k)
      if (out[k] != '\n') out[k] = ' ';
  };
  while (i < n) {
    const char c = in[i];
    if (line_start && c == '#') {  // preprocessor line with continuations
      std::size_t j = i;
      while (j < n && !(in[j] == '\n' && (j == 0 || in[j - 1] != '\\'))) ++j;
      wipe(i, j);
      i = j;
      continue;
    }
    if (c == '\n') { line_start = true; ++i; continue; }
    if (!std::isspace(static_cast<unsigned char>(c))) line_start = false;
    if (c == '/' && i + 1 < n && in[i + 1] == '/') {
      std::size_t j = in.find('\n', i);
      if (j == std::string::npos) j = n;
      wipe(i, j); i = j; continue;
    }
    if (c == '/' && i + 1 < n && in[i + 1] == '*') {
      std::size_t j = in.find("*/", i + 2);
      j = (j == std::string::npos) ? n : j + 2;
      wipe(i, j); i = j; continue;
    }
    if (c == 'R' && i + 1 < n && in[i + 1] == '"' &&
        (i == 0 || !(std::isalnum(static_cast<unsigned char>(in[i - 1])) || in[i - 1] == '_'))) {
      const std::size_t open = in.find('(', i + 2);
      if (open != std::string::npos) {
        const std::string close = ")" + in.substr(i + 2, open - i - 2) + "\"";
        std::size_t j = in.find(close, open);
        j = (j == std::string::npos) ? n : j + close.size();
        wipe(i, j); i = j; continue;
      }
    }
    if (c == '"' || (c == '\'' && !(i > 0 && std::isxdigit(static_cast<unsigned char>(in[i - 1]))))) {
      std::size_t j = i + 1;
      while (j < n && in[j] != c && in[j] != '\n') j += (in[j] == '\\') ? 2 : 1;
      wipe(i, j + 1); i = j + 1; continue;
    }
    ++i;
  }
  return out;
}

bool isWordChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// The head with any leading `template <...>` parameter lists removed.
std::string dropTemplates(std::string h) {
  for (;;) {
    std::size_t p = h.find_first_not_of(" \t\n");
    if (p == std::string::npos || h.compare(p, 8, "template") != 0) return h;
    std::size_t q = h.find('<', p);
    if (q == std::string::npos) return h;
    int depth = 0;
    std::size_t k = q;
    for (; k < h.size(); ++k) {
      if (h[k] == '<') ++depth;
      if (h[k] == '>' && --depth == 0) break;
    }
    h = h.substr(std::min(k + 1, h.size()));
  }
}

bool hasWordBefore(const std::string& h, const std::string& word, std::size_t limit) {
  std::size_t p = 0;
  while ((p = h.find(word, p)) != std::string::npos && p < limit) {
    const bool left = p == 0 || !isWordChar(h[p - 1]);
    const bool right = p + word.size() >= h.size() || !isWordChar(h[p + word.size()]);
    if (left && right) return true;
    p += word.size();
  }
  return false;
}

enum class Kind { Scope, Function, Other };

Kind classify(const std::string& raw_head) {
  const std::string h = dropTemplates(raw_head);
  const std::size_t paren = h.find('(');
  const std::size_t limit = paren == std::string::npos ? h.size() : paren;
  for (const char* w : {"namespace", "class", "struct", "union", "extern"})
    if (hasWordBefore(h, w, limit)) return Kind::Scope;
  if (hasWordBefore(h, "enum", limit)) return Kind::Other;
  if (paren != std::string::npos) return Kind::Function;
  return Kind::Other;
}

struct Found {
  std::string file;
  std::string name;
  int first_line;
  int lines;
};

// The function's name: the identifier (with its qualifiers) just before the head's first '('.
std::string nameOf(const std::string& head) {
  const std::string h = dropTemplates(head);
  std::size_t paren = h.find('(');
  if (paren == std::string::npos) return "?";
  if (h.compare(0, paren, std::string(paren, ' ')) == 0) return "?";
  std::size_t end = paren;
  while (end > 0 && std::isspace(static_cast<unsigned char>(h[end - 1]))) --end;
  std::size_t begin = end;
  while (begin > 0 && (isWordChar(h[begin - 1]) || h[begin - 1] == ':' || h[begin - 1] == '~')) --begin;
  std::string name = h.substr(begin, end - begin);
  if (name.empty() || name.back() == 'r') {  // operator(): take the word before '(' '('
    const std::size_t op = h.rfind("operator", paren);
    if (op != std::string::npos) {
      std::size_t b = op;
      while (b > 0 && (isWordChar(h[b - 1]) || h[b - 1] == ':')) --b;
      std::size_t e = h.find('(', op + 8);
      if (e == op + 8 || (e != std::string::npos && h.substr(op + 8, e - op - 8).find_first_not_of(" ") == std::string::npos))
        e = h.find('(', e + 1);
      name = h.substr(b, (e == std::string::npos ? h.size() : e) - b);
      name.erase(std::remove(name.begin(), name.end(), ' '), name.end());
    }
  }
  return name.empty() ? "(lambda)" : name;
}

void scan(const std::string& file, const std::string& text, std::vector<Found>& out) {
  const std::string s = blank(text);
  struct Open { Kind kind; int head_line; std::string name; };
  std::vector<Open> stack;
  std::size_t head_start = 0;  // where the text since the last ; { } begins
  int line = 1;
  std::vector<int> line_at(s.size() + 1, 1);
  for (std::size_t i = 0; i < s.size(); ++i) { line_at[i] = line; if (s[i] == '\n') ++line; }
  line_at[s.size()] = line;
  // An initializer list's braces (`: a_{x}, b_(y) {`) come before a constructor's body:
  // the body then continues the function that the head began.
  int pending_line = 0;
  std::string pending_name;
  int depth_in_function = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (depth_in_function > 0) {
      if (c == '{') ++depth_in_function;
      if (c == '}' && --depth_in_function == 0) {
        const Open o = stack.back();
        stack.pop_back();
        std::size_t j = i + 1;
        while (j < s.size() && std::isspace(static_cast<unsigned char>(s[j]))) ++j;
        if (j < s.size() && (s[j] == ',' || s[j] == '{')) {
          // a braced member initializer: the constructor's body (or another initializer) follows
          pending_line = o.head_line;
          pending_name = o.name;
        } else {
          out.push_back({file, o.name, o.head_line, line_at[i] - o.head_line + 1});
          pending_line = 0;
        }
        head_start = i + 1;
      }
      continue;
    }
    if (c == ';') { head_start = i + 1; pending_line = 0; continue; }
    if (c == '}') {
      if (!stack.empty()) stack.pop_back();
      head_start = i + 1;
      continue;
    }
    if (c != '{') continue;
    std::string head = s.substr(head_start, i - head_start);
    const std::size_t first = head.find_first_not_of(" \t\n,");
    const int head_line = first == std::string::npos ? line_at[i] : line_at[head_start + first];
    if (!stack.empty() && stack.back().kind == Kind::Other) {
      stack.push_back({Kind::Other, head_line, ""});
      head_start = i + 1;
      continue;
    }
    Kind k = classify(head);
    if (pending_line != 0) {
      // either another braced initializer or the constructor's body
      stack.push_back({Kind::Function, pending_line, pending_name});
      depth_in_function = 1;
      pending_line = 0;
      head_start = i + 1;
      continue;
    }
    if (k == Kind::Function) {
      stack.push_back({Kind::Function, head_line, nameOf(head)});
      depth_in_function = 1;
    } else {
      stack.push_back({k, head_line, ""});
    }
    head_start = i + 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::cerr << "usage: function_lengths LIMIT ROOT DIR... [--file-limit PATH:LIMIT ...]\n";
    return 2;
  }
  const int limit = std::stoi(argv[1]);
  const fs::path root = argv[2];
  std::vector<std::string> dirs;
  std::map<std::string, int> file_limit;
  int a = 3;
  for (; a < argc && std::string(argv[a]) != "--file-limit"; ++a) dirs.push_back(argv[a]);
  for (++a; a < argc; ++a) {
    const std::string spec = argv[a];
    const std::size_t colon = spec.rfind(':');
    if (colon == std::string::npos) {
      std::cerr << "function_lengths: --file-limit wants PATH:LIMIT, got " << spec << "\n";
      return 2;
    }
    file_limit[spec.substr(0, colon)] = std::stoi(spec.substr(colon + 1));
  }
  std::vector<Found> found;
  for (const auto& d : dirs) {
    if (!fs::is_directory(root / d)) { std::cerr << "function_lengths: no directory " << (root / d) << "\n"; return 2; }
    std::vector<fs::path> files;
    for (const auto& e : fs::recursive_directory_iterator(root / d))
      if (e.is_regular_file() && (e.path().extension() == ".cpp" || e.path().extension() == ".h"))
        files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      std::ifstream in(f, std::ios::binary);
      std::stringstream ss;
      ss << in.rdbuf();
      scan(fs::relative(f, root).generic_string(), ss.str(), found);
    }
  }
  int over = 0;
  for (const auto& f : found) {
    const auto it = file_limit.find(f.file);
    const int lim = it == file_limit.end() ? limit : it->second;
    if (f.lines > lim) {
      std::cout << f.file << ":" << f.first_line << " " << f.name << " " << f.lines << " lines (limit " << lim << ")\n";
      ++over;
    }
  }
  for (const auto& [file, lim] : file_limit)
    if (!fs::is_regular_file(root / file)) {
      std::cout << file << ": no such file\n";
      ++over;
    }
  std::cout << found.size() << " functions read, " << over << " over the limit\n";
  return over == 0 ? 0 : 1;
}
