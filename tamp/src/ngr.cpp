#include "loop/ngr.h"

namespace octoclear::tamp::loop {

const SweptRegion& sweptOf(LoopState& s, int id) {
  StoredPath& p = s.paths.at(id);
  if (!p.swept) {
    SweptRegion r = SweptRegion::overTable(s.scene.table, s.cfg.ngr_resolution_m);
    r.addObject(s.scene.findObject(id)->shape, p.X_WO);
    s.motion.sweep(p.base, p.result.trajectory, std::nullopt, r);
    p.swept = std::move(r);
  }
  return *p.swept;
}

SweptRegion targetNgr(LoopState& s) {
  const int t = s.goal.target_id;
  if (s.paths.count(t) && samePose(s.paths.at(t).X_WO, s.world.X_WO.at(t))) return sweptOf(s, t);
  SweptRegion r = SweptRegion::overTable(s.scene.table, s.cfg.ngr_resolution_m);
  r.addObject(s.scene.findObject(t)->shape, s.world.X_WO.at(t));
  return r;
}

namespace {

/// Adds the spots whose objects blocked every put-down of `id` (LoopState::put_down_blocked_spots)
/// while `id` stands where it stood then.
void addPutDownBlockedSpots(LoopState& s, int id, SweptRegion& r) {
  const auto it = s.put_down_blocked_spots.find(id);
  if (it != s.put_down_blocked_spots.end() && s.world.X_WO.count(id) && samePose(it->second.first, s.world.X_WO.at(id)))
    r.unite(it->second.second);
}

}  // namespace

SweptRegion fullNgr(LoopState& s, int exclude_id) {
  SweptRegion r = targetNgr(s);
  for (int b : s.sym.obstacles) {
    if (b == exclude_id || !s.sym.location.count(b)) continue;
    if (s.paths.count(b) && samePose(s.paths.at(b).X_WO, s.world.X_WO.at(b))) {
      r.unite(sweptOf(s, b));
    } else {
      r.addObject(s.scene.findObject(b)->shape, s.world.X_WO.at(b));
    }
  }
  for (const auto& entry : s.put_down_blocked_spots)
    if (entry.first != exclude_id) addPutDownBlockedSpots(s, entry.first, r);
  return r;
}

SweptRegion targetAndWaitingNgr(LoopState& s, int id, const std::string& loc) {
  SweptRegion ngr = targetNgr(s);
  // isClearanceLocation(loc, id, tar): at loc, id no longer blocks tar, so tar's path (and
  // volume) is kept out too: an obstacle cleared for tar never goes back onto tar's path.
  for (const auto& [l, o, tar] : s.sym.clearance)
    if (l == loc && o == id && tar != s.goal.target_id && s.world.X_WO.count(tar)) {
      if (s.paths.count(tar) && samePose(s.paths.at(tar).X_WO, s.world.X_WO.at(tar))) ngr.unite(sweptOf(s, tar));
      else ngr.addObject(s.scene.findObject(tar)->shape, s.world.X_WO.at(tar));
      addPutDownBlockedSpots(s, tar, ngr);
    }
  return ngr;
}

}  // namespace octoclear::tamp::loop
