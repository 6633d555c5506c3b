#include "octoclear/world_model/scene.h"

#include <algorithm>
#include <cmath>

#include "octoclear/world_model/error.h"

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

ShapeType shapeTypeFromName(const std::string& name) {
  if (name == "cylinder") return ShapeType::Cylinder;
  if (name == "box") return ShapeType::Box;
  throw Error("unknown shape '" + name + "' (expected cylinder or box)");
}

std::string shapeTypeName(ShapeType type) { return type == ShapeType::Cylinder ? "cylinder" : "box"; }

std::string tableEdgeName(TableEdge edge) {
  switch (edge) {
    case TableEdge::MinusX: return "-x";
    case TableEdge::PlusX: return "+x";
    case TableEdge::MinusY: return "-y";
    case TableEdge::PlusY: return "+y";
  }
  return "?";
}

std::optional<TableEdge> tableEdgeFromName(const std::string& name) {
  for (TableEdge e : {TableEdge::MinusX, TableEdge::PlusX, TableEdge::MinusY, TableEdge::PlusY})
    if (tableEdgeName(e) == name) return e;
  return std::nullopt;
}

Vec2 tableEdgeOutward(TableEdge edge) {
  switch (edge) {
    case TableEdge::MinusX: return Vec2(-1.0, 0.0);
    case TableEdge::PlusX: return Vec2(1.0, 0.0);
    case TableEdge::MinusY: return Vec2(0.0, -1.0);
    case TableEdge::PlusY: return Vec2(0.0, 1.0);
  }
  return Vec2::Zero();
}

bool baseMayStandAt(const Table& table, TableEdge edge) {
  if (std::find(table.walls.begin(), table.walls.end(), edge) != table.walls.end()) return false;
  return table.base_edges.empty() ||
         std::find(table.base_edges.begin(), table.base_edges.end(), edge) != table.base_edges.end();
}

std::vector<WallBox> wallBoxes(const Table& table) {
  const double hx = 0.5 * table.length_m, hy = 0.5 * table.width_m, t = kWallThickness_m;
  const double zc = -table.height_m + 0.5 * kWallHeightAboveFloor_m;
  std::vector<WallBox> out;
  for (TableEdge e : table.walls) {
    WallBox w;
    w.edge = e;
    const Vec2 n = tableEdgeOutward(e);
    if (n.x() == 0.0) {  // along x
      w.center_W = Vec3(0.0, n.y() * (hy + 0.5 * t), zc);
      w.size_m = Vec3(table.length_m + 2.0 * kWallOverhang_m, t, kWallHeightAboveFloor_m);
    } else {
      w.center_W = Vec3(n.x() * (hx + 0.5 * t), 0.0, zc);
      w.size_m = Vec3(t, table.width_m + 2.0 * kWallOverhang_m, kWallHeightAboveFloor_m);
    }
    out.push_back(w);
  }
  return out;
}

}  // namespace octoclear::world_model
