#include "octoclear/tamp/pose_generation.h"

#include <algorithm>
#include <cmath>

#include "octoclear/tamp/footprint.h"
#include "octoclear/world_model/error.h"

namespace octoclear::tamp {

std::vector<Vec2> placementGrid(const world_model::Table& table, int rows, int cols, double margin_m) {
  if (rows < 1 || cols < 1)
    throw Error("placementGrid: rows and cols must be >= 1, got " + std::to_string(rows) + " x " +
                std::to_string(cols));
  Vec2 lo, hi;
  supportBounds(table, lo, hi);
  lo += Vec2(margin_m, margin_m);
  hi -= Vec2(margin_m, margin_m);
  std::vector<Vec2> pts;
  if (hi.x() < lo.x() || hi.y() < lo.y()) return pts;
  for (int i = 0; i <= rows; ++i)
    for (int j = 0; j <= cols; ++j) {
      const Vec2 p(lo.x() + (hi.x() - lo.x()) * j / cols, lo.y() + (hi.y() - lo.y()) * i / rows);
      if (pointOnSupport(table, p, margin_m - 1e-9)) pts.push_back(p);
    }
  return pts;
}

bool placementFree(const world_model::Scene& scene, const WorldState& state, int id,
                   const Pose& X_WO, double margin_m, double gap_m) {
  const auto* obj = scene.findObject(id);
  if (!obj) throw Error("placementFree: unknown object id " + std::to_string(id));
  const Footprint f = footprintOf(obj->shape, X_WO);
  if (!footprintOnSupport(scene.table, f, margin_m)) return false;
  for (const auto& [oid, X] : state.X_WO) {
    if (oid == id) continue;
    if (state.held_id && *state.held_id == oid) continue;
    const auto* other = scene.findObject(oid);
    if (!other) continue;
    if (footprintsOverlap(f, footprintOf(other->shape, X), gap_m)) return false;
  }
  return true;
}

std::vector<Pose2D> basePosesFor(const world_model::Table& table, const Pose2D& home,
                                 const Vec2& p, const MotionInterface& motion) {
  const double hx = 0.5 * table.length_m, hy = 0.5 * table.width_m;
  const double standoff = std::max(0.05, std::max(std::abs(home.y) - hy, std::abs(home.x) - hx));
  struct Side {
    double dist;
    Pose2D base;
  };
  std::vector<Side> sides;
  auto open = [&](world_model::TableEdge e) {  // no wall at the edge
    return std::find(table.walls.begin(), table.walls.end(), e) == table.walls.end();
  };
  // Where the base may stand: an open edge that the scene lets the robot work from
  // (Table::base_edges; every open edge when it lists none).
  auto standable = [&](world_model::TableEdge e) { return world_model::baseMayStandAt(table, e); };
  using world_model::TableEdge;
  // Along an edge the base keeps the standoff from a wall at the edge's end too (a base at the
  // end of the counter, next to the wall behind it, would stand in the wall).
  auto along = [](double v, double lo, double hi) { return lo <= hi ? std::clamp(v, lo, hi) : 0.5 * (lo + hi); };
  const double cx = along(p.x(), open(TableEdge::MinusX) ? -hx : -hx + standoff, open(TableEdge::PlusX) ? hx : hx - standoff);
  const double cy = along(p.y(), open(TableEdge::MinusY) ? -hy : -hy + standoff, open(TableEdge::PlusY) ? hy : hy - standoff);
  if (standable(TableEdge::MinusY)) sides.push_back({p.y() + hy, {cx, -hy - standoff, M_PI / 2}});
  if (standable(TableEdge::PlusY)) sides.push_back({hy - p.y(), {cx, hy + standoff, -M_PI / 2}});
  if (standable(TableEdge::MinusX)) sides.push_back({p.x() + hx, {-hx - standoff, cy, 0.0}});
  if (standable(TableEdge::PlusX)) sides.push_back({hx - p.x(), {hx + standoff, cy, M_PI}});
  std::stable_sort(sides.begin(), sides.end(), [](const Side& a, const Side& b) { return a.dist < b.dist; });
  std::vector<Pose2D> out;
  for (const auto& s : sides)
    if (motion.inWorkspace(s.base, Vec3(p.x(), p.y(), 0.05))) out.push_back(s.base);
  return out;
}

std::vector<PutDownCandidate> putDownCandidates(const world_model::Scene& scene,
                                                const WorldState& state, int id,
                                                const Pose2D& home, const MotionInterface& motion,
                                                const CandidateQuery& q,
                                                std::vector<Vec2>* considered) {
  const auto* obj = scene.findObject(id);
  if (!obj) throw Error("putDownCandidates: unknown object id " + std::to_string(id));
  const double yaw = yawOf(state.X_WO.at(id));
  const double z = 0.5 * obj->shape.height_m;
  const double edge_margin = 0.005;
  std::vector<PutDownCandidate> out;
  // The priority order visits workspace ∩ table, then table \ workspace; the random order
  // (srivastava) draws from the whole table at once.
  const int regions = q.random_order ? 1 : 2;
  for (int region = 0; region < regions; ++region) {
    std::vector<Vec2> seen;
    // Roomy candidates (no neighbour within q.roomy_gap_m, room for the gripper's fingers and
    // palm) first, each group in grid-level then priority order; refinement goes on until
    // enough roomy ones are found or the finest grid is done.
    std::vector<PutDownCandidate> roomy, cramped;
    for (int level = 0; level <= q.max_refinements && roomy.size() < q.max_candidates; ++level) {
      const int f = 1 << level;
      std::vector<std::pair<double, PutDownCandidate>> level_pts;
      for (const Vec2& p : placementGrid(scene.table, q.rows * f, q.cols * f, q.margin_m)) {
        bool dup = false;
        for (const auto& s : seen)
          if ((s - p).norm() < 1e-9) dup = true;
        if (dup) continue;
        seen.push_back(p);
        const Vec3 p3(p.x(), p.y(), z);
        const bool in_ws = motion.inWorkspace(home, p3);
        if (!q.random_order && (region == 0) != in_ws) continue;
        const Pose X = poseFromXYZYaw(p.x(), p.y(), z, yaw);
        if (considered) considered->push_back(p);
        if (!placementFree(scene, state, id, X, edge_margin, q.gap_m)) continue;
        if (q.ngr && q.ngr->intersects(obj->shape, X, q.ngr_inflate_m)) continue;
        PutDownCandidate c;
        c.X_WO = X;
        c.grid_level = level;
        c.needs_base_move = !in_ws;
        // The random order (srivastava: "a random free placement location") draws from every
        // free spot alike; grouping roomy ones first would confine its draw to a few.
        c.roomy = q.random_order || q.roomy_gap_m <= q.gap_m ||
                  placementFree(scene, state, id, X, edge_margin, q.roomy_gap_m);
        if (in_ws) {
          c.base = home;
        } else {
          const auto bases = basePosesFor(scene.table, home, p, motion);
          if (bases.empty()) continue;
          c.base = bases.front();
        }
        const double d = std::hypot(p.x() - home.x, p.y() - home.y);
        level_pts.emplace_back(region == 0 ? -d : d, c);
      }
      if (q.random_order && q.rng) {
        std::shuffle(level_pts.begin(), level_pts.end(), *q.rng);
      } else {
        std::stable_sort(level_pts.begin(), level_pts.end(),
                         [](const auto& a, const auto& b) { return a.first < b.first; });
      }
      for (auto& [key, c] : level_pts) (c.roomy ? roomy : cramped).push_back(c);
    }
    std::size_t found = 0;
    for (const auto* group : {&roomy, &cramped})
      for (const auto& c : *group) {
        if (found >= q.max_candidates) break;
        out.push_back(c);
        ++found;
      }
  }
  return out;
}

std::vector<Pose2D> graspBaseCandidates(const world_model::Table& table, const Pose2D& home,
                                        const Vec3& p, const MotionInterface& motion) {
  std::vector<Pose2D> c;
  if (motion.inWorkspace(home, p)) c.push_back(home);
  std::vector<Pose2D> others;
  for (const auto& b : basePosesFor(table, home, p.head<2>(), motion)) {
    if (b == home) continue;
    if (std::abs(wrapAngle(b.yaw - home.yaw)) < 1e-6) c.push_back(b);
    else others.push_back(b);
  }
  c.insert(c.end(), others.begin(), others.end());
  if (c.empty()) c.push_back(home);
  return c;
}

}  // namespace octoclear::tamp
