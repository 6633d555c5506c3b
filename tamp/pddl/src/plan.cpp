// IPC plan format reading and writing, and FF's output format.
#include "octoclear/pddl/plan.h"

#include <cctype>
#include <sstream>

#include "octoclear/world_model/error.h"

namespace octoclear::pddl {
namespace {
std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}
}  // namespace

std::string formatStep(const PlanStep& step) {
  std::string s = "(" + step.action;
  for (const auto& a : step.args) s += " " + a;
  return s + ")";
}

std::string formatPlan(const Plan& plan) {
  std::string s;
  for (const auto& st : plan) s += formatStep(st) + "\n";
  s += "; cost = " + std::to_string(plan.size()) + " (unit cost)\n";
  return s;
}

Plan parsePlan(const std::string& text, const std::string& filename) {
  Plan plan;
  std::istringstream is(text);
  std::string line;
  int lineno = 0;
  auto fail = [&](std::size_t col, const std::string& msg) {
    throw Error(filename + ":" + std::to_string(lineno) + ":" + std::to_string(col + 1) + ": " + msg);
  };
  while (std::getline(is, line)) {
    ++lineno;
    std::size_t semi = line.find(';');
    std::string body = semi == std::string::npos ? line : line.substr(0, semi);
    std::size_t i = 0;
    while (i < body.size() && std::isspace(static_cast<unsigned char>(body[i]))) ++i;
    if (i == body.size()) continue;
    if (body[i] != '(') {
      // optional time stamp "0.000:"
      std::size_t j = i;
      while (j < body.size() && (std::isdigit(static_cast<unsigned char>(body[j])) || body[j] == '.')) ++j;
      if (j > i && j < body.size() && body[j] == ':') {
        i = j + 1;
        while (i < body.size() && std::isspace(static_cast<unsigned char>(body[i]))) ++i;
      }
      if (i >= body.size() || body[i] != '(')
        fail(i, "expected a plan step '(ACTION ARG ...)', found '" + body.substr(i, 20) + "'");
    }
    std::size_t close = body.find(')', i);
    if (close == std::string::npos) fail(body.size(), "expected ')' to close the step opened at column " + std::to_string(i + 1));
    std::istringstream ws(body.substr(i + 1, close - i - 1));
    PlanStep step;
    std::string w;
    while (ws >> w) {
      if (w.find('(') != std::string::npos) fail(i, "expected names inside a plan step, found '('");
      if (step.action.empty()) step.action = lower(w); else step.args.push_back(lower(w));
    }
    if (step.action.empty()) fail(i, "expected an action name inside '()'");
    std::size_t k = close + 1;
    while (k < body.size() && std::isspace(static_cast<unsigned char>(body[k]))) ++k;
    if (k < body.size() && body[k] != '[') fail(k, "expected the end of the line after the step, found '" + body.substr(k, 20) + "'");
    plan.push_back(step);
  }
  return plan;
}

Plan parseFfOutput(const std::string& text) {
  Plan plan;
  std::istringstream is(text);
  std::string line;
  bool in_plan = false;
  while (std::getline(is, line)) {
    std::istringstream ls(line);
    std::string first;
    if (!(ls >> first)) {
      if (in_plan && !plan.empty()) break;
      continue;
    }
    std::string lf = lower(first);
    std::string rest;
    if (lf == "step") {
      std::string num;
      ls >> num;
      if (num.empty() || num.back() != ':') continue;
      in_plan = true;
    } else if (in_plan && !lf.empty() && lf.back() == ':' &&
               std::isdigit(static_cast<unsigned char>(lf[0]))) {
      // continuation line "       1: ACTION ARGS"
    } else {
      if (in_plan) break;
      continue;
    }
    PlanStep st;
    std::string w;
    while (ls >> w) {
      if (st.action.empty()) st.action = lower(w); else st.args.push_back(lower(w));
    }
    if (st.action == "reach-goal") continue;
    if (!st.action.empty()) plan.push_back(st);
  }
  return plan;
}

}  // namespace octoclear::pddl
