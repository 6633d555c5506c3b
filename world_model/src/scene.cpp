#include "octoclear/world_model/scene.h"

#include <cmath>

namespace octoclear::world_model {

double Shape::footprintRadius() const {
  if (type == ShapeType::Cylinder) return radius_m;
  return 0.5 * std::hypot(size_x_m, size_y_m);
}

const MovableObject* Scene::findObject(int id) const {
  for (const auto& o : objects)
    if (o.id == id) return &o;
  return nullptr;
}

MovableObject* Scene::findObject(int id) {
  for (auto& o : objects)
    if (o.id == id) return &o;
  return nullptr;
}

}  // namespace octoclear::world_model
