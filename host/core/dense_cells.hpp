#pragma once
/// @file dense_cells.hpp
/// When a grid over the points may keep a table of every cell.

#include <algorithm>
#include <cstddef>

namespace lidar_refine {

/// Whether a table with an entry for each of `cells` grid cells is worth it for `points`
/// points: at most 4 cells a point (4 bytes of index or 1 byte of flag each, against sorting the
/// points' cell keys), or any grid of up to 65,536 cells. The spacing estimate and GridIndex
/// share the rule.
inline bool dense_cell_table_fits(double cells, std::size_t points) {
    constexpr double kCellsPerPoint = 4.0;
    constexpr double kCellsAlways = 65536.0;
    return cells <= std::max(kCellsAlways, kCellsPerPoint * static_cast<double>(points));
}

}  // namespace lidar_refine
