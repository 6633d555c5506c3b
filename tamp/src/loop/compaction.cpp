#include "loop/compaction.h"

#include <cmath>

namespace octoclear::tamp::loop {
namespace {
double baseTrajectoryLength(const Pose2D& from, const BaseTrajectory& t) {
  double len = 0.0;
  Pose2D prev = from;
  for (const auto& p : t.waypoints) {
    len += std::hypot(p.x - prev.x, p.y - prev.y) + 0.3 * std::abs(wrapAngle(p.yaw - prev.yaw));
    prev = p;
  }
  return len;
}
}  // namespace

void compactBaseMoves(LoopState& s) {
  std::vector<PlanAction> out;
  WorldState before = s.res.initial;  // the world before the action being looked at
  for (std::size_t i = 0; i < s.res.actions.size();) {
    if (s.res.actions[i].kind != ActionKind::MoveBase) {
      before = s.res.actions[i].after;
      out.push_back(std::move(s.res.actions[i]));
      ++i;
      continue;
    }
    // s.res.actions[i, j): consecutive base moves, nothing but the base changing between them
    // (a later move with an arm motion of its own starts a new group).
    std::size_t j = i + 1;
    while (j < s.res.actions.size() && s.res.actions[j].kind == ActionKind::MoveBase &&
           s.res.actions[j].arm_trajectory.empty())
      ++j;
    PlanAction m = s.res.actions[j - 1];
    m.base_from = s.res.actions[i].base_from;
    m.args[0] = s.res.actions[i].args[0];
    m.arm_trajectory = s.res.actions[i].arm_trajectory;  // the arm moves first, then the base drives
    m.base_trajectory = {};
    for (std::size_t k = i; k < j; ++k)
      for (const auto& p : s.res.actions[k].base_trajectory.waypoints)
        if (m.base_trajectory.empty() || !(m.base_trajectory.waypoints.back() == p))
          m.base_trajectory.waypoints.push_back(p);
    const int folded = static_cast<int>(j - i);
    if (m.base_from == m.base_to && m.arm_trajectory.empty()) {
      // Back where it started (or never moved), the arm as it was: no base move at all.
      s.res.stats.base_moves_merged += folded;
    } else {
      if (m.base_from == m.base_to) m.base_trajectory = {};  // only the arm moves
      if (folded > 1 && s.cfg.replan_merged_base_moves && !(m.base_from == m.base_to)) {
        // A direct path is usually shorter than the detour through the intermediate goals.
        BaseMoveResult direct = s.motion.moveBase(before, m.base_to);
        const std::vector<double>& arm_end = m.arm_trajectory.empty() ? before.arm_q : m.arm_trajectory.waypoints.back();
        const std::vector<double>& direct_end = direct.arm_before.empty() ? before.arm_q : direct.arm_before.waypoints.back();
        if (direct.status == MotionStatus::Ok && !direct.trajectory.empty() && direct_end == arm_end &&
            s.baseConsistent(before, direct, m.base_to) &&
            baseTrajectoryLength(m.base_from, direct.trajectory) <
                baseTrajectoryLength(m.base_from, m.base_trajectory) - 1e-9) {
          m.arm_trajectory = std::move(direct.arm_before);
          m.base_trajectory = std::move(direct.trajectory);
        }
      }
      s.res.stats.base_moves_merged += folded - 1;
      before = m.after;
      out.push_back(std::move(m));
    }
    i = j;
  }
  s.res.actions = std::move(out);
}

}  // namespace octoclear::tamp::loop
