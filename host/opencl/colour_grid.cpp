// The slot layout of the colour passes: cells by key, points by (cell, index), blocks, colours.

#include "opencl/colour_grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "lidar_refine/error.hpp"

namespace lidar_refine::opencl {
namespace {

// A float hi/lo pair carrying `value` (hi + lo equals it to about 2^-48 relative).
std::pair<float, float> split(double value) {
    const auto hi = static_cast<float>(value);
    return {hi, static_cast<float>(value - static_cast<double>(hi))};
}

// The kept cells (every occupied cell and the ring around it) in key order, and the cell of a
// key. Where the grid has at most a cell a point (a city tile: tens of thousands of cells for a
// million points) a table over every key of the grid finds them without sorting the points'
// keys; otherwise the sorted keys and a binary search. Both give the same cells in the same
// order.
class KeptCells {
  public:
    KeptCells(const std::vector<std::int64_t>& point_keys, std::int64_t columns, std::int64_t rows,
              int ring)
        : total_(columns * rows) {
        if (static_cast<double>(columns) * static_cast<double>(rows) <=
            static_cast<double>(std::max<std::size_t>(point_keys.size(), 1024))) {
            build_dense(point_keys, columns, ring);
        } else {
            build_sparse(point_keys, columns, ring);
        }
    }

    const std::vector<std::int64_t>& keys() const { return keys_; }

    /// The cell of `key`, -1 where the grid keeps none.
    cl_int cell_of(std::int64_t key) const {
        if (!table_.empty()) {
            return key >= 0 && key < total_ ? table_[static_cast<std::size_t>(key)] : -1;
        }
        const auto found = std::lower_bound(keys_.begin(), keys_.end(), key);
        return found != keys_.end() && *found == key ? static_cast<cl_int>(found - keys_.begin())
                                                     : -1;
    }

  private:
    void build_dense(const std::vector<std::int64_t>& point_keys, std::int64_t columns, int ring) {
        const auto total = static_cast<std::size_t>(total_);
        std::vector<std::uint8_t> occupied(total, 0);
        for (const std::int64_t key : point_keys) occupied[static_cast<std::size_t>(key)] = 1;
        // Marked 0 while kept, then numbered in key order. The grid's margins keep every ring
        // cell inside it.
        table_.assign(total, -1);
        for (std::size_t key = 0; key < total; ++key) {
            if (occupied[key] == 0) continue;
            for (int dy = -ring; dy <= ring; ++dy) {
                for (int dx = -ring; dx <= ring; ++dx) {
                    table_[static_cast<std::size_t>(static_cast<std::int64_t>(key) + dy * columns +
                                                    dx)] = 0;
                }
            }
        }
        for (std::size_t key = 0; key < total; ++key) {
            if (table_[key] < 0) continue;
            table_[key] = static_cast<cl_int>(keys_.size());
            keys_.push_back(static_cast<std::int64_t>(key));
        }
    }

    void build_sparse(const std::vector<std::int64_t>& point_keys, std::int64_t columns, int ring) {
        std::vector<std::int64_t> occupied = point_keys;
        std::sort(occupied.begin(), occupied.end());
        occupied.erase(std::unique(occupied.begin(), occupied.end()), occupied.end());
        keys_.reserve(occupied.size() * 4);
        for (const std::int64_t key : occupied) {
            for (int dy = -ring; dy <= ring; ++dy) {
                for (int dx = -ring; dx <= ring; ++dx) keys_.push_back(key + dy * columns + dx);
            }
        }
        std::sort(keys_.begin(), keys_.end());
        keys_.erase(std::unique(keys_.begin(), keys_.end()), keys_.end());
    }

    std::int64_t total_ = 0;
    std::vector<std::int64_t> keys_;
    std::vector<cl_int> table_;  // per key of the grid: its cell or -1; empty when sparse
};

}  // namespace

ColourGrid::ColourGrid(const std::vector<Eigen::Vector3d>& points, double width,
                       const ColourGridRoom& room) {
    if (!(width > 0.0) || !std::isfinite(width)) {
        throw InvalidParameter("colour grid: cell width " + std::to_string(width));
    }
    if (points.size() >= static_cast<std::size_t>(std::numeric_limits<cl_int>::max() / 4)) {
        throw InvalidParameter("colour grid: " + std::to_string(points.size()) +
                               " points are more than the engine's 32-bit slots hold");
    }
    double min_x = std::numeric_limits<double>::infinity(), min_y = min_x;
    double max_x = -min_x, max_y = -min_x;
    for (const Eigen::Vector3d& p : points) {
        min_x = std::min(min_x, p.x());
        min_y = std::min(min_y, p.y());
        max_x = std::max(max_x, p.x());
        max_y = std::max(max_y, p.y());
    }
    if (points.empty()) min_x = min_y = max_x = max_y = 0.0;
    // The origin lies at least ring + 1 cells below the points, so that every kept cell has
    // non-negative coordinates, and on a multiple of 3 cells, so that a cell's colour does not
    // depend on the ring.
    const double period = 3.0 * width;
    const double margin = std::ceil((room.ring + 1) / 3.0) + 1.0;
    const double origin_x = (std::floor(min_x / period) - margin) * period;
    const double origin_y = (std::floor(min_y / period) - margin) * period;
    // The origin's cell in a grid anchored at x = y = 0: cells keep these coordinates whatever
    // the room.
    const auto origin_column = 3 * static_cast<std::int64_t>(std::floor(min_x / period) - margin);
    const auto origin_row = 3 * static_cast<std::int64_t>(std::floor(min_y / period) - margin);
    const auto columns =
        static_cast<std::int64_t>(std::floor((max_x - origin_x) / width)) + room.ring + 2;
    const auto rows =
        static_cast<std::int64_t>(std::floor((max_y - origin_y) / width)) + room.ring + 2;
    if (static_cast<double>(columns) * static_cast<double>(rows) > 9e18) {
        throw InvalidParameter("colour grid: the cloud spans too many cells of " +
                               std::to_string(width) + " m");
    }
    auto key_of = [&](const Eigen::Vector3d& p) {
        const auto column = static_cast<std::int64_t>(std::floor((p.x() - origin_x) / width));
        const auto row = static_cast<std::int64_t>(std::floor((p.y() - origin_y) / width));
        return row * columns + column;
    };
    std::vector<std::int64_t> point_keys(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) point_keys[i] = key_of(points[i]);

    const KeptCells kept(point_keys, columns, rows, room.ring);
    const std::vector<std::int64_t>& keys = kept.keys();
    if (keys.size() >= static_cast<std::size_t>(std::numeric_limits<cl_int>::max() / 9)) {
        throw InvalidParameter("colour grid: too many cells");
    }
    auto cell_of = [&](std::int64_t key) { return kept.cell_of(key); };

    const std::size_t cells = keys.size();
    std::vector<cl_int> point_cell(points.size());
    count_.assign(cells, 0);
    for (std::size_t i = 0; i < points.size(); ++i) {
        point_cell[i] = cell_of(point_keys[i]);
        ++count_[static_cast<std::size_t>(point_cell[i])];
    }
    start_.resize(cells);
    capacity_.resize(cells);
    std::size_t next = 0;
    for (std::size_t c = 0; c < cells; ++c) {
        const double extra = std::ceil(room.per_point * count_[c]);
        int room_c = std::max(room.per_cell, static_cast<int>(extra));
        const CellPlace place{keys[c] % columns + origin_column, keys[c] / columns + origin_row};
        const auto grown = room.grown.find(place);
        if (grown != room.grown.end()) room_c += grown->second;
        places_.push_back(place);
        capacity_[c] = count_[c] + room_c;
        start_[c] = static_cast<cl_int>(next);
        next += static_cast<std::size_t>(capacity_[c]);
        if (next >= static_cast<std::size_t>(std::numeric_limits<cl_int>::max() / 8)) {
            throw InvalidParameter("colour grid: more slots than the engine's 32-bit ids hold");
        }
    }
    slot_count_ = next;
    // Points by (cell, index): a cell's points in cloud order.
    slot_of_point_.resize(points.size());
    std::vector<cl_int> filled(cells, 0);
    for (std::size_t i = 0; i < points.size(); ++i) {
        const auto c = static_cast<std::size_t>(point_cell[i]);
        slot_of_point_[i] = static_cast<std::uint32_t>(start_[c] + filled[c]++);
    }

    block_.resize(9 * cells);
    corner_.resize(4 * cells);
    std::array<std::vector<cl_int>, kColours> by_colour;
    for (std::size_t c = 0; c < cells; ++c) {
        const std::int64_t key = keys[c];
        for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
                block_[9 * c + 3 * (dy + 1) + dx + 1] = cell_of(key + dy * columns + dx);
            }
        }
        const std::int64_t column = key % columns, row = key / columns;
        const auto [x_hi, x_lo] = split(origin_x + static_cast<double>(column) * width);
        const auto [y_hi, y_lo] = split(origin_y + static_cast<double>(row) * width);
        corner_[4 * c] = x_hi;
        corner_[4 * c + 1] = x_lo;
        corner_[4 * c + 2] = y_hi;
        corner_[4 * c + 3] = y_lo;
        by_colour[static_cast<std::size_t>(column % 3 + 3 * (row % 3))].push_back(
            static_cast<cl_int>(c));
    }
    for (int colour = 0; colour < kColours; ++colour) {
        colour_offsets_[colour] = colour_cells_.size();
        colour_cells_.insert(colour_cells_.end(), by_colour[colour].begin(),
                             by_colour[colour].end());
    }
    colour_offsets_[kColours] = colour_cells_.size();
}

}  // namespace lidar_refine::opencl
