#pragma once
// The square tiles of `lidar-refine tile`: a grid anchored at a fixed origin (0, 0 of the
// coordinate system unless given), so that the same survey tiled twice, or two neighbouring
// inputs tiled apart, share tile edges. A point belongs to the core of exactly one tile (cores
// are half-open: [x0, x0 + size) x [y0, y0 + size)) and to the halo of every other tile whose core
// lies within `halo` of it in x and y.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace lidar_refine::tiles {

/// Column and row of a tile: its core is [origin + column * size, ... + size) in x, rows in y.
struct TileKey {
    std::int64_t column = 0;
    std::int64_t row = 0;

    bool operator==(const TileKey& other) const {
        return column == other.column && row == other.row;
    }
    /// Row-major order (south to north, then west to east): the order tiles are listed and
    /// merged in.
    bool operator<(const TileKey& other) const {
        return row != other.row ? row < other.row : column < other.column;
    }
};

/// An x-y rectangle [min, max).
struct TileBox {
    Eigen::Vector2d min = Eigen::Vector2d::Zero();
    Eigen::Vector2d max = Eigen::Vector2d::Zero();

    bool contains(double x, double y) const {
        return x >= min.x() && x < max.x() && y >= min.y() && y < max.y();
    }
    /// Distance from (x, y), inside, to the nearest edge.
    double inside_distance(double x, double y) const;
};

class TileGrid {
  public:
    /// `size` > 0 and 0 <= `halo` <= `size` (checked: InvalidParameter).
    TileGrid(double size, double halo, Eigen::Vector2d origin = Eigen::Vector2d::Zero());

    double size() const { return size_; }
    double halo() const { return halo_; }
    const Eigen::Vector2d& origin() const { return origin_; }

    /// The tile whose core holds (x, y).
    TileKey core_tile(double x, double y) const;
    TileBox core(const TileKey& key) const;
    /// The core widened by the halo on every side.
    TileBox extended(const TileKey& key) const;
    /// The tiles other than core_tile(x, y) whose extended box holds (x, y), in TileKey order
    /// (at most 3: the point's neighbours across the nearest edges and corner).
    void halo_tiles(double x, double y, std::vector<TileKey>& out) const;

  private:
    double size_;
    double halo_;
    Eigen::Vector2d origin_;
};

/// "tile_<column>_<row>" with negative numbers as "m<n>": a file name on every system.
std::string tile_name(const TileKey& key);

}  // namespace lidar_refine::tiles
