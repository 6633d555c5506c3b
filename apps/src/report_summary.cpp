#include "report_summary.h"

#include <algorithm>
#include <map>
#include <sstream>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "octoclear/world_model/atomic_file.h"
#include "octoclear/world_model/error.h"
#include "octoclear/world_model/png_writer.h"
#include "run_common.h"

namespace octoclear::apps {

namespace {

double mean(const std::vector<double>& v) {
  if (v.empty()) return NAN;
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

double sampleStd(const std::vector<double>& v) {
  if (v.size() < 2) return v.empty() ? NAN : 0.0;
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

double median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return std::isnan(x); }), v.end());
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string meanStd(double m, double s) {
  if (std::isnan(m)) return "–";
  return fixed(m, 2) + " ± " + fixed(s, 2);
}

std::string methodTitle(const std::string& m) {
  if (m == "ngr") return "ngr (paper's method)";
  if (m == "srivastava") return "srivastava (baseline)";
  if (m == "dogar") return "dogar (target-only NGR)";
  if (m == "optimal") return "optimal (exact minimum)";
  if (m == "dogar-waiting") return "dogar-waiting (target's NGR + waiting obstacle's path)";
  return m;
}

// The paper's Table 1 (METHOD.md): only the end points are given.
std::optional<double> paperTwiceAt(const std::string& method, int size) {
  if (method == "ngr" && size >= 15 && size <= 40) return 0.0;
  return std::nullopt;
}

}  // namespace

std::optional<double> paperObstaclesMoved(const std::string& method, int size) {
  if (method == "ngr" && size == 15) return 3.0;
  if (method == "ngr" && size == 40) return 6.0;
  if (method == "srivastava" && size == 15) return 3.4;
  if (method == "srivastava" && size == 40) return 11.2;
  return std::nullopt;
}

CellStats cellStats(const std::vector<RunRow>& rows, int size, const std::string& method) {
  CellStats c;
  std::vector<double> moved, twice, moves, replans, total, plan;
  for (const auto& r : rows) {
    if (r.objects != size || r.method != method) continue;
    ++c.runs;
    if (r.success) ++c.planned;
    total.push_back(r.times.total_ms);
    plan.push_back(r.times.plan_ms);
    if (!r.validated) continue;
    ++c.validated;
    moved.push_back(r.obstacles_moved);
    twice.push_back(r.moved_twice);
    moves.push_back(r.obstacle_moves);
    replans.push_back(r.replans);
    c.twice_max = std::max(c.twice_max, r.moved_twice);
  }
  c.moved_mean = mean(moved);
  c.moved_std = sampleStd(moved);
  c.twice_mean = mean(twice);
  c.twice_std = sampleStd(twice);
  c.moves_mean = mean(moves);
  c.moves_std = sampleStd(moves);
  c.replans_mean = mean(replans);
  c.total_ms_median = median(total);
  c.plan_ms_median = median(plan);
  c.total_ms_max = total.empty() ? NAN : *std::max_element(total.begin(), total.end());
  return c;
}

PairedStats pairedStats(const std::vector<RunRow>& rows, int size, const std::vector<std::string>& methods) {
  PairedStats p;
  // (scene, repeat) -> method index -> the validated row
  std::map<std::pair<int, int>, std::map<std::size_t, const RunRow*>> by_unit;
  for (const auto& r : rows) {
    if (r.objects != size || !r.validated) continue;
    const auto m = std::find(methods.begin(), methods.end(), r.method);
    if (m == methods.end()) continue;
    by_unit[{r.scene_index, r.repeat}][static_cast<std::size_t>(m - methods.begin())] = &r;
  }
  std::vector<std::vector<double>> moved(methods.size()), twice(methods.size()), moves(methods.size());
  // scene -> per method, its put-downs summed over the scene's paired repeats (the bootstrap
  // resamples scenes, each with all its paired repeats)
  std::map<int, std::vector<double>> scene_moves;
  for (const auto& [unit, per] : by_unit) {
    if (per.size() != methods.size()) continue;
    ++p.units;
    auto& sums = scene_moves[unit.first];
    sums.resize(methods.size(), 0.0);
    for (const auto& [m, r] : per) {
      moved[m].push_back(r->obstacles_moved);
      twice[m].push_back(r->moved_twice);
      moves[m].push_back(r->obstacle_moves);
      sums[m] += r->obstacle_moves;
    }
  }
  p.scenes = static_cast<int>(scene_moves.size());
  for (std::size_t m = 0; m < methods.size(); ++m) {
    p.moved_mean.push_back(mean(moved[m]));
    p.twice_mean.push_back(mean(twice[m]));
    p.moves_mean.push_back(mean(moves[m]));
  }
  const auto ref = std::find(methods.begin(), methods.end(), "srivastava");
  if (ref != methods.end()) {
    const std::size_t ri = static_cast<std::size_t>(ref - methods.begin());
    for (std::size_t m = 0; m < methods.size(); ++m) {
      std::vector<RatioScene> per_scene;
      for (const auto& [scene, sums] : scene_moves) per_scene.push_back({sums[m], sums[ri]});
      p.moves_ratio.push_back(bootstrapRatio(per_scene));
    }
  }
  return p;
}

namespace {

/// "0.72 [0.61, 0.84]": a ratio and its interval; "–" (`dash`) when there is no ratio or fewer
/// than 2 scenes, and for an unbounded bound.
std::string ratioCell(const RatioInterval& r, const std::string& dash) {
  if (std::isnan(r.ratio) || r.scenes < 2 || std::isnan(r.low) || std::isnan(r.high)) return dash;
  auto bound = [&](double v) { return std::isinf(v) ? dash : fixed(v, 2); };
  return fixed(r.ratio, 2) + " [" + bound(r.low) + ", " + bound(r.high) + "]";
}

/// True when the baseline the ratios are taken against is among the methods.
bool hasBaseline(const std::vector<std::string>& methods) {
  return std::find(methods.begin(), methods.end(), "srivastava") != methods.end();
}

/// pairedStats for every size of the bench, in the order of in.sizes (the bootstrap is run once
/// per size and output, not once per table).
std::vector<PairedStats> pairedBySize(const SummaryInput& in) {
  std::vector<PairedStats> out;
  for (int n : in.sizes) out.push_back(pairedStats(in.rows, n, in.methods));
  return out;
}

/// One size against the optimum (method "optimal"): over the (scene, repeat) units whose
/// optimum is proven, per other method with a validated plan there, its obstacles moved minus
/// the optimum. Units without a proven optimum are counted apart, never mixed in.
struct OptimumStats {
  int units = 0;               ///< units with an optimal row
  int proven = 0;              ///< of them, with a proven optimum
  int unproven = 0;            ///< units without a proven optimum (bounded only, or no plan)
  double optimum_mean = NAN;   ///< mean proven optimum
  std::vector<std::string> methods;   ///< the other methods, in the bench's order
  std::vector<int> paired;            ///< proven units where the method validated
  std::vector<double> excess_mean;    ///< mean (obstacles moved - optimum) over those
  std::vector<int> optimal;           ///< of those, units where the method moved exactly the optimum
  std::vector<int> below;             ///< units where it moved fewer (a path outside the model)
};

bool hasOptimal(const std::vector<std::string>& methods) {
  return std::find(methods.begin(), methods.end(), "optimal") != methods.end();
}

OptimumStats optimumStats(const SummaryInput& in, int size) {
  OptimumStats o;
  std::map<std::pair<int, int>, const RunRow*> opt;
  std::map<std::pair<int, int>, std::map<std::string, const RunRow*>> others;
  for (const auto& r : in.rows) {
    if (r.objects != size) continue;
    if (r.method == "optimal") opt[{r.scene_index, r.repeat}] = &r;
    else if (r.validated) others[{r.scene_index, r.repeat}][r.method] = &r;
  }
  for (const auto& m : in.methods)
    if (m != "optimal") o.methods.push_back(m);
  o.paired.assign(o.methods.size(), 0);
  o.optimal.assign(o.methods.size(), 0);
  o.below.assign(o.methods.size(), 0);
  std::vector<double> optimum;
  std::vector<std::vector<double>> excess(o.methods.size());
  for (const auto& [unit, r] : opt) {
    ++o.units;
    if (!(r->opt_proven && r->validated)) {
      ++o.unproven;
      continue;
    }
    ++o.proven;
    optimum.push_back(r->opt_lower);
    const auto it = others.find(unit);
    if (it == others.end()) continue;
    for (std::size_t i = 0; i < o.methods.size(); ++i) {
      const auto m = it->second.find(o.methods[i]);
      if (m == it->second.end()) continue;
      const int d = m->second->obstacles_moved - r->opt_lower;
      ++o.paired[i];
      excess[i].push_back(d);
      if (d == 0) ++o.optimal[i];
      if (d < 0) ++o.below[i];
    }
  }
  o.optimum_mean = mean(optimum);
  for (const auto& e : excess) o.excess_mean.push_back(mean(e));
  return o;
}

}  // namespace

namespace {

/// The head of summary.md: the command, the scenes, the input, version, host and wall time.
void writeSummaryHead(std::ostream& md, const SummaryInput& in) {
  md << "# octoclear bench: obstacles moved to grasp the target (the paper's Table 1)\n\n";
  md << "- command: `" << in.command_line << "`\n";
  md << "- scenes: preset `" << in.preset << "`, " << in.scenes
     << " per size, seed = 1000 * objects + scene + 1 (scene 0-based), the same scenes for every "
        "method\n";
  if (in.repeats > 1)
    md << "- repeats: every scene planned " << in.repeats
       << " times by every method, repeat r (0-based) with planning seed = seed + 1000003 r (repeat "
          "0 with the scene's seed), on the same scene\n";
  md << "- input: "
     << (in.perceive ? "through the simulated depth camera and perception"
                     : "ground truth (the generated scene)")
     << "\n";
  md << "- version " << versionString() << ", host `" << in.host << "`, " << in.jobs
     << " job(s) in parallel";
  if (!std::isnan(in.wall_s)) md << ", wall time " << readableDuration(in.wall_s * 1000);
  else md << ", wall time not recorded (the run was resumed)";
  md << "\n";
  md << "- obstacles moved and moved-twice are the mean ± sample standard deviation over the "
        "runs whose plan the independent validator accepted; paper rows are the figures of the "
        "paper (only its end points are published)\n\n";
}

/// The header of a table with a column per size.
void sizeTableHeader(std::ostream& md, const SummaryInput& in) {
  md << "| method |";
  for (int n : in.sizes) md << " " << n << " |";
  md << "\n|---|";
  for (std::size_t i = 0; i < in.sizes.size(); ++i) md << "---|";
  md << "\n";
}

/// A row of a size table: the method's title, then cell(n) for each size n.
template <class Cell>
void methodRow(std::ostream& md, const SummaryInput& in, const std::string& m, const Cell& cell) {
  md << "| " << methodTitle(m) << " |";
  for (int n : in.sizes) md << " " << cell(n) << " |";
  md << "\n";
}

/// A size table under `title`: a row per method, cell(cellStats of the size and method).
template <class Cell>
void cellTable(std::ostream& md, const SummaryInput& in, const char* title, const Cell& cell) {
  md << title;
  sizeTableHeader(md, in);
  for (const auto& m : in.methods) methodRow(md, in, m, [&](int n) { return cell(cellStats(in.rows, n, m)); });
}

/// Obstacles moved per method and size, with the paper's figures under ngr and srivastava.
void writeMovedTable(std::ostream& md, const SummaryInput& in) {
  md << "## Obstacles moved\n\n";
  sizeTableHeader(md, in);
  for (const auto& m : in.methods) {
    methodRow(md, in, m, [&](int n) {
      const auto c = cellStats(in.rows, n, m);
      return meanStd(c.moved_mean, c.moved_std);
    });
    if (m == "ngr" || m == "srivastava") {
      md << "| " << (m == "ngr" ? "paper's method, paper" : "Srivastava, paper") << " |";
      for (int n : in.sizes) {
        const auto p = paperObstaclesMoved(m, n);
        md << " " << (p ? fixed(*p, 1) : std::string("–")) << " |";
      }
      md << "\n";
    }
  }
}

/// The put-down ratio of each method over srivastava's on the paired units, with its interval.
void writeRatioTable(std::ostream& md, const SummaryInput& in, const std::vector<PairedStats>& paired) {
  md << "\n### Put-down ratio vs srivastava [95% CI]\n\n"
        "Put-downs counting repeats on the paired "
     << (in.repeats > 1 ? "units" : "scenes")
     << " above: the method's mean over srivastava's (below 1: fewer put-downs than the "
        "baseline). The interval is a percentile bootstrap over scenes: "
     << kRatioBootstrapResamples
     << " resamples of the paired scenes with replacement"
     << (in.repeats > 1 ? ", each scene with all its paired repeats" : "")
     << ", from a fixed seed (the same interval on every machine). – when fewer than 2 scenes "
        "are paired or srivastava made no put-down; an upper bound – when more than 2.5% of the "
        "resamples hold no srivastava put-down.\n\n";
  md << "| objects | n | scenes |";
  for (const auto& m : in.methods)
    if (m != "srivastava") md << " " << methodTitle(m) << " |";
  md << "\n|---|---|---|";
  for (std::size_t i = 1; i < in.methods.size(); ++i) md << "---|";
  md << "\n";
  for (std::size_t k = 0; k < in.sizes.size(); ++k) {
    const PairedStats& p = paired[k];
    md << "| " << in.sizes[k] << " | " << p.units << " | " << p.scenes << " |";
    for (std::size_t i = 0; i < in.methods.size(); ++i)
      if (in.methods[i] != "srivastava") md << " " << ratioCell(p.moves_ratio[i], "–") << " |";
    md << "\n";
  }
}

/// The paired comparison (only the units every method solved) and, with srivastava, the ratio.
void writePairedSection(std::ostream& md, const SummaryInput& in) {
  md << "\n## Paired comparison: only the scenes every method solved\n\n"
        "The means above are over each method's own validated runs, so a method that fails the "
        "hard scenes looks better than it is. ";
  if (in.repeats > 1)
    md << "Here each size keeps only the (scene, repeat) units where every compared method "
          "produced a validated plan in that repeat (n = that number of units, of "
       << in.repeats
       << " repeats per scene): distinct obstacles moved / moved twice or more / put-downs "
          "counting repeats, mean per unit.\n\n";
  else
    md << "Here each size keeps only the scenes where every "
          "compared method produced a validated plan (n = that number of scenes): distinct obstacles "
          "moved / moved twice or more / put-downs counting repeats, mean per scene.\n\n";
  md << "| objects | n |";
  for (const auto& m : in.methods) md << " " << methodTitle(m) << " |";
  md << "\n|---|---|";
  for (std::size_t i = 0; i < in.methods.size(); ++i) md << "---|";
  md << "\n";
  const std::vector<PairedStats> paired = pairedBySize(in);
  for (std::size_t k = 0; k < in.sizes.size(); ++k) {
    const PairedStats& p = paired[k];
    md << "| " << in.sizes[k] << " | " << p.units << " |";
    for (std::size_t i = 0; i < in.methods.size(); ++i) {
      if (p.units == 0) {
        md << " – |";
        continue;
      }
      md << " " << fixed(p.moved_mean[i], 2) << " / " << fixed(p.twice_mean[i], 2) << " / "
         << fixed(p.moves_mean[i], 2) << " |";
    }
    md << "\n";
  }
  if (hasBaseline(in.methods)) writeRatioTable(md, in, paired);
}

/// Each method against the proven optimum (with the `optimal` method).
void writeOptimumSection(std::ostream& md, const SummaryInput& in) {
  md << "\n## Against the optimum\n\n"
        "The optimum is the minimum number of objects to move before the target can be grasped, "
        "relative to the motion level's paths and the discretisation (docs/optimal.md). Only "
        "(scene, repeat) units with a proven optimum (its lower bound met by a validated plan) are "
        "compared; the others are counted apart. Per method: mean excess over the optimum "
        "(obstacles moved minus the optimum, on the proven units where the method validated) / "
        "share of those units solved optimally (n); `below` counts units where a method moved "
        "fewer objects than the optimum (a path outside the optimum's model, e.g. one found "
        "around an object by a re-check), never hidden.\n\n";
  md << "| objects | optimum (mean) | proven / units | not proven |";
  for (const auto& m : in.methods)
    if (m != "optimal") md << " " << methodTitle(m) << " |";
  md << "\n|---|---|---|---|";
  for (std::size_t i = 1; i < in.methods.size(); ++i) md << "---|";
  md << "\n";
  for (int n : in.sizes) {
    const OptimumStats o = optimumStats(in, n);
    md << "| " << n << " | " << (std::isnan(o.optimum_mean) ? std::string("–") : fixed(o.optimum_mean, 2)) << " | "
       << o.proven << " / " << o.units << " | " << o.unproven << " |";
    for (std::size_t i = 0; i < o.methods.size(); ++i) {
      if (o.paired[i] == 0) {
        md << " – |";
        continue;
      }
      md << " +" << fixed(o.excess_mean[i], 2) << " / " << fixed(100.0 * o.optimal[i] / o.paired[i], 0) << "% (n = "
         << o.paired[i] << ")";
      if (o.below[i] > 0) md << ", below: " << o.below[i];
      md << " |";
    }
    md << "\n";
  }
}

/// Obstacles moved twice or more, with the paper's figures.
void writeTwiceTable(std::ostream& md, const SummaryInput& in) {
  md << "\n## Obstacles moved twice or more\n\n";
  sizeTableHeader(md, in);
  for (const auto& m : in.methods) {
    methodRow(md, in, m, [&](int n) {
      const auto c = cellStats(in.rows, n, m);
      return meanStd(c.twice_mean, c.twice_std) + (c.validated > 0 ? " (max " + std::to_string(c.twice_max) + ")" : "");
    });
    if (m == "ngr") {
      md << "| paper's method, paper |";
      for (int n : in.sizes) {
        const auto p = paperTwiceAt(m, n);
        md << " " << (p ? fixed(*p, 0) : std::string("–")) << " |";
      }
      md << "\n";
    }
    if (m == "srivastava") {
      md << "| Srivastava, paper |";
      for (int n : in.sizes) md << (n >= 15 && n <= 40 ? " 0.3 to 3.0 * |" : " – |");
      md << "\n";
    }
  }
  if (hasBaseline(in.methods))
    md << "\n\\* the paper gives only the smallest (0.3) and the largest (3.0) mean over the sizes "
          "15 to 40, not the size of each.\n";
}

/// Put-downs relaxed to the target's NGR, summed over the validated runs.
void writeRelaxedTable(std::ostream& md, const SummaryInput& in) {
  md << "\n## Put-downs relaxed to the target's NGR\n\n"
        "Put-downs whose spot only the target's part of the NGR admitted (no spot outside the "
        "method's own region could be had), summed over the validated runs, with the number of "
        "runs that had any (plan.json `put_down_region` \"relaxed_target_ngr\").\n\n";
  sizeTableHeader(md, in);
  for (const auto& m : in.methods)
    methodRow(md, in, m, [&](int n) {
      int relaxed = 0, runs_with = 0, validated = 0;
      for (const auto& r : in.rows)
        if (r.objects == n && r.method == m && r.validated) {
          ++validated;
          relaxed += r.relaxed_put_downs;
          runs_with += r.relaxed_put_downs > 0 ? 1 : 0;
        }
      return validated > 0 ? std::to_string(relaxed) + " (" + std::to_string(runs_with) + " runs)" : std::string("–");
    });
}

/// The runs the wall-clock cap ended, and those without a validated plan with their reasons.
void writeFailures(std::ostream& md, const SummaryInput& in) {
  // Outcomes other than a validated plan, with their reasons.
  std::map<std::string, std::map<std::string, int>> failures;  // method -> status -> count
  std::map<std::string, std::string> example;                  // method|status -> reason
  for (const auto& r : in.rows) {
    if (r.validated) continue;
    const std::string status = r.success ? "rejected_by_validator" : r.status;
    ++failures[r.method][status];
    example.emplace(r.method + "|" + status, r.reason);
  }
  int capped = 0;
  for (const auto& r : in.rows) capped += r.time_capped ? 1 : 0;
  md << "\n## Runs ended by the wall-clock safety cap\n\n"
     << capped << " of " << in.rows.size()
     << " runs. The planner's budget is deterministic (motion-planner calls, `--max-motion-calls`); "
        "the wall clock (`--time-budget`) is only a safety cap, and a run it ends depends on the "
        "machine's load.\n";
  md << "\n## Runs without a validated plan\n\n";
  if (failures.empty()) {
    md << "None.\n";
  } else {
    md << "| method | outcome | runs | example reason |\n|---|---|---|---|\n";
    for (const auto& m : in.methods)
      for (const auto& [status, count] : failures[m])
        md << "| " << m << " | " << status << " | " << count << " | "
           << example[m + "|" + status] << " |\n";
  }
}

}  // namespace

std::string summaryMarkdown(const SummaryInput& in) {
  std::ostringstream md;
  writeSummaryHead(md, in);
  writeMovedTable(md, in);
  if (in.methods.size() > 1) writePairedSection(md, in);
  if (hasOptimal(in.methods)) writeOptimumSection(md, in);
  writeTwiceTable(md, in);
  writeRelaxedTable(md, in);
  cellTable(md, in, "\n## Obstacle put-downs, counting repeats (for comparison, should the paper count moves)\n\n",
            [](const CellStats& c) { return meanStd(c.moves_mean, c.moves_std); });
  cellTable(md, in, "\n## Success (planned / validated / runs)\n\n", [](const CellStats& c) {
    return std::to_string(c.planned) + " / " + std::to_string(c.validated) + " / " + std::to_string(c.runs);
  });
  cellTable(md, in, "\n## Time per run (median of all phases; median of planning)\n\n", [](const CellStats& c) {
    return (std::isnan(c.total_ms_median) ? std::string("–") : readableDuration(c.total_ms_median)) + "; " +
           (std::isnan(c.plan_ms_median) ? std::string("–") : readableDuration(c.plan_ms_median));
  });
  writeFailures(md, in);
  return md.str();
}

std::string summaryTerminal(const SummaryInput& in) {
  std::ostringstream out;
  out << "obstacles moved (mean +- std over validated runs; validated/runs)\n";
  out << "  objects";
  for (const auto& m : in.methods) {
    std::string h = m;
    h.resize(std::max<std::size_t>(h.size(), 22), ' ');
    out << "  " << h;
  }
  out << "\n";
  for (int n : in.sizes) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "  %7d", n);
    out << buf;
    for (const auto& m : in.methods) {
      const auto c = cellStats(in.rows, n, m);
      std::string cell = (std::isnan(c.moved_mean) ? std::string("-")
                                                   : fixed(c.moved_mean, 2) + " +- " + fixed(c.moved_std, 2)) +
                         " (" + std::to_string(c.validated) +
                         "/" + std::to_string(c.runs) + ")";
      cell.resize(std::max<std::size_t>(cell.size(), 22), ' ');
      out << "  " << cell;
    }
    out << "\n";
  }
  if (in.methods.size() > 1) {
    out << (in.repeats > 1 ? "paired ((scene, repeat) units every method solved)"
                           : "paired (scenes every method solved)")
        << ": objects, n, then moved / twice per method\n";
    const std::vector<PairedStats> paired = pairedBySize(in);
    for (std::size_t k = 0; k < in.sizes.size(); ++k) {
      const PairedStats& p = paired[k];
      out << "  " << in.sizes[k] << "  n=" << p.units;
      for (std::size_t i = 0; i < in.methods.size(); ++i)
        out << "  " << in.methods[i] << " "
            << (p.units ? fixed(p.moved_mean[i], 2) + " / " + fixed(p.twice_mean[i], 2) : std::string("-"));
      out << "\n";
    }
    if (hasBaseline(in.methods)) {
      out << "put-down ratio vs srivastava [95% CI] (paired; bootstrap over scenes): objects, n, "
             "scenes, then the ratio per method\n";
      for (std::size_t k = 0; k < in.sizes.size(); ++k) {
        const PairedStats& p = paired[k];
        out << "  " << in.sizes[k] << "  n=" << p.units << "  scenes=" << p.scenes;
        for (std::size_t i = 0; i < in.methods.size(); ++i)
          if (in.methods[i] != "srivastava")
            out << "  " << in.methods[i] << " " << ratioCell(p.moves_ratio[i], "-");
        out << "\n";
      }
    }
  }
  if (hasOptimal(in.methods)) {
    out << "against the optimum (proven units only): objects, optimum mean, proven/units, not proven, then "
           "excess / share optimal (n) per method\n";
    for (int n : in.sizes) {
      const OptimumStats o = optimumStats(in, n);
      out << "  " << n << "  optimum " << (std::isnan(o.optimum_mean) ? std::string("-") : fixed(o.optimum_mean, 2))
          << "  proven " << o.proven << "/" << o.units << "  not proven " << o.unproven;
      for (std::size_t i = 0; i < o.methods.size(); ++i) {
        out << "  " << o.methods[i] << " ";
        if (o.paired[i] == 0) {
          out << "-";
          continue;
        }
        out << "+" << fixed(o.excess_mean[i], 2) << " / " << fixed(100.0 * o.optimal[i] / o.paired[i], 0) << "% ("
            << o.paired[i] << ")";
        if (o.below[i] > 0) out << " below " << o.below[i];
      }
      out << "\n";
    }
  }
  return out.str();
}

namespace {

cv::Scalar methodColor(const std::string& m, std::size_t index) {
  if (m == "ngr") return {200, 90, 20};           // blue (BGR)
  if (m == "srivastava") return {40, 40, 210};    // red
  if (m == "dogar") return {40, 150, 40};         // green
  static const cv::Scalar others[] = {{150, 40, 150}, {20, 140, 200}, {100, 100, 100}};
  return others[index % 3];
}

/// A "nice" tick step for a range (1, 2 or 5 times a power of ten).
double niceStep(double range, int target_ticks) {
  const double raw = range / std::max(target_ticks, 1);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double f : {1.0, 2.0, 5.0, 10.0})
    if (raw <= f * p) return f * p;
  return 10 * p;
}

void text(cv::Mat& img, const std::string& s, cv::Point p, double scale = 0.45,
          cv::Scalar color = {30, 30, 30}, int thickness = 1) {
  cv::putText(img, s, p, cv::FONT_HERSHEY_SIMPLEX, scale, color, thickness, cv::LINE_AA);
}

cv::Size textSize(const std::string& s, double scale = 0.45, int thickness = 1) {
  int base = 0;
  return cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, scale, thickness, &base);
}

void diamond(cv::Mat& img, cv::Point c, int r, cv::Scalar color, int thickness) {
  std::vector<cv::Point> pts{{c.x, c.y - r}, {c.x + r, c.y}, {c.x, c.y + r}, {c.x - r, c.y}};
  cv::polylines(img, pts, true, color, thickness, cv::LINE_AA);
}

struct Series {
  std::string method;
  cv::Scalar color;
  std::vector<std::pair<int, std::pair<double, double>>> points;  // size -> (mean, std)
  /// When not empty, one (low, high) per point: the bar spans that interval instead of +- std.
  std::vector<std::pair<double, double>> bounds;
};

struct PaperMark {
  double x, y;
  cv::Scalar color;
};

void drawPanel(cv::Mat& img, cv::Rect area, const std::string& title, const std::string& ylabel,
               const std::vector<int>& sizes, const std::vector<Series>& series,
               const std::vector<PaperMark>& marks,
               const std::vector<std::pair<double, std::string>>& hlines, cv::Scalar hcolor) {
  const int left = 70, right = 20, top = 40, bottom = 55;
  const cv::Rect plot(area.x + left, area.y + top, area.width - left - right,
                      area.height - top - bottom);
  const int min_size = *std::min_element(sizes.begin(), sizes.end());
  const int max_size = *std::max_element(sizes.begin(), sizes.end());
  const double x0 = min_size - 2.5, x1 = max_size + 2.5;
  double ymax = 1.0;
  for (const auto& s : series) {
    for (const auto& [n, ms] : s.points)
      if (!std::isnan(ms.first)) ymax = std::max(ymax, ms.first + (std::isnan(ms.second) ? 0 : ms.second));
    for (const auto& [lo, hi] : s.bounds)
      if (std::isfinite(hi)) ymax = std::max(ymax, hi);
  }
  for (const auto& m : marks) ymax = std::max(ymax, m.y);
  for (const auto& h : hlines) ymax = std::max(ymax, h.first);
  const double ystep = niceStep(ymax * 1.1, 6);
  ymax = std::ceil(ymax * 1.1 / ystep) * ystep;
  auto X = [&](double x) {
    return plot.x + static_cast<int>(std::lround((x - x0) / (x1 - x0) * plot.width));
  };
  auto Y = [&](double y) {
    return plot.y + plot.height - static_cast<int>(std::lround(y / ymax * plot.height));
  };

  text(img, title, {area.x + left, area.y + 25}, 0.6, {20, 20, 20}, 1);
  // Grid, ticks, labels.
  for (double y = 0; y <= ymax + 1e-9; y += ystep) {
    cv::line(img, {plot.x, Y(y)}, {plot.x + plot.width, Y(y)}, {225, 225, 225}, 1);
    cv::line(img, {plot.x - 5, Y(y)}, {plot.x, Y(y)}, {60, 60, 60}, 1);
    const std::string label = fixed(y, ystep < 1 ? 1 : 0);
    const auto sz = textSize(label);
    text(img, label, {plot.x - 8 - sz.width, Y(y) + sz.height / 2});
  }
  for (int n : sizes) {
    cv::line(img, {X(n), plot.y + plot.height}, {X(n), plot.y + plot.height + 5}, {60, 60, 60}, 1);
    const std::string label = std::to_string(n);
    const auto sz = textSize(label);
    text(img, label, {X(n) - sz.width / 2, plot.y + plot.height + 20});
  }
  cv::rectangle(img, plot, {60, 60, 60}, 1);
  {
    const std::string xl = "objects on the table";
    const auto sz = textSize(xl, 0.5);
    text(img, xl, {plot.x + plot.width / 2 - sz.width / 2, plot.y + plot.height + 45}, 0.5);
  }
  {
    const auto sz = textSize(ylabel, 0.5);
    cv::Mat label(sz.height + 10, sz.width + 4, CV_8UC3, cv::Scalar(255, 255, 255));
    text(label, ylabel, {2, sz.height + 2}, 0.5);
    cv::Mat rotated;
    cv::rotate(label, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int rx = area.x + 8;
    const int ry = plot.y + plot.height / 2 - rotated.rows / 2;
    if (ry >= 0 && ry + rotated.rows <= img.rows) rotated.copyTo(img(cv::Rect(rx, ry, rotated.cols, rotated.rows)));
  }
  // Reference lines (the paper's range).
  for (const auto& [y, label] : hlines) {
    for (int x = plot.x; x < plot.x + plot.width; x += 12)
      cv::line(img, {x, Y(y)}, {std::min(x + 6, plot.x + plot.width), Y(y)}, hcolor, 1, cv::LINE_AA);
    text(img, label, {plot.x + plot.width - textSize(label, 0.4).width - 4, Y(y) - 4}, 0.4, hcolor);
  }
  // Measured series, with a slight horizontal offset per method so error bars do not overlap.
  for (std::size_t si = 0; si < series.size(); ++si) {
    const auto& s = series[si];
    const double dx = (static_cast<double>(si) - (series.size() - 1) / 2.0) * 0.35;
    std::vector<cv::Point> line;
    for (std::size_t pi = 0; pi < s.points.size(); ++pi) {
      const auto& [n, ms] = s.points[pi];
      if (std::isnan(ms.first)) continue;
      const cv::Point p(X(n + dx), Y(ms.first));
      if (!s.bounds.empty()) {
        // An interval: both ends capped; an unbounded end runs to the top of the plot.
        const auto [blo, bhi] = s.bounds[pi];
        if (!std::isnan(blo) && !std::isnan(bhi)) {
          const int lo = Y(std::max(0.0, blo)), hi = std::isfinite(bhi) ? Y(std::min(bhi, ymax)) : Y(ymax);
          cv::line(img, {p.x, lo}, {p.x, hi}, s.color, 1, cv::LINE_AA);
          cv::line(img, {p.x - 4, lo}, {p.x + 4, lo}, s.color, 1);
          if (std::isfinite(bhi)) cv::line(img, {p.x - 4, hi}, {p.x + 4, hi}, s.color, 1);
        }
      } else if (!std::isnan(ms.second) && ms.second > 0) {
        // Counts cannot be negative: the bar stops at the axis.
        const int lo = Y(std::max(0.0, ms.first - ms.second)), hi = Y(ms.first + ms.second);
        cv::line(img, {p.x, lo}, {p.x, hi}, s.color, 1, cv::LINE_AA);
        if (ms.first - ms.second > 0) cv::line(img, {p.x - 4, lo}, {p.x + 4, lo}, s.color, 1);
        cv::line(img, {p.x - 4, hi}, {p.x + 4, hi}, s.color, 1);
      }
      line.push_back(p);
    }
    if (line.size() > 1) cv::polylines(img, line, false, s.color, 2, cv::LINE_AA);
    for (const auto& p : line) cv::circle(img, p, 4, s.color, cv::FILLED, cv::LINE_AA);
  }
  for (const auto& m : marks) diamond(img, {X(m.x), Y(m.y)}, 8, m.color, 2);

  // Legend (top left inside the plot).
  int ly = plot.y + 18;
  const int lx = plot.x + 12;
  for (const auto& s : series) {
    cv::line(img, {lx, ly - 4}, {lx + 26, ly - 4}, s.color, 2, cv::LINE_AA);
    cv::circle(img, {lx + 13, ly - 4}, 4, s.color, cv::FILLED, cv::LINE_AA);
    text(img, methodTitle(s.method) + ", measured", {lx + 34, ly});
    ly += 20;
  }
  if (!marks.empty() || !hlines.empty()) {
    diamond(img, {lx + 13, ly - 4}, 7, {90, 90, 90}, 2);
    text(img, "the paper's figures (colour of the method)", {lx + 34, ly});
  }
}

}  // namespace

void writeSummaryImage(const std::filesystem::path& path, const SummaryInput& in) {
  if (in.sizes.empty()) throw Error("summary: no sizes to plot");
  // A third panel, the paired put-down ratio against the baseline, when it is in the bench.
  const bool ratio_panel = in.methods.size() > 1 && hasBaseline(in.methods);
  const int panel_w = 700, H = 560;
  const int W = panel_w * (ratio_panel ? 3 : 2);
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  std::vector<Series> moved, twice;
  std::vector<PaperMark> moved_marks, twice_marks;
  std::vector<std::pair<double, std::string>> hlines;
  for (std::size_t mi = 0; mi < in.methods.size(); ++mi) {
    const auto& m = in.methods[mi];
    Series a{m, methodColor(m, mi), {}, {}}, b{m, methodColor(m, mi), {}, {}};
    for (int n : in.sizes) {
      const auto c = cellStats(in.rows, n, m);
      a.points.push_back({n, {c.moved_mean, c.moved_std}});
      b.points.push_back({n, {c.twice_mean, c.twice_std}});
      if (const auto p = paperObstaclesMoved(m, n)) moved_marks.push_back({double(n), *p, a.color});
      if (const auto p = paperTwiceAt(m, n)) twice_marks.push_back({double(n), *p, a.color});
    }
    moved.push_back(a);
    twice.push_back(b);
    if (m == "srivastava") {
      hlines.push_back({0.3, "Srivastava, paper: min 0.3"});
      hlines.push_back({3.0, "Srivastava, paper: max 3.0"});
    }
  }
  const std::string input = in.perceive ? "perceived" : "ground truth";
  drawPanel(img, cv::Rect(0, 0, panel_w, H), "Obstacles moved (" + input + ", " + in.preset + ")",
            "obstacles moved (mean +- std)", in.sizes, moved, moved_marks, {}, {});
  drawPanel(img, cv::Rect(panel_w, 0, panel_w, H), "Obstacles moved twice or more",
            "obstacles moved twice or more (mean +- std)", in.sizes, twice, twice_marks, hlines,
            methodColor("srivastava", 1));
  if (ratio_panel) {
    // Paired put-downs over srivastava's with the 95 % bootstrap interval; the paper's ratio
    // (its obstacles moved, 3.0 / 3.4 at 15 objects and 6.0 / 11.2 at 40) as diamonds.
    std::vector<Series> ratios;
    std::vector<PaperMark> ratio_marks;
    const std::vector<PairedStats> paired = pairedBySize(in);
    for (std::size_t mi = 0; mi < in.methods.size(); ++mi) {
      const auto& m = in.methods[mi];
      if (m == "srivastava") continue;
      Series r{m, methodColor(m, mi), {}, {}};
      for (std::size_t k = 0; k < in.sizes.size(); ++k) {
        const auto& p = paired[k];
        const RatioInterval& ri = p.moves_ratio[mi];  // one per method: srivastava is in the bench
        r.points.push_back({in.sizes[k], {ri.ratio, NAN}});
        r.bounds.push_back({ri.low, ri.high});
        if (m == "ngr") {
          const auto a = paperObstaclesMoved("ngr", in.sizes[k]), b = paperObstaclesMoved("srivastava", in.sizes[k]);
          if (a && b && *b > 0) ratio_marks.push_back({double(in.sizes[k]), *a / *b, r.color});
        }
      }
      ratios.push_back(r);
    }
    drawPanel(img, cv::Rect(2 * panel_w, 0, panel_w, H), "Put-downs over srivastava's (paired, 95% interval)",
              "put-down ratio against srivastava", in.sizes, ratios, ratio_marks,
              {{1.0, "as many as srivastava"}}, {120, 120, 120});
  }
  writeFileAtomic(path, encodePng(img.ptr(), img.cols, img.rows, img.step[0], PixelFormat::Bgr8));
}

}  // namespace octoclear::apps
