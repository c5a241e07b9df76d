// The boundary stages' neighbour lists (neighbours/stage_lists.hpp) against brute force: every
// row exactly the points a scan of all pairs finds, in (distance, index) order, with the
// distances summed as the searches sum them. On scan lines with duplicates (ties), on roof
// blocks cut across the boundary, and on a cloud whose extent no grid fits (the k-d tree
// answers there).

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include "neighbours/stage_lists.hpp"

namespace lidar_refine {
namespace {

struct Cloud {
    std::vector<Eigen::Vector3d> positions;
    std::vector<std::uint8_t> boundary;
    std::vector<std::int32_t> blocks;
};

// Jittered scan lines on two heights, a third of the points boundary, three blocks by x, some
// points repeated exactly; `far_point` adds one point 1e17 m away (no grid fits that extent).
Cloud make_cloud(bool far_point) {
    Cloud c;
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> jitter(-0.05, 0.05);
    std::uniform_int_distribution<int> third(0, 2);
    for (int row = 0; row < 30; ++row) {
        for (int col = 0; col < 40; ++col) {
            const double x = 0.25 * col + jitter(rng), y = 0.5 * row + jitter(rng);
            c.positions.emplace_back(x, y, col > 20 ? 3.0 + jitter(rng) : jitter(rng));
        }
    }
    for (int d = 0; d < 15; ++d)
        c.positions.push_back(c.positions[static_cast<std::size_t>(37 * d)]);
    if (far_point) c.positions.emplace_back(1e17, 0.0, 0.0);
    for (const Eigen::Vector3d& p : c.positions) {
        c.boundary.push_back(third(rng) == 0 ? 1 : 0);
        c.blocks.push_back(static_cast<std::int32_t>(std::min(2.0, std::max(0.0, p.x() / 3.5))));
    }
    c.boundary.back() = 1;
    return c;
}

// Squared distance as nanoflann sums it: (query - point) per coordinate, x, y, then z.
double distance_sq(const Eigen::Vector3d& q, const Eigen::Vector3d& p, bool xy) {
    double sum = 0.0;
    const double dx = q.x() - p.x(), dy = q.y() - p.y(), dz = q.z() - p.z();
    sum += dx * dx;
    sum += dy * dy;
    if (!xy) sum += dz * dz;
    return sum;
}

// The points j passing `take(j)`, sorted by (distance to i, j).
template <class Take>
std::vector<std::int32_t> sorted_by_distance(const Cloud& c, std::size_t i, bool xy, Take take) {
    std::vector<std::pair<double, std::int32_t>> found;
    for (std::size_t j = 0; j < c.positions.size(); ++j) {
        if (take(j)) {
            found.emplace_back(distance_sq(c.positions[i], c.positions[j], xy),
                               static_cast<std::int32_t>(j));
        }
    }
    std::sort(found.begin(), found.end());
    std::vector<std::int32_t> row;
    for (const auto& f : found) row.push_back(f.second);
    return row;
}

std::vector<std::int32_t> row_of(const NeighbourLists& lists, std::size_t i) {
    return {lists.begin(i), lists.end(i)};
}

class BoundaryListsTest : public ::testing::TestWithParam<bool> {};

TEST_P(BoundaryListsTest, RowsEqualBruteForce) {
    const Cloud c = make_cloud(GetParam());
    const double radius = 0.6;
    const std::size_t k = 6;
    const BoundaryLists lists = build_boundary_lists(c.positions, c.boundary, c.blocks, k, radius);
    const NeighbourLists follow = interior_to_boundary_lists(c.positions, c.boundary, radius);
    const std::size_t n = c.positions.size();
    ASSERT_EQ(lists.block_knn.point_count(), n);
    ASSERT_EQ(lists.xy_radius.point_count(), n);
    ASSERT_EQ(lists.block_xy_radius.point_count(), n);
    ASSERT_EQ(follow.point_count(), n);
    const double radius_sq = radius * radius;
    std::size_t rows_checked = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const bool b = c.boundary[i] != 0;
        const auto boundary_within = [&](bool xy, bool same_block) {
            return sorted_by_distance(c, i, xy, [&](std::size_t j) {
                return c.boundary[j] != 0 &&
                       distance_sq(c.positions[i], c.positions[j], xy) <= radius_sq &&
                       (!same_block || c.blocks[j] == c.blocks[i]);
            });
        };
        if (!b) {
            EXPECT_EQ(lists.block_knn.count(i), 0u) << i;
            EXPECT_EQ(lists.xy_radius.count(i), 0u) << i;
            EXPECT_EQ(lists.block_xy_radius.count(i), 0u) << i;
            EXPECT_EQ(row_of(follow, i), boundary_within(false, false)) << "follow row " << i;
            continue;
        }
        EXPECT_EQ(follow.count(i), 0u) << i;
        EXPECT_EQ(row_of(lists.xy_radius, i), boundary_within(true, false)) << "xy row " << i;
        EXPECT_EQ(row_of(lists.block_xy_radius, i), boundary_within(true, true))
            << "block xy row " << i;
        // b itself first, then its k nearest other boundary points of its block.
        std::vector<std::int32_t> nearest = sorted_by_distance(c, i, false, [&](std::size_t j) {
            return j != i && c.boundary[j] != 0 && c.blocks[j] == c.blocks[i];
        });
        nearest.resize(std::min(nearest.size(), k));
        nearest.insert(nearest.begin(), static_cast<std::int32_t>(i));
        EXPECT_EQ(row_of(lists.block_knn, i), nearest) << "knn row " << i;
        ++rows_checked;
    }
    EXPECT_GT(rows_checked, 300u);
}

INSTANTIATE_TEST_SUITE_P(GridAndTree, BoundaryListsTest, ::testing::Values(false, true));

}  // namespace
}  // namespace lidar_refine
