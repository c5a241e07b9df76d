#include "core/morton_order.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "lidar_refine/error.hpp"

namespace lidar_refine {
namespace {

constexpr double kCells = 65535.0;

// Spreads the 16 bits of v to the even bit positions of a 32-bit word.
std::uint32_t spread_bits(std::uint32_t v) {
    v &= 0xffffu;
    v = (v | (v << 8)) & 0x00ff00ffu;
    v = (v | (v << 4)) & 0x0f0f0f0fu;
    v = (v | (v << 2)) & 0x33333333u;
    v = (v | (v << 1)) & 0x55555555u;
    return v;
}

std::uint32_t quantise(double value, double low, double scale) {
    const double cell = std::floor((value - low) * scale);
    return static_cast<std::uint32_t>(std::clamp(cell, 0.0, kCells));
}

}  // namespace

std::vector<std::uint32_t> morton_order(const std::vector<Eigen::Vector3d>& positions) {
    const std::size_t n = positions.size();
    double min_x = std::numeric_limits<double>::infinity(), max_x = -min_x;
    double min_y = min_x, max_y = -min_x;
    for (const auto& p : positions) {
        min_x = std::min(min_x, p.x());
        max_x = std::max(max_x, p.x());
        min_y = std::min(min_y, p.y());
        max_y = std::max(max_y, p.y());
    }
    // One scale for both axes keeps the cells square, so the curve's locality holds in metres.
    const double extent = std::max(max_x - min_x, max_y - min_y);
    const double scale = extent > 0.0 && std::isfinite(extent) ? kCells / extent : 0.0;
    std::vector<std::uint64_t> keys(n);
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint32_t cell = spread_bits(quantise(positions[i].x(), min_x, scale)) |
                                   (spread_bits(quantise(positions[i].y(), min_y, scale)) << 1);
        keys[i] = (static_cast<std::uint64_t>(cell) << 32) | i;
    }
    std::sort(keys.begin(), keys.end());
    std::vector<std::uint32_t> order(n);
    for (std::size_t k = 0; k < n; ++k) order[k] = static_cast<std::uint32_t>(keys[k]);
    // Within a cell, order by position (then index, for exact duplicates), so the order does
    // not depend on the input order. Cells hold a point or two, so these sorts are short.
    auto by_position = [&](std::uint32_t a, std::uint32_t b) {
        const Eigen::Vector3d &pa = positions[a], &pb = positions[b];
        if (pa.x() != pb.x()) return pa.x() < pb.x();
        if (pa.y() != pb.y()) return pa.y() < pb.y();
        if (pa.z() != pb.z()) return pa.z() < pb.z();
        return a < b;
    };
    for (std::size_t first = 0; first < n;) {
        std::size_t last = first + 1;
        while (last < n && (keys[last] >> 32) == (keys[first] >> 32)) ++last;
        if (last - first > 1) std::sort(order.begin() + first, order.begin() + last, by_position);
        first = last;
    }
    return order;
}

std::vector<std::uint32_t> invert_permutation(const std::vector<std::uint32_t>& order) {
    std::vector<std::uint32_t> inverse(order.size());
    for (std::size_t k = 0; k < order.size(); ++k)
        inverse[order[k]] = static_cast<std::uint32_t>(k);
    return inverse;
}

namespace {

template <class T>
void apply_order(std::vector<T>& values, const std::vector<std::uint32_t>& order) {
    if (values.size() != order.size()) return;  // an absent (empty) optional array
    std::vector<T> sorted(values.size());
    for (std::size_t k = 0; k < order.size(); ++k) sorted[k] = values[order[k]];
    values.swap(sorted);
}

}  // namespace

std::vector<std::uint32_t> sort_along_morton_curve(PointCloud& cloud) {
    if (cloud.original_count != cloud.size()) {
        throw InputError("morton: the cloud holds " +
                         std::to_string(cloud.size() - cloud.original_count) +
                         " inserted points; sort before up-sampling");
    }
    std::vector<std::uint32_t> order = morton_order(cloud.positions);
    apply_order(cloud.positions, order);
    apply_order(cloud.normals, order);
    apply_order(cloud.labels, order);
    apply_order(cloud.roof_blocks, order);
    apply_order(cloud.classification, order);
    apply_order(cloud.source_index, order);
    return order;
}

void restore_input_order(PointCloud& cloud, const std::vector<std::uint32_t>& order) {
    restore_input_order(cloud.positions, order);
    restore_input_order(cloud.normals, order);
    restore_input_order(cloud.labels, order);
    restore_input_order(cloud.roof_blocks, order);
    restore_input_order(cloud.classification, order);
    restore_input_order(cloud.source_index, order);
}

}  // namespace lidar_refine
