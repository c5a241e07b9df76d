#include "neighbours/grid_index.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "lidar_refine/error.hpp"

namespace lidar_refine {
namespace {

// Cells a little wider than the largest radius: a neighbour within the radius then lies at most
// one cell away even after the rounding of (x - min_x) / cell_size.
constexpr double kCellWidening = 1.0 + 1e-9;
constexpr double kMaxCells = 4.0e18;  // keys below 2^62

struct Extent {
    double min_x, min_y, max_x, max_y;
};

Extent extent_of(const std::vector<Eigen::Vector3d>& points) {
    Extent e{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
             -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
    for (const Eigen::Vector3d& p : points) {
        e.min_x = std::min(e.min_x, p.x());
        e.min_y = std::min(e.min_y, p.y());
        e.max_x = std::max(e.max_x, p.x());
        e.max_y = std::max(e.max_y, p.y());
    }
    return e;
}

double cell_size_for(double max_radius) {
    return max_radius * kCellWidening + std::numeric_limits<double>::min();
}

// Whether the cell keys of extent `e` at cells `cell` wide fit below 2^62.
bool extent_fits(const Extent& e, double cell) {
    const double columns = std::floor((e.max_x - e.min_x) / cell) + 3.0;
    const double rows = std::floor((e.max_y - e.min_y) / cell) + 3.0;
    return std::isfinite(columns) && std::isfinite(rows) && columns * rows < kMaxCells;
}

}  // namespace

bool GridIndex::fits(const std::vector<Eigen::Vector3d>& points, double max_radius) {
    if (points.empty()) return true;
    if (!(max_radius > 0.0) || !std::isfinite(max_radius)) return false;
    return extent_fits(extent_of(points), cell_size_for(max_radius));
}

GridIndex::GridIndex(const std::vector<Eigen::Vector3d>& points, double max_radius) {
    for (const Eigen::Vector3d& p : points) {
        if (!p.allFinite()) throw InputError("neighbours: point coordinates must be finite");
    }
    if (!(max_radius > 0.0) || !std::isfinite(max_radius)) {
        throw InvalidParameter("neighbours: grid radius must be finite and > 0 (got " +
                               std::to_string(max_radius) + ")");
    }
    if (points.size() > std::numeric_limits<std::uint32_t>::max()) {
        throw InputError("neighbours: too many points for 32-bit indices");
    }
    cell_size_ = cell_size_for(max_radius);
    const std::size_t n = points.size();
    if (n == 0) {
        starts_.assign(1, 0);
        return;
    }
    const Extent e = extent_of(points);
    if (!extent_fits(e, cell_size_)) {
        throw InvalidParameter("neighbours: the points span too many grid cells for radius " +
                               std::to_string(max_radius));
    }
    // A margin of one cell on the low side keeps every query's x - 1 and y - 1 cells >= 0.
    min_x_ = e.min_x - cell_size_;
    min_y_ = e.min_y - cell_size_;
    columns_ = static_cast<std::int64_t>(std::floor((e.max_x - min_x_) / cell_size_)) + 2;
    rows_ = static_cast<std::int64_t>(std::floor((e.max_y - min_y_) / cell_size_)) + 2;

    std::vector<std::int64_t> key(n);
    for (std::size_t i = 0; i < n; ++i) {
        key[i] = cell_y(points[i].y()) * columns_ + cell_x(points[i].x());
    }
    index_of_.resize(n);
    std::iota(index_of_.begin(), index_of_.end(), 0u);
    // By cell, then by index: the order inside a cell never depends on anything but the input.
    std::sort(index_of_.begin(), index_of_.end(), [&](std::uint32_t a, std::uint32_t b) {
        return key[a] < key[b] || (key[a] == key[b] && a < b);
    });
    sorted_.resize(n);
    for (std::size_t s = 0; s < n; ++s) {
        sorted_[s] = points[index_of_[s]];
        const std::int64_t k = key[index_of_[s]];
        if (keys_.empty() || keys_.back() != k) {
            keys_.push_back(k);
            starts_.push_back(static_cast<std::uint32_t>(s));
        }
    }
    starts_.push_back(static_cast<std::uint32_t>(n));
}

std::int64_t GridIndex::cell_x(double x) const {
    return static_cast<std::int64_t>(std::floor((x - min_x_) / cell_size_));
}

std::int64_t GridIndex::cell_y(double y) const {
    return static_cast<std::int64_t>(std::floor((y - min_y_) / cell_size_));
}

void GridIndex::radius_search(const Eigen::Vector3d& query, double radius,
                              std::vector<Neighbour>& out) const {
    out.clear();
    if (!(radius >= 0.0) || keys_.empty()) return;
    if (radius > cell_size_) {
        throw InvalidParameter("neighbours: grid query radius " + std::to_string(radius) +
                               " exceeds the grid's cells");
    }
    const double radius_sq = radius * radius;
    // A query more than a cell beyond the points has no neighbours (and its cell number might
    // not fit an integer).
    const double fx = std::floor((query.x() - min_x_) / cell_size_);
    const double fy = std::floor((query.y() - min_y_) / cell_size_);
    if (!(fx >= -1.0 && fx <= static_cast<double>(columns_) && fy >= -1.0 &&
          fy <= static_cast<double>(rows_))) {
        return;
    }
    const auto qx = static_cast<std::int64_t>(fx);
    const auto qy = static_cast<std::int64_t>(fy);
    // Clamped to the grid's columns so that a query beyond the points never reads another row.
    const std::int64_t x0 = std::max<std::int64_t>(qx - 1, 0);
    const std::int64_t x1 = std::min<std::int64_t>(qx + 1, columns_ - 1);
    if (x0 > x1) return;
    for (std::int64_t y = qy - 1; y <= qy + 1; ++y) {
        // The (up to) three cells of a grid row are consecutive keys.
        const std::int64_t first = y * columns_ + x0;
        const std::int64_t last = y * columns_ + x1;
        auto cell = std::lower_bound(keys_.begin(), keys_.end(), first);
        for (; cell != keys_.end() && *cell <= last; ++cell) {
            const auto c = static_cast<std::size_t>(cell - keys_.begin());
            for (std::uint32_t s = starts_[c]; s < starts_[c + 1]; ++s) {
                const Eigen::Vector3d& p = sorted_[s];
                // nanoflann's L2 metric: differences query - point, summed x, y, z in order.
                double distance_sq = 0.0;
                const double dx = query.x() - p.x();
                distance_sq += dx * dx;
                const double dy = query.y() - p.y();
                distance_sq += dy * dy;
                const double dz = query.z() - p.z();
                distance_sq += dz * dz;
                if (distance_sq <= radius_sq) out.push_back({index_of_[s], distance_sq});
            }
        }
    }
    std::sort(out.begin(), out.end(), NeighbourOrder{});
}

}  // namespace lidar_refine
