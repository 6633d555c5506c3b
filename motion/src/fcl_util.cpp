#include "fcl_util.h"

namespace octoclear::motion::detail {

std::vector<std::pair<int, int>> touchingLinkPairs(const RobotModel& robot, const std::vector<Pose>& X) {
  std::vector<std::pair<int, int>> out;
  const auto& links = robot.links();
  std::vector<std::vector<Prim>> prims(links.size());
  for (size_t l = 0; l < links.size(); ++l)
    for (const auto& c : links[l].collision) prims[l].push_back(makePrim(c, 0.0));
  for (size_t a = 0; a < links.size(); ++a)
    for (size_t b = a + 1; b < links.size(); ++b) {
      bool touch = false;
      for (size_t i = 0; i < prims[a].size() && !touch; ++i)
        for (size_t k = 0; k < prims[b].size() && !touch; ++k) {
          const Pose Xa = X[a] * links[a].collision[i].X_LG, Xb = X[b] * links[b].collision[k].X_LG;
          if (aabbOf(prims[a][i], Xa).overlaps(aabbOf(prims[b][k], Xb)))
            touch = collideGeom(prims[a][i].geom.get(), Xa, prims[b][k].geom.get(), Xb);
        }
      if (touch) out.emplace_back(static_cast<int>(a), static_cast<int>(b));
    }
  return out;
}

}  // namespace octoclear::motion::detail
