#pragma once
/// SweptRegion: the part of the space above the table that a motion sweeps, kept as a top-view
/// grid whose every cell stores the lowest height (z in W, metres above the table top) that
/// the swept geometry reaches over that cell. For objects standing upright on the table
/// (occupying z in [0, height]) this is exact: an object intersects the swept volume iff one
/// of the cells under its footprint has a lowest height below the object's top. The Negative
/// Goal Region (NGR) is a union of these plus the object volumes.
#include <cstddef>
#include <limits>
#include <vector>

#include "octoclear/tamp/footprint.h"
#include "octoclear/world_model/geometry.h"
#include "octoclear/world_model/scene.h"

namespace octoclear::tamp {

/// A top-view grid of the lowest swept height per cell (see the file comment). Only the
/// rectangle of cells that something was added to is stored, so memory and time follow what
/// the motions reach, not the size of the table.
class SweptRegion {
 public:
  SweptRegion() = default;
  /// An empty region over [min_W, max_W] with square cells of `resolution_m` (> 0).
  /// Throws octoclear::Error on a non-positive resolution or empty bounds.
  SweptRegion(const Vec2& min_W, const Vec2& max_W, double resolution_m);
  /// An empty region covering the table's support region plus `border_m` on every side.
  static SweptRegion overTable(const world_model::Table& table, double resolution_m = 0.01,
                               double border_m = 0.1);

  double resolutionM() const { return resolution_m_; }
  int cols() const { return nx_; }
  int rows() const { return ny_; }
  const Vec2& minW() const { return min_W_; }
  /// Lowest swept height of cell (ix, iy); +infinity when nothing passes over it.
  double lowestZ(int ix, int iy) const {
    const int x = ix - bx0_, y = iy - by0_;
    if (x < 0 || y < 0 || x >= bw_ || y >= bh_) return std::numeric_limits<double>::infinity();
    return cells_[static_cast<std::size_t>(y) * bw_ + x];
  }
  /// The cells something may pass over: [x_begin, x_end) x [y_begin, y_end) (empty ranges
  /// when nothing was added); lowestZ is +infinity everywhere else.
  void storedCells(int& x_begin, int& y_begin, int& x_end, int& y_end) const {
    x_begin = bx0_;
    y_begin = by0_;
    x_end = bx0_ + bw_;
    y_end = by0_ + bh_;
  }
  /// Centre of cell (ix, iy) in W.
  Vec2 cellCentre(int ix, int iy) const;
  /// Number of cells something passes over.
  std::size_t occupiedCells() const;
  bool empty() const { return occupiedCells() == 0; }

  /// Marks every cell within `radius_m` of (x, y) as reached down to `z_low_m`.
  void addDisc(const Vec2& centre_W, double radius_m, double z_low_m);
  /// Marks every cell under the footprint (inflated by inflate_m) as reached down to z_low_m.
  void addFootprint(const Footprint& f, double z_low_m, double inflate_m = 0.0);
  /// Adds an upright object's own volume (down to the table top).
  void addObject(const world_model::Shape& shape, const Pose& X_WO);
  /// Union with another region of the same grid. Throws octoclear::Error when grids differ.
  void unite(const SweptRegion& other);
  /// True when an upright object of `shape` standing at X_WO (on the table) intersects the
  /// region, its footprint inflated by `inflate_m`.
  bool intersects(const world_model::Shape& shape, const Pose& X_WO, double inflate_m = 0.0) const;

 private:
  /// Grows the stored rectangle to hold cells [x0, x1] x [y0, y1] (inside the grid).
  void cover(int x0, int y0, int x1, int y1);
  double& cell(int ix, int iy) { return cells_[static_cast<std::size_t>(iy - by0_) * bw_ + (ix - bx0_)]; }

  Vec2 min_W_ = Vec2::Zero();
  double resolution_m_ = 0.01;
  int nx_ = 0, ny_ = 0;            // the grid: 0 for a default-constructed region
  int bx0_ = 0, by0_ = 0;          // the stored rectangle's first cell
  int bw_ = 0, bh_ = 0;            // and its size in cells (0: nothing stored)
  std::vector<double> cells_;      // bw_ x bh_, row-major
};

}  // namespace octoclear::tamp
