// The Morton (Z-order) sort of x-y (algorithm.md section 4, host/core/morton_order.cpp): a
// permutation that keeps neighbours close in memory, a pure function of the positions, undone
// exactly.

#include "core/morton_order.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "lidar_refine/error.hpp"

namespace lidar_refine {
namespace {

std::vector<Eigen::Vector3d> shuffled_grid(int n, std::uint64_t seed) {
    std::vector<Eigen::Vector3d> points;
    for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) points.emplace_back(0.5 * i, 0.5 * j, 0.01 * ((i * j) % 7));
    }
    std::mt19937_64 rng(seed);
    std::shuffle(points.begin(), points.end(), rng);
    return points;
}

double mean_step(const std::vector<Eigen::Vector3d>& points,
                 const std::vector<std::uint32_t>& order) {
    double sum = 0.0;
    for (std::size_t k = 1; k < order.size(); ++k) {
        sum += (points[order[k]] - points[order[k - 1]]).norm();
    }
    return sum / static_cast<double>(order.size() - 1);
}

TEST(MortonOrder, IsAPermutationThatKeepsNeighboursClose) {
    const auto points = shuffled_grid(100, 3);
    const auto order = morton_order(points);
    std::vector<std::uint32_t> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    std::vector<std::uint32_t> identity(points.size());
    std::iota(identity.begin(), identity.end(), 0u);
    EXPECT_EQ(sorted, identity);
    // A Z-curve over a 100 x 100 grid of spacing 0.5 m steps 1 cell most of the time and
    // jumps at quadrant seams: about 0.8 m on average here. The shuffled input averages ~26 m.
    std::vector<std::uint32_t> input_order(points.size());
    std::iota(input_order.begin(), input_order.end(), 0u);
    EXPECT_GT(mean_step(points, input_order), 15.0);
    EXPECT_LT(mean_step(points, order), 1.0);
    // The first points of the curve are the lower-left 2 x 2 block.
    for (std::size_t k = 0; k < 4; ++k) {
        EXPECT_LE(points[order[k]].x(), 0.5);
        EXPECT_LE(points[order[k]].y(), 0.5);
    }
}

TEST(MortonOrder, DependsOnlyOnThePositions) {
    const auto a = shuffled_grid(40, 1), b = shuffled_grid(40, 2);
    const auto order_a = morton_order(a), order_b = morton_order(b);
    for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[order_a[k]], b[order_b[k]]) << k;
    const auto inverse = invert_permutation(order_a);
    for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(inverse[order_a[k]], k);
}

TEST(MortonOrder, DegenerateInputs) {
    EXPECT_TRUE(morton_order({}).empty());
    EXPECT_EQ(morton_order({Eigen::Vector3d(1, 2, 3)}), std::vector<std::uint32_t>{0});
    // Coincident and collinear points: equal keys keep input order.
    const std::vector<Eigen::Vector3d> same(5, Eigen::Vector3d(4, 4, 4));
    EXPECT_EQ(morton_order(same), (std::vector<std::uint32_t>{0, 1, 2, 3, 4}));
    const std::vector<Eigen::Vector3d> line{{0, 3, 0}, {0, 1, 0}, {0, 2, 0}};
    EXPECT_EQ(morton_order(line), (std::vector<std::uint32_t>{1, 2, 0}));
}

TEST(MortonOrder, SortingACloudIsUndoneExactly) {
    PointCloud cloud = make_point_cloud(shuffled_grid(30, 9));
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        cloud.normals.push_back(Eigen::Vector3d(0, 0, 1) + 1e-3 * cloud.positions[i]);
        cloud.labels.push_back(i % 3 == 0 ? PointLabel::kBoundary : PointLabel::kInterior);
        cloud.roof_blocks.push_back(static_cast<std::int32_t>(i % 5));
    }
    const PointCloud before = cloud;
    const auto order = sort_along_morton_curve(cloud);
    EXPECT_NE(cloud.positions, before.positions);
    for (std::size_t k = 0; k < cloud.size(); ++k) {
        EXPECT_EQ(cloud.positions[k], before.positions[order[k]]);
        EXPECT_EQ(cloud.labels[k], before.labels[order[k]]);
        EXPECT_EQ(cloud.roof_blocks[k], before.roof_blocks[order[k]]);
    }
    std::vector<Eigen::Vector3d> extra(cloud.positions);  // a per-point result on the sorted cloud
    append_inserted_point(cloud, Eigen::Vector3d(100, 100, 0), Eigen::Vector3d::UnitZ(),
                          PointLabel::kInsertedInterior, 0);
    restore_input_order(cloud, order);
    restore_input_order(extra, order);
    ASSERT_EQ(cloud.size(), before.size() + 1);
    for (std::size_t i = 0; i < before.size(); ++i) {
        EXPECT_EQ(cloud.positions[i], before.positions[i]);
        EXPECT_EQ(cloud.normals[i], before.normals[i]);
        EXPECT_EQ(cloud.labels[i], before.labels[i]);
        EXPECT_EQ(cloud.roof_blocks[i], before.roof_blocks[i]);
        EXPECT_EQ(extra[i], before.positions[i]);
    }
    EXPECT_EQ(cloud.positions.back(), Eigen::Vector3d(100, 100, 0));
    EXPECT_THROW(sort_along_morton_curve(cloud), InputError);
}

}  // namespace
}  // namespace lidar_refine
