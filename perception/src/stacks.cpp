// Stacks: an object lifted off the table whose bottom lies on another's top, over its
// footprint and touching it, rests on it (lowest first, so a support's own shape is final).
// Rim slivers: a lifted object resting on nothing, smaller than an object it touches, whose
// points lie over that object's footprint and whose top is at that object's top (a piece of a
// container's rim) cannot stand by itself: it joins that object (a warning says so). An
// occluded object's visible top lies behind the front object's footprint and stays.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <optional>

#include "pipeline.h"

namespace octoclear::perception::detail {
namespace {

struct StackContext {
  const SegmentationInput& in;
  Shapes& sh;
  std::vector<double> z_low, z_top;
  std::vector<std::size_t> order;  // by z_low, lowest first

  const Vec3& pw(int k) const { return in.sp.PW[in.sp.cand[k]]; }
  double topOf(std::size_t b) const {
    const auto& ob = sh.objects[b];
    return ob.X_WO.translation().z() + 0.5 * ob.shape.height_m;
  }
  // How many of a subsample (every `stride`-th, `total` of them) of object a's points lie over
  // b's fitted footprint (grown by 2 cm).
  int overCount(std::size_t a, std::size_t b, std::size_t stride, int& total) const {
    const auto& ma = sh.members[a];
    const auto& ob = sh.objects[b];
    int over = 0;
    total = 0;
    for (std::size_t m = 0; m < ma.size(); m += stride, ++total) {
      const Vec3& p = pw(ma[m]);
      const Vec3 q = ob.X_WO.inverse() * Vec3(p.x(), p.y(), ob.X_WO.translation().z());
      const double grow = 0.02;
      const bool in_fp = ob.shape.type == world_model::ShapeType::Cylinder
                             ? Vec2(q.x(), q.y()).norm() <= ob.shape.radius_m + grow
                             : std::abs(q.x()) <= 0.5 * ob.shape.size_x_m + grow &&
                                   std::abs(q.y()) <= 0.5 * ob.shape.size_y_m + grow;
      over += in_fp ? 1 : 0;
    }
    return over;
  }
  // How many of a's points (every `step`-th, only those within 1 cm of its bottom when
  // `bottom_only`) lie within stack_contact_m of b's points, counting up to `enough`.
  int touching(std::size_t a, std::size_t b, std::size_t step, bool bottom_only, int enough) const {
    const auto& ma = sh.members[a];
    const auto& mb = sh.members[b];
    const std::size_t bstride = std::max<std::size_t>(1, mb.size() / 1500);
    const double c2 = in.cfg.stack_contact_m * in.cfg.stack_contact_m;
    int n = 0;
    for (std::size_t m = 0; m < ma.size() && n < enough; m += step) {
      const Vec3& p = pw(ma[m]);
      if (bottom_only && p.z() > z_low[a] + 0.01) continue;
      for (std::size_t q = 0; q < mb.size(); q += bstride)
        if ((pw(mb[q]) - p).squaredNorm() <= c2) {
          ++n;
          break;
        }
    }
    return n;
  }
  // Whether object `b` already rests, directly or through others, on object `a` (ids are
  // the indices here): `a` resting on `b` would close a cycle.
  bool restsOn(std::size_t b, std::size_t a) const {
    std::optional<int> s = sh.objects[b].support_id;
    for (std::size_t steps = 0; s && steps <= sh.objects.size(); ++steps) {
      if (static_cast<std::size_t>(*s) == a) return true;
      s = sh.objects[static_cast<std::size_t>(*s)].support_id;
    }
    return false;
  }
};

// The object `a` rests on, -1 when none.
int supportOf(const StackContext& ctx, std::size_t a) {
  const auto& cfg = ctx.in.cfg;
  const std::size_t stride = std::max<std::size_t>(1, ctx.sh.members[a].size() / 300);
  int best = -1;
  double best_gap = 1e9;
  for (std::size_t b = 0; b < ctx.sh.objects.size(); ++b) {
    if (b == a || ctx.restsOn(b, a)) continue;
    const double gap = ctx.z_low[a] - ctx.topOf(b);
    if (gap < -cfg.stack_top_tolerance_m || gap > 2 * cfg.stack_top_tolerance_m) continue;
    int total = 0;
    const int over = ctx.overCount(a, b, stride, total);
    if (over < 0.6 * total) continue;
    // Contact: some of its lowest points lie within stack_contact_m of the other's points.
    const int touching = ctx.touching(a, b, std::max<std::size_t>(1, stride / 3), true, 5);
    if (touching < 5 || std::abs(gap) >= best_gap) continue;
    best_gap = std::abs(gap);
    best = static_cast<int>(b);
  }
  return best;
}

void placeOnSupports(StackContext& ctx) {
  for (std::size_t a : ctx.order) {
    if (ctx.z_low[a] < ctx.in.cfg.stack_min_lift_m) continue;
    const int best = supportOf(ctx, a);
    if (best < 0) continue;
    auto& oa = ctx.sh.objects[a];
    const auto& ob = ctx.sh.objects[static_cast<std::size_t>(best)];
    const double base = ob.X_WO.translation().z() + 0.5 * ob.shape.height_m;
    const double top = ctx.z_top[a];
    if (top - base < 0.01) continue;  // nothing of it above the support's top
    oa.support_id = ob.id;
    oa.shape.height_m = top - base;
    Vec3 t = oa.X_WO.translation();
    t.z() = base + 0.5 * oa.shape.height_m;
    oa.X_WO.translation() = t;
  }
}

// For each object, the object its rim sliver joins (the end of the chain), -1 for none.
std::vector<int> rimSliverJoins(const StackContext& ctx) {
  const auto& cfg = ctx.in.cfg;
  const auto& objs = ctx.sh.objects;
  const std::size_t n_obj = objs.size();
  std::vector<int> joins(n_obj, -1);
  for (std::size_t a : ctx.order) {
    const auto& oa = objs[a];
    if (ctx.z_low[a] < cfg.stack_min_lift_m || oa.support_id) continue;
    bool carries = false;
    for (const auto& o : objs) carries = carries || o.support_id == oa.id;
    if (carries) continue;
    const auto& ma = ctx.sh.members[a];
    const std::size_t stride = std::max<std::size_t>(1, ma.size() / 300);
    int best = -1;
    int best_touch = 0;
    for (std::size_t b = 0; b < n_obj; ++b) {
      if (b == a || joins[b] >= 0 || ctx.sh.members[b].size() <= ma.size()) continue;
      if (std::abs(ctx.z_top[a] - ctx.topOf(b)) > cfg.stack_top_tolerance_m) continue;
      int total = 0;
      const int over = ctx.overCount(a, b, stride, total);
      if (over < 0.8 * total) continue;
      const int touching = ctx.touching(a, b, stride, false, std::numeric_limits<int>::max());
      if (touching < 5 || touching <= best_touch) continue;
      best_touch = touching;
      best = static_cast<int>(b);
    }
    if (best >= 0) joins[a] = best;
  }
  // A sliver may join an object that later joins a larger one: each joins the end of its
  // chain (sizes grow strictly along a chain, so it ends).
  for (std::size_t id = 0; id < n_obj; ++id)
    while (joins[id] >= 0 && joins[static_cast<std::size_t>(joins[id])] >= 0)
      joins[id] = joins[static_cast<std::size_t>(joins[id])];
  return joins;
}

// The joined slivers leave, the others keep their order (renumbered).
void applyJoins(StackContext& ctx, const std::vector<int>& joins) {
  Shapes& sh = ctx.sh;
  const std::size_t n_obj = sh.objects.size();
  std::vector<int> new_id(n_obj, -1);
  int next = 0;
  for (std::size_t id = 0; id < n_obj; ++id)
    if (joins[id] < 0) new_id[id] = next++;
  std::vector<std::vector<int>> kept;
  std::vector<world_model::MovableObject> kept_objects;
  for (std::size_t id = 0; id < n_obj; ++id) {
    if (joins[id] >= 0) continue;
    kept.push_back(std::move(sh.members[id]));
    world_model::MovableObject o = sh.objects[id];
    o.id = new_id[id];
    o.name = "object" + std::to_string(o.id);
    if (o.support_id) o.support_id = new_id[static_cast<std::size_t>(*o.support_id)];
    kept_objects.push_back(o);
  }
  for (std::size_t id = 0; id < n_obj; ++id) {
    if (joins[id] < 0) continue;
    const int into = new_id[static_cast<std::size_t>(joins[id])];
    auto& host = kept[static_cast<std::size_t>(into)];
    host.insert(host.end(), sh.members[id].begin(), sh.members[id].end());
    kept_objects[static_cast<std::size_t>(into)].point_count += static_cast<int>(sh.members[id].size());
    char line[200];
    std::snprintf(line, sizeof line,
                  "a segment of %zu points %.1f cm above the table, resting on nothing, at object %d's top and "
                  "over its footprint (a rim sliver), joined object %d",
                  sh.members[id].size(), 100.0 * ctx.z_low[id], into, into);
    sh.warnings.push_back(line);
  }
  std::vector<MergeReport> kept_reports;
  for (auto m : sh.suspected_merges)
    if (joins[static_cast<std::size_t>(m.object_id)] < 0) {
      m.object_id = new_id[static_cast<std::size_t>(m.object_id)];
      kept_reports.push_back(m);
    }
  sh.suspected_merges = kept_reports;
  sh.members = std::move(kept);
  sh.objects = std::move(kept_objects);
  for (std::size_t id = 0; id < sh.members.size(); ++id)
    for (int k : sh.members[id]) sh.labels[ctx.in.sp.cand[k]] = 2 + static_cast<int>(id);
}

}  // namespace

void resolveStacks(const SegmentationInput& in, Shapes& sh) {
  if (!(in.cfg.stack_min_lift_m > 0 && sh.members.size() > 1)) return;
  StackContext ctx{in, sh, {}, {}, {}};
  const std::size_t n_obj = sh.members.size();
  ctx.z_low.resize(n_obj);
  ctx.z_top.resize(n_obj);
  for (std::size_t id = 0; id < n_obj; ++id) {
    std::vector<double> z;
    z.reserve(sh.members[id].size());
    for (int k : sh.members[id]) z.push_back(ctx.pw(k).z());
    ctx.z_low[id] = percentile(z, 0.05);
    ctx.z_top[id] = sh.objects[id].shape.height_m;
  }
  ctx.order.resize(n_obj);
  std::iota(ctx.order.begin(), ctx.order.end(), 0);
  std::sort(ctx.order.begin(), ctx.order.end(),
            [&](std::size_t a, std::size_t b) { return ctx.z_low[a] < ctx.z_low[b]; });
  placeOnSupports(ctx);
  const std::vector<int> joins = rimSliverJoins(ctx);
  if (std::any_of(joins.begin(), joins.end(), [](int j) { return j >= 0; })) applyJoins(ctx, joins);
}

}  // namespace octoclear::perception::detail
