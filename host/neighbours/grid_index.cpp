#include "neighbours/grid_index.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <string>

#include "core/dense_cells.hpp"
#include "lidar_refine/error.hpp"

namespace lidar_refine {
namespace {

// A query reads this many cells on each side of its own: cells are max_radius / kReach wide.
constexpr std::int64_t kReach = 2;
// Cells a little wider than max_radius / kReach: a neighbour within the radius then lies at most
// kReach cells away even after the rounding of (x - min_x) / cell_size.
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
    return max_radius / static_cast<double>(kReach) * kCellWidening +
           std::numeric_limits<double>::min();
}

// Columns (or rows) of a span `extent` wide: a margin of kReach cells on either side keeps every
// query's cells in range.
double cells_across(double extent, double cell) {
    return std::floor(extent / cell) + 2.0 * static_cast<double>(kReach) + 1.0;
}

// Whether the cell keys of extent `e` at cells `cell` wide fit below 2^62.
bool extent_fits(const Extent& e, double cell) {
    const double columns = cells_across(e.max_x - e.min_x, cell);
    const double rows = cells_across(e.max_y - e.min_y, cell);
    return std::isfinite(columns) && std::isfinite(rows) && columns * rows < kMaxCells;
}

// Sorts keys[0, count) ascending: (the squared distance rounded to float, the sorted slot), with
// every distance at most radius_sq. In a cloud of even density the squared distances of the
// points in a disc are spread evenly over [0, radius_sq] (the disc's area grows with d^2), so
// `count` buckets of equal width in d^2 hold about one key each: a counting pass puts the keys in
// bucket order (the bucket grows with the key's float), and an insertion sort then moves each
// only within its bucket. About linear, where a comparison sort took half the query's time. A
// bucket crowded by an uneven cloud (a dense cluster near the query) sends the query to
// std::sort instead, so the worst case stays n log n.
void sort_distance_keys(std::uint64_t* keys, std::size_t count, double radius_sq) {
    constexpr std::uint32_t kCrowdedBucket = 16;
    const auto insertion_sort = [&] {
        for (std::size_t k = 1; k < count; ++k) {
            const std::uint64_t key = keys[k];
            std::size_t at = k;
            for (; at > 0 && keys[at - 1] > key; --at) keys[at] = keys[at - 1];
            keys[at] = key;
        }
    };
    if (count <= kCrowdedBucket) {
        insertion_sort();
        return;
    }
    const double scale =
        static_cast<double>(count) / static_cast<double>(static_cast<float>(radius_sq));
    const auto bucket_of = [&](std::uint64_t key) {
        float value = 0.0f;
        const auto bits = static_cast<std::uint32_t>(key >> 32);
        std::memcpy(&value, &bits, sizeof value);
        return std::min(static_cast<std::size_t>(static_cast<double>(value) * scale), count - 1);
    };
    thread_local std::vector<std::uint32_t> bucket_start;
    thread_local std::vector<std::uint64_t> bucketed;
    bucket_start.assign(count + 1, 0);
    std::uint32_t crowded = 0;
    if (std::isfinite(scale)) {
        for (std::size_t k = 0; k < count; ++k) {
            crowded = std::max(crowded, ++bucket_start[bucket_of(keys[k]) + 1]);
        }
    }
    if (!std::isfinite(scale) || crowded > kCrowdedBucket) {
        std::sort(keys, keys + count);
        return;
    }
    std::partial_sum(bucket_start.begin(), bucket_start.end(), bucket_start.begin());
    bucketed.resize(count);
    for (std::size_t k = 0; k < count; ++k) bucketed[bucket_start[bucket_of(keys[k])]++] = keys[k];
    std::copy(bucketed.begin(), bucketed.end(), keys);
    insertion_sort();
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
    if (points.size() >= std::numeric_limits<std::uint32_t>::max()) {
        throw InputError("neighbours: too many points for 32-bit indices");
    }
    cell_size_ = cell_size_for(max_radius);
    const std::size_t n = points.size();
    if (n == 0) return;
    const Extent e = extent_of(points);
    if (!extent_fits(e, cell_size_)) {
        throw InvalidParameter("neighbours: the points span too many grid cells for radius " +
                               std::to_string(max_radius));
    }
    // The margin of kReach cells on the low side keeps every query's x - kReach >= 0.
    min_x_ = e.min_x - static_cast<double>(kReach) * cell_size_;
    min_y_ = e.min_y - static_cast<double>(kReach) * cell_size_;
    columns_ = static_cast<std::int64_t>(cells_across(e.max_x - e.min_x, cell_size_));
    rows_ = static_cast<std::int64_t>(cells_across(e.max_y - e.min_y, cell_size_));

    std::vector<std::int64_t> key(n);
    for (std::size_t i = 0; i < n; ++i) {
        const auto x = static_cast<std::int64_t>(std::floor((points[i].x() - min_x_) / cell_size_));
        const auto y = static_cast<std::int64_t>(std::floor((points[i].y() - min_y_) / cell_size_));
        key[i] = y * columns_ + x;
    }
    // Sorted by cell, then by index: the order inside a cell never depends on anything but the
    // input.
    index_of_.resize(n);
    const double cells = static_cast<double>(columns_) * static_cast<double>(rows_);
    if (dense_cell_table_fits(cells, n)) {
        // A counting sort: linear in the points, stable in the index.
        cell_start_.assign(static_cast<std::size_t>(columns_ * rows_) + 1, 0);
        for (const std::int64_t k : key) ++cell_start_[static_cast<std::size_t>(k) + 1];
        std::partial_sum(cell_start_.begin(), cell_start_.end(), cell_start_.begin());
        std::vector<std::uint32_t> next(cell_start_.begin(), cell_start_.end() - 1);
        for (std::size_t i = 0; i < n; ++i) {
            index_of_[next[static_cast<std::size_t>(key[i])]++] = static_cast<std::uint32_t>(i);
        }
    } else {
        std::iota(index_of_.begin(), index_of_.end(), 0u);
        std::sort(index_of_.begin(), index_of_.end(), [&](std::uint32_t a, std::uint32_t b) {
            return key[a] < key[b] || (key[a] == key[b] && a < b);
        });
        for (std::size_t s = 0; s < n; ++s) {
            const std::int64_t k = key[index_of_[s]];
            if (keys_.empty() || keys_.back() != k) {
                keys_.push_back(k);
                starts_.push_back(static_cast<std::uint32_t>(s));
            }
        }
        starts_.push_back(static_cast<std::uint32_t>(n));
    }
    x_.resize(n);
    y_.resize(n);
    z_.resize(n);
    for (std::size_t s = 0; s < n; ++s) {
        const Eigen::Vector3d& p = points[index_of_[s]];
        x_[s] = p.x();
        y_[s] = p.y();
        z_[s] = p.z();
    }
}

std::pair<std::uint32_t, std::uint32_t> GridIndex::row_span(std::int64_t y, std::int64_t x0,
                                                            std::int64_t x1) const {
    const std::int64_t first = y * columns_ + x0;
    const std::int64_t last = y * columns_ + x1;
    if (!cell_start_.empty()) {
        return {cell_start_[static_cast<std::size_t>(first)],
                cell_start_[static_cast<std::size_t>(last) + 1]};
    }
    const auto a = std::lower_bound(keys_.begin(), keys_.end(), first);
    const auto b = std::upper_bound(a, keys_.end(), last);
    return {starts_[static_cast<std::size_t>(a - keys_.begin())],
            starts_[static_cast<std::size_t>(b - keys_.begin())]};
}

inline double GridIndex::distance_sq_to(const Eigen::Vector3d& query, std::uint32_t s) const {
    // nanoflann's L2 metric: differences query - point, summed x, y, z in order.
    double distance_sq = 0.0;
    const double dx = query.x() - x_[s];
    distance_sq += dx * dx;
    const double dy = query.y() - y_[s];
    distance_sq += dy * dy;
    const double dz = query.z() - z_[s];
    distance_sq += dz * dz;
    return distance_sq;
}

std::size_t GridIndex::query_spans(const Eigen::Vector3d& query, double radius,
                                   std::vector<Span>& spans) const {
    spans.clear();
    if (!(radius >= 0.0) || index_of_.empty()) return 0;
    if (!std::isfinite(radius)) {
        throw InvalidParameter("neighbours: grid query radius must be finite (got " +
                               std::to_string(radius) + ")");
    }
    // Up to max_radius a neighbour lies at most kReach cells away (the cells are a little wider
    // than max_radius / kReach); a wider query reads as many cells as its radius spans, one
    // more each side for the rounding. In double, clamped to the grid, so that neither a query
    // far beyond the points nor a huge radius overflows an integer.
    const double reach = radius <= cell_size_ * static_cast<double>(kReach)
                             ? static_cast<double>(kReach)
                             : std::floor(radius / cell_size_) + 2.0;
    const double fx = std::floor((query.x() - min_x_) / cell_size_);
    const double fy = std::floor((query.y() - min_y_) / cell_size_);
    const double last_x = static_cast<double>(columns_ - 1);
    const double last_y = static_cast<double>(rows_ - 1);
    if (!(fx + reach >= 0.0 && fx - reach <= last_x && fy + reach >= 0.0 && fy - reach <= last_y)) {
        return 0;
    }
    const auto x0 = static_cast<std::int64_t>(std::max(fx - reach, 0.0));
    const auto x1 = static_cast<std::int64_t>(std::min(fx + reach, last_x));
    const auto y0 = static_cast<std::int64_t>(std::max(fy - reach, 0.0));
    const auto y1 = static_cast<std::int64_t>(std::min(fy + reach, last_y));
    for (std::int64_t y = y0; y <= y1; ++y) spans.push_back(row_span(y, x0, x1));
    return spans.size();
}

bool GridIndex::nearest(const Eigen::Vector3d& query, double radius, Neighbour& out) const {
    thread_local std::vector<Span> spans;
    const std::size_t rows = query_spans(query, radius, spans);
    bool found = false;
    double best_sq = radius * radius;
    std::uint32_t best_index = 0;
    for (std::size_t r = 0; r < rows; ++r) {
        for (std::uint32_t s = spans[r].first; s < spans[r].second; ++s) {
            const double distance_sq = distance_sq_to(query, s);
            if (!(distance_sq <= best_sq)) continue;
            if (found && distance_sq == best_sq && index_of_[s] > best_index) continue;
            found = true;
            best_sq = distance_sq;
            best_index = index_of_[s];
        }
    }
    if (found) out = Neighbour{best_index, best_sq};
    return found;
}

void GridIndex::radius_search(const Eigen::Vector3d& query, double radius,
                              std::vector<Neighbour>& out) const {
    out.clear();
    thread_local std::vector<Span> spans;
    const std::size_t rows = query_spans(query, radius, spans);
    if (rows == 0) return;
    const double radius_sq = radius * radius;
    std::size_t candidates = 0;
    for (std::size_t r = 0; r < rows; ++r) candidates += spans[r].second - spans[r].first;
    // Sorted as 64-bit keys, (the squared distance rounded to float, the sorted slot), by
    // distance buckets (sort_distance_keys): integer compares and 8-byte moves, faster than
    // ordering the (distance, index) pairs themselves. Rounding to float keeps the order of
    // unequal keys (it is monotonic), so only keys that tie in their float part can be out of
    // (distance, index) order, and the insertion pass below puts them right. Every candidate is
    // written and the count advanced only for those inside: no branch to mispredict on the one test
    // a query makes most.
    thread_local std::vector<std::uint64_t> keys;
    keys.resize(candidates);
    std::size_t count = 0;
    for (std::size_t r = 0; r < rows; ++r) {
        for (std::uint32_t s = spans[r].first; s < spans[r].second; ++s) {
            const double distance_sq = distance_sq_to(query, s);
            const auto rounded = static_cast<float>(distance_sq);
            std::uint32_t bits = 0;
            std::memcpy(&bits, &rounded, sizeof bits);
            keys[count] = (static_cast<std::uint64_t>(bits) << 32) | s;
            count += distance_sq <= radius_sq ? 1 : 0;
        }
    }
    sort_distance_keys(keys.data(), count, radius_sq);
    out.resize(count);
    for (std::size_t k = 0; k < count; ++k) {
        const auto s = static_cast<std::uint32_t>(keys[k] & 0xffffffffu);
        Neighbour nb{index_of_[s], distance_sq_to(query, s)};
        std::size_t at = k;
        for (; at > 0 && NeighbourOrder{}(nb, out[at - 1]); --at) out[at] = out[at - 1];
        out[at] = nb;
    }
}

}  // namespace lidar_refine
