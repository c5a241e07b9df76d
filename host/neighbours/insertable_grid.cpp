#include "neighbours/insertable_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/dense_cells.hpp"
#include "lidar_refine/error.hpp"

namespace lidar_refine {
namespace {

// Sparse cell coordinates stay within +-2^30, so that a key packs both exactly in 64 bits.
constexpr double kSparseLimit = 1073741824.0;

// The cells a query reads are found from its radius widened by this much, so that rounding in
// q +- r never leaves out a cell holding a point the exact distance test accepts.
double widened(double radius) { return radius * (1.0 + 1e-9) + 1e-12; }

void require_finite(const Eigen::Vector3d& point) {
    if (!point.allFinite()) throw InputError("neighbours: point coordinates must be finite");
}

}  // namespace

InsertableGrid::InsertableGrid(const std::vector<Eigen::Vector3d>& points,
                               const std::vector<std::uint32_t>& ids, double typical_radius) {
    if (!(typical_radius > 0.0) || !std::isfinite(typical_radius)) {
        throw InvalidParameter("neighbours: the grid's query radius must be positive and finite");
    }
    // Cells half the radius wide: a query reads 5 x 5 cells, 6.25 r^2 of area where cells of
    // width r would read 9 r^2.
    cell_size_ = typical_radius / 2.0;
    double max_x = 0.0, max_y = 0.0;
    if (!points.empty()) {
        min_x_ = max_x = points.front().x();
        min_y_ = max_y = points.front().y();
    }
    for (const auto& p : points) {
        require_finite(p);
        min_x_ = std::min(min_x_, p.x());
        max_x = std::max(max_x, p.x());
        min_y_ = std::min(min_y_, p.y());
        max_y = std::max(max_y, p.y());
    }
    const double columns = std::floor((max_x - min_x_) / cell_size_) + 1.0;
    const double rows = std::floor((max_y - min_y_) / cell_size_) + 1.0;
    dense_ = dense_cell_table_fits(columns * rows, points.size());
    if (dense_) {
        columns_ = static_cast<std::int64_t>(columns);
        rows_ = static_cast<std::int64_t>(rows);
        dense_cells_.resize(static_cast<std::size_t>(columns_ * rows_));
    }
    x_.reserve(points.size());
    y_.reserve(points.size());
    z_.reserve(points.size());
    ids_.reserve(points.size());
    for (std::size_t k = 0; k < points.size(); ++k) {
        insert(points[k], ids.empty() ? static_cast<std::uint32_t>(k) : ids[k]);
    }
}

std::int64_t InsertableGrid::column_of(double x) const {
    const double c = std::floor((x - min_x_) / cell_size_);
    if (dense_) return static_cast<std::int64_t>(std::clamp(c, 0.0, double(columns_ - 1)));
    return static_cast<std::int64_t>(std::clamp(c, -kSparseLimit, kSparseLimit));
}

std::int64_t InsertableGrid::row_of(double y) const {
    const double r = std::floor((y - min_y_) / cell_size_);
    if (dense_) return static_cast<std::int64_t>(std::clamp(r, 0.0, double(rows_ - 1)));
    return static_cast<std::int64_t>(std::clamp(r, -kSparseLimit, kSparseLimit));
}

namespace {

std::uint64_t sparse_key(std::int64_t column, std::int64_t row) {
    const auto offset = static_cast<std::int64_t>(kSparseLimit);
    return (static_cast<std::uint64_t>(column + offset) << 32) |
           static_cast<std::uint64_t>(row + offset);
}

}  // namespace

const std::vector<std::uint32_t>* InsertableGrid::cell(std::int64_t column,
                                                       std::int64_t row) const {
    if (dense_) return &dense_cells_[static_cast<std::size_t>(row * columns_ + column)];
    const auto it = sparse_cells_.find(sparse_key(column, row));
    return it == sparse_cells_.end() ? nullptr : &it->second;
}

std::vector<std::uint32_t>& InsertableGrid::cell_for_insert(std::int64_t column, std::int64_t row) {
    if (dense_) return dense_cells_[static_cast<std::size_t>(row * columns_ + column)];
    return sparse_cells_[sparse_key(column, row)];
}

void InsertableGrid::insert(const Eigen::Vector3d& point, std::uint32_t id) {
    require_finite(point);
    const auto slot = static_cast<std::uint32_t>(ids_.size());
    x_.push_back(point.x());
    y_.push_back(point.y());
    z_.push_back(point.z());
    ids_.push_back(id);
    cell_for_insert(column_of(point.x()), row_of(point.y())).push_back(slot);
}

template <class Visit>
bool InsertableGrid::visit_cells(const Eigen::Vector3d& query, double radius,
                                 const Visit& visit) const {
    const double reach = widened(radius);
    const std::int64_t c0 = column_of(query.x() - reach), c1 = column_of(query.x() + reach);
    const std::int64_t r0 = row_of(query.y() - reach), r1 = row_of(query.y() + reach);
    const double span = double(c1 - c0 + 1) * double(r1 - r0 + 1);
    if (!dense_ && span > double(sparse_cells_.size())) {
        // A radius far above the cells': fewer occupied cells than cells in reach.
        for (const auto& [key, slots] : sparse_cells_) {
            const auto offset = static_cast<std::int64_t>(kSparseLimit);
            const auto column = static_cast<std::int64_t>(key >> 32) - offset;
            const auto row = static_cast<std::int64_t>(key & 0xffffffffu) - offset;
            if (column < c0 || column > c1 || row < r0 || row > r1) continue;
            if (visit(slots)) return true;
        }
        return false;
    }
    for (std::int64_t row = r0; row <= r1; ++row) {
        for (std::int64_t column = c0; column <= c1; ++column) {
            const std::vector<std::uint32_t>* slots = cell(column, row);
            if (slots != nullptr && visit(*slots)) return true;
        }
    }
    return false;
}

namespace {

// The squared distance summed over x, y, z in that order, as nanoflann sums it: the same
// double, so the inclusive test and the order agree with PointIndex bit for bit.
inline double distance_sq(const Eigen::Vector3d& query, const double* xs, const double* ys,
                          const double* zs, std::uint32_t slot) {
    const double dx = query.x() - xs[slot];
    const double dy = query.y() - ys[slot];
    const double dz = query.z() - zs[slot];
    double d = dx * dx;
    d += dy * dy;
    d += dz * dz;
    return d;
}

}  // namespace

void InsertableGrid::radius_search(const Eigen::Vector3d& query, double radius,
                                   std::vector<Neighbour>& out) const {
    out.clear();
    if (!(radius >= 0.0)) return;
    const double radius_sq = radius * radius;
    const double *xs = x_.data(), *ys = y_.data(), *zs = z_.data();
    visit_cells(query, radius, [&](const std::vector<std::uint32_t>& slots) {
        for (const std::uint32_t slot : slots) {
            const double d = distance_sq(query, xs, ys, zs, slot);
            if (d <= radius_sq) out.push_back({ids_[slot], d});
        }
        return false;
    });
    std::sort(out.begin(), out.end(), NeighbourOrder{});
}

bool InsertableGrid::any_within(const Eigen::Vector3d& query, double radius) const {
    if (!(radius >= 0.0)) return false;
    const double radius_sq = radius * radius;
    const double *xs = x_.data(), *ys = y_.data(), *zs = z_.data();
    return visit_cells(query, radius, [&](const std::vector<std::uint32_t>& slots) {
        for (const std::uint32_t slot : slots) {
            if (distance_sq(query, xs, ys, zs, slot) <= radius_sq) return true;
        }
        return false;
    });
}

bool InsertableGrid::any_within_cylinder(const Eigen::Vector3d& query, const Eigen::Vector3d& axis,
                                         double radius, double half_height) const {
    if (!(radius >= 0.0) || !(half_height >= 0.0)) return false;
    const double radius_sq = radius * radius;
    const double *xs = x_.data(), *ys = y_.data(), *zs = z_.data();
    // Every point of the cylinder lies within the half-diagonal of its axial section.
    const double reach = std::sqrt(radius_sq + half_height * half_height);
    return visit_cells(query, reach, [&](const std::vector<std::uint32_t>& slots) {
        for (const std::uint32_t slot : slots) {
            const Eigen::Vector3d offset(xs[slot] - query.x(), ys[slot] - query.y(),
                                         zs[slot] - query.z());
            const double along = offset.dot(axis);
            if (std::abs(along) <= half_height &&
                offset.squaredNorm() - along * along <= radius_sq) {
                return true;
            }
        }
        return false;
    });
}

}  // namespace lidar_refine
