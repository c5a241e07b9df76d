#include "tiles/tile_grid.hpp"

#include <algorithm>
#include <cmath>

#include "lidar_refine/error.hpp"
#include "tiles/tile_manifest.hpp"

namespace lidar_refine::tiles {

double TileBox::inside_distance(double x, double y) const {
    return std::min({x - min.x(), max.x() - x, y - min.y(), max.y() - y});
}

TileGrid::TileGrid(double size, double halo, Eigen::Vector2d origin)
    : size_(size), halo_(halo), origin_(std::move(origin)) {
    if (!(size > 0.0) || !std::isfinite(size)) {
        throw InvalidParameter("tile: --size " + exact_number(size) +
                               " m is not a positive length");
    }
    if (!(halo >= 0.0) || halo > size) {
        throw InvalidParameter("tile: --halo " + exact_number(halo) +
                               " m must lie in [0, --size] (" + exact_number(size) + " m)");
    }
    if (!origin_.allFinite()) throw InvalidParameter("tile: the grid origin is not finite");
}

TileKey TileGrid::core_tile(double x, double y) const {
    return {static_cast<std::int64_t>(std::floor((x - origin_.x()) / size_)),
            static_cast<std::int64_t>(std::floor((y - origin_.y()) / size_))};
}

TileBox TileGrid::core(const TileKey& key) const {
    TileBox box;
    box.min = origin_ + Eigen::Vector2d(static_cast<double>(key.column) * size_,
                                        static_cast<double>(key.row) * size_);
    box.max = origin_ + Eigen::Vector2d(static_cast<double>(key.column + 1) * size_,
                                        static_cast<double>(key.row + 1) * size_);
    return box;
}

TileBox TileGrid::extended(const TileKey& key) const {
    TileBox box = core(key);
    box.min.array() -= halo_;
    box.max.array() += halo_;
    return box;
}

void TileGrid::halo_tiles(double x, double y, std::vector<TileKey>& out) const {
    out.clear();
    if (halo_ <= 0.0) return;
    const TileKey home = core_tile(x, y);
    for (std::int64_t dr = -1; dr <= 1; ++dr) {
        for (std::int64_t dc = -1; dc <= 1; ++dc) {
            if (dc == 0 && dr == 0) continue;
            const TileKey key{home.column + dc, home.row + dr};
            if (extended(key).contains(x, y)) out.push_back(key);
        }
    }
}

std::string tile_name(const TileKey& key) {
    const auto number = [](std::int64_t v) {
        return v < 0 ? "m" + std::to_string(-v) : std::to_string(v);
    };
    return "tile_" + number(key.column) + "_" + number(key.row);
}

}  // namespace lidar_refine::tiles
