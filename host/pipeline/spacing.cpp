// algorithm.md D2: nominal point spacing s = sqrt(A / N) from the occupied cells of an x-y grid.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <utility>

#include "core/constants.hpp"
#include "core/dense_cells.hpp"
#include "core/parallel.hpp"
#include "core/validation.hpp"
#include "lidar_refine/error.hpp"
#include "lidar_refine/log.hpp"
#include "lidar_refine/stages.hpp"
#include "neighbours/neighbours.hpp"
#include "pipeline/spacing_check.hpp"

namespace lidar_refine {
namespace {

bool lexicographic_less(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    if (a.x() != b.x()) return a.x() < b.x();
    if (a.y() != b.y()) return a.y() < b.y();
    return a.z() < b.z();
}

// Distinct positions in lexicographic order; `duplicates` counts the rest.
std::vector<Eigen::Vector3d> distinct_positions(const std::vector<Eigen::Vector3d>& positions,
                                                std::size_t& duplicates) {
    std::vector<Eigen::Vector3d> sorted = positions;
    parallel_sort(sorted, lexicographic_less);
    const auto last = std::unique(sorted.begin(), sorted.end());
    duplicates = static_cast<std::size_t>(sorted.end() - last);
    sorted.erase(last, sorted.end());
    return sorted;
}

// A cell with an empty 4-neighbour lies on the outline and is only partly covered. Weighting it
// 0.75 keeps the estimate within 5% of the sampler's spacing on grid, jittered, random and
// scan-line squares 20 spacings wide and within 1% at 200 (docs/decisions.md, D2); weight 1
// overstates small roofs by up to 13%, 0.5 understates them by up to 20%.
constexpr double kOutlineCellWeight = 0.75;

// The most grid cells along an axis the occupancy keys hold (x and y share a 64-bit key).
constexpr double kMaxCellsPerAxis = 2147483648.0;  // 2^31

// Relative change of s that ends the fixed-point iteration, and the most iterations run.
constexpr double kSpacingTolerance = 1e-4;
constexpr int kMaxSpacingIterations = 50;

// The occupied cells of a grid: their weighted area, and the fraction of them with all four
// neighbours occupied (near 1 on a roof or a tile, near 0 on a wall or a line seen from above).
struct Occupancy {
    double area = 0.0;
    double inner_fraction = 0.0;
};

// The occupancy of a grid small enough for a table of every cell (a few cells per point at
// most): linear in the points, where sorting their keys is not. The same cells as the sorted
// keys, so the same area and fraction.
Occupancy occupancy_dense(const std::vector<std::uint64_t>& keys, std::uint64_t columns,
                          std::uint64_t rows, double cell) {
    // Indexed x * (rows + 2) + y + 1 with an empty row of cells on either side of y, and an
    // empty column before x = 0 and after the last, so that no neighbour test leaves the table.
    const std::uint64_t stride = rows + 2;
    std::vector<std::uint8_t> occupied((columns + 2) * stride, 0);
    for (const std::uint64_t key : keys) {
        occupied[((key >> 32) + 1) * stride + (key & 0xffffffffu) + 1] = 1;
    }
    double weighted = 0.0;
    std::size_t cells = 0;
    std::size_t inner_cells = 0;
    for (std::uint64_t c = stride; c < (columns + 1) * stride; ++c) {
        if (occupied[c] == 0) continue;
        const bool inner = occupied[c - 1] != 0 && occupied[c + 1] != 0 &&
                           occupied[c - stride] != 0 && occupied[c + stride] != 0;
        weighted += inner ? 1.0 : kOutlineCellWeight;
        ++cells;
        if (inner) ++inner_cells;
    }
    return {weighted * cell * cell, static_cast<double>(inner_cells) / static_cast<double>(cells)};
}

// The occupied cells of width `cell` whose grid starts at `low`. Cells are packed into one
// 64-bit key (column-major: x in the high half) so that a plain integer sort dedups them and
// the y-neighbours of a cell sit next to it in the sorted order.
Occupancy occupancy(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector2d& low,
                    double cell) {
    std::vector<std::uint64_t> keys(points.size());
    std::uint64_t columns = 0, rows = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
        const auto cx = static_cast<std::uint64_t>(std::floor((points[i].x() - low.x()) / cell));
        const auto cy = static_cast<std::uint64_t>(std::floor((points[i].y() - low.y()) / cell));
        keys[i] = (cx << 32) | cy;
        columns = std::max(columns, cx + 1);
        rows = std::max(rows, cy + 1);
    }
    if (dense_cell_table_fits(static_cast<double>(columns + 2) * static_cast<double>(rows + 2),
                              points.size())) {
        return occupancy_dense(keys, columns, rows, cell);
    }
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    auto occupied = [&](std::uint64_t key) {
        return std::binary_search(keys.begin(), keys.end(), key);
    };
    constexpr std::uint64_t kColumn = std::uint64_t{1} << 32;
    double weighted = 0.0;
    std::size_t inner_cells = 0;
    for (std::size_t k = 0; k < keys.size(); ++k) {
        const std::uint64_t key = keys[k];
        // In column or row 0, key - 1 or key - kColumn wraps to a key no cell has, so the cell
        // counts as outline, which it is.
        const bool below = k > 0 && keys[k - 1] == key - 1;
        const bool above = k + 1 < keys.size() && keys[k + 1] == key + 1;
        const bool inner = below && above && occupied(key - kColumn) && occupied(key + kColumn);
        weighted += inner ? 1.0 : kOutlineCellWeight;
        if (inner) ++inner_cells;
    }
    return {weighted * cell * cell,
            static_cast<double>(inner_cells) / static_cast<double>(keys.size())};
}

// The neighbour-distance check of D2: a surface sampled at density 1 / s^2 has its k-th nearest
// neighbour at about s * sqrt(k / pi) (0.89 s on a square lattice, about s on random and scan-line
// samples, and the same on a wall, which the x-y area cannot see). The median over a fixed
// sample of distinct points is not moved by a few far outliers.
constexpr std::size_t kCheckNeighbour = 8;
constexpr std::size_t kCheckSamples = 1024;
// Beyond this ratio between the two estimates the area estimate is discarded: the check and the
// area agree within 1.3x on every scene and real sample (docs/decisions.md, D2 check), while
// degenerate footprints are off by 30x to 1e20x.
constexpr double kDisagreement = 3.0;
// The share of inner cells above which the area estimate is trusted without the check: 0.6 and
// more on every roof, sampling and tile of the synthetic scenes and on the real samples, below
// 0.1 on walls and lines.
constexpr double kCoveredFraction = 0.5;

// Replaces an area estimate the neighbour distances contradict (see kDisagreement).
void check_against_neighbours(const std::vector<Eigen::Vector3d>& distinct,
                              SpacingEstimate& estimate) {
    estimate.neighbour_spacing = neighbour_spacing(distinct);
    const double ratio = estimate.spacing / estimate.neighbour_spacing;
    if (ratio <= kDisagreement && ratio >= 1.0 / kDisagreement) return;
    char text[200];
    std::snprintf(text, sizeof text,
                  "spacing: the x-y area gives %.4g m but the neighbour distances give %.4g m (a "
                  "wall or a line seen from above, very few points, or far outliers?); using "
                  "%.4g m (--spacing sets it)",
                  estimate.spacing, estimate.neighbour_spacing, estimate.neighbour_spacing);
    log_warning(text);
    estimate.spacing = estimate.neighbour_spacing;
    estimate.from_neighbours = true;
}

// A given spacing far from the data's: every neighbourhood scales with it, so 1e9 m on a roof
// made every row the whole cloud (gigabytes) and 1e-9 m made every row empty.
void require_near_estimate(const SpacingParams& given, const PointCloud& cloud) {
    constexpr double kFarthest = 100.0;
    SpacingParams estimated = given;
    estimated.spacing = 0.0;
    const double s = estimate_spacing(cloud, estimated).spacing;
    if (!(s > 0.0)) return;  // nothing to compare with (fewer than 2 distinct points)
    const double ratio = given.spacing / s;
    if (ratio <= kFarthest && ratio >= 1.0 / kFarthest) return;
    throw InvalidParameter("params: spacing.spacing = " + format_value(given.spacing) + " m is " +
                           format_value(ratio) + " times the estimated spacing " + format_value(s) +
                           " m; a given spacing must be within " + format_value(kFarthest) +
                           "x of the estimate (--force accepts it anyway)");
}

}  // namespace

double neighbour_spacing(const std::vector<Eigen::Vector3d>& points) {
    const PointIndex index(points, SearchSpace::k3d);
    const std::size_t k = std::min(kCheckNeighbour, points.size() - 1);
    const std::size_t stride = std::max<std::size_t>(1, points.size() / kCheckSamples);
    std::vector<double> distances;
    std::vector<Neighbour> found;
    for (std::size_t i = 0; i < points.size(); i += stride) {
        index.knn_search(points[i], k + 1, found);  // the point itself comes first
        distances.push_back(std::sqrt(found.back().distance_sq));
    }
    const auto middle = distances.begin() + static_cast<std::ptrdiff_t>(distances.size() / 2);
    std::nth_element(distances.begin(), middle, distances.end());
    return *middle * std::sqrt(kPi / static_cast<double>(k));
}

SpacingEstimate estimate_spacing(const PointCloud& cloud, const SpacingParams& params) {
    params.validate();
    SpacingEstimate estimate;
    const std::vector<Eigen::Vector3d> points =
        distinct_positions(cloud.positions, estimate.duplicates);
    estimate.distinct = points.size();
    if (params.spacing > 0.0) {
        if (!params.force) require_near_estimate(params, cloud);
        estimate.spacing = params.spacing;
        return estimate;
    }
    if (points.size() < 2) return estimate;

    Eigen::Vector3d low = points.front(), high = points.front();
    for (const Eigen::Vector3d& p : points) {
        low = low.cwiseMin(p);
        high = high.cwiseMax(p);
    }
    const double count = static_cast<double>(points.size());
    const Eigen::Vector3d extent = high - low;
    const double box_area = extent.x() * extent.y();
    if (!(box_area > 0.0)) {
        // Points on an axis-aligned line (or a vertical one) cover no area: their spacing is
        // the length per gap along the line. An axis-aligned wall covers no area either, but
        // spreads along two axes: its spacing is the neighbour distances'.
        estimate.spacing = extent.maxCoeff() / (count - 1.0);
        if ((extent.array() > 0.0).count() > 1) check_against_neighbours(points, estimate);
        return estimate;
    }
    // Fixed point of s = sqrt(A(cell_factor * s) / N), starting from the bounding box, which
    // overstates the area; the occupied area shrinks with the cell width, so this converges.
    // A is averaged over four grid offsets (half a cell apart) so that the estimate does not
    // jump with the alignment of the grid to the roof's edges.
    double s = std::sqrt(box_area / count);
    double area = box_area;
    double inner_fraction = 0.0;
    for (int iteration = 0; iteration < kMaxSpacingIterations; ++iteration) {
        const double cell = params.cell_factor * s;
        // Cell numbers are packed into 32 bits per axis. A footprint that needs more cells
        // (points 1e-40 m apart in y but 1 m in x: found by fuzzing, the cast was undefined)
        // covers no area worth measuring: the neighbour check below decides.
        if (!(std::max(extent.x(), extent.y()) / cell < kMaxCellsPerAxis)) {
            inner_fraction = 0.0;
            break;
        }
        area = 0.0;
        inner_fraction = 0.0;
        for (int shift = 0; shift < 4; ++shift) {
            const Eigen::Vector2d offset(shift % 2 == 0 ? 0.0 : 0.5, shift < 2 ? 0.0 : 0.5);
            const Occupancy o = occupancy(points, low.head<2>() - offset * cell, cell);
            area += 0.25 * o.area;
            inner_fraction += 0.25 * o.inner_fraction;
        }
        const double next = std::sqrt(area / count);
        // The occupied area is a step function of the cell width, so the iteration may cycle
        // between values a few 1e-5 apart instead of converging exactly; a change below
        // kSpacingTolerance is far inside the estimate's own accuracy (a few percent).
        const bool converged = std::abs(next - s) <= kSpacingTolerance * s;
        s = next;
        if (converged) break;
    }
    estimate.spacing = s;
    estimate.area = area;
    // Cells mostly surrounded by occupied cells: the points cover an area, which is what the
    // estimate measures; otherwise (a wall or a line from above, a few points, the iteration
    // held up by far outliers) it is checked against the neighbour distances.
    estimate.inner_fraction = inner_fraction;
    if (inner_fraction < kCoveredFraction) check_against_neighbours(points, estimate);
    return estimate;
}

}  // namespace lidar_refine
