// Neighbour search against a brute-force oracle: same sets, same (distance, index) order.
#include "neighbours/neighbours.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>

#include "lidar_refine/error.hpp"

namespace lidar_refine {
namespace {

std::vector<Eigen::Vector3d> random_points(std::size_t n, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> xy(-10.0, 10.0), z(0.0, 2.0);
    std::vector<Eigen::Vector3d> points(n);
    for (auto& p : points) p = {xy(rng), xy(rng), z(rng)};
    // Exact duplicates and points on a shared grid make ties, which the order must settle.
    for (std::size_t i = 0; i + 1 < n; i += 17) points[i + 1] = points[i];
    for (std::size_t i = 0; i < n; i += 23) points[i] = {std::round(points[i].x()), 0.0, 1.0};
    return points;
}

double distance_sq(const Eigen::Vector3d& a, const Eigen::Vector3d& b, SearchSpace space) {
    Eigen::Vector3d d = a - b;
    if (space == SearchSpace::kXy) d.z() = 0.0;
    return d.squaredNorm();
}

std::vector<Neighbour> brute_sorted(const std::vector<Eigen::Vector3d>& points,
                                    const Eigen::Vector3d& q, SearchSpace space) {
    std::vector<Neighbour> all;
    for (std::size_t i = 0; i < points.size(); ++i) {
        all.push_back({static_cast<std::uint32_t>(i), distance_sq(points[i], q, space)});
    }
    std::sort(all.begin(), all.end(), [](const Neighbour& a, const Neighbour& b) {
        return a.distance_sq < b.distance_sq ||
               (a.distance_sq == b.distance_sq && a.index < b.index);
    });
    return all;
}

void expect_same(const std::vector<Neighbour>& actual, const std::vector<Neighbour>& expected) {
    ASSERT_EQ(actual.size(), expected.size());
    for (std::size_t i = 0; i < actual.size(); ++i) {
        EXPECT_EQ(actual[i].index, expected[i].index) << "position " << i;
        EXPECT_DOUBLE_EQ(actual[i].distance_sq, expected[i].distance_sq);
    }
}

class NeighboursTest : public ::testing::TestWithParam<SearchSpace> {};

TEST_P(NeighboursTest, RadiusMatchesBruteForceIncludingBoundaryDistance) {
    const std::uint64_t seed = 11;
    SCOPED_TRACE("seed " + std::to_string(seed));
    const auto points = random_points(2000, seed);
    const PointIndex index(points, GetParam());
    std::vector<Neighbour> found;
    for (std::size_t q = 0; q < points.size(); q += 37) {
        // Radius exactly 1 m: grid points at integer x are at distance exactly 1 of each other.
        for (double r : {0.0, 1.0, 1.7}) {
            index.radius_search(points[q], r, found);
            auto expected = brute_sorted(points, points[q], GetParam());
            expected.erase(
                std::remove_if(expected.begin(), expected.end(),
                               [r](const Neighbour& n) { return n.distance_sq > r * r; }),
                expected.end());
            expect_same(found, expected);
        }
    }
}

TEST_P(NeighboursTest, KnnMatchesBruteForceWithTiesByIndex) {
    const auto points = random_points(1500, 5);
    const PointIndex index(points, GetParam());
    std::vector<Neighbour> found;
    for (std::size_t q = 0; q < points.size(); q += 41) {
        for (std::size_t k : {1, 8, 16, 40}) {
            index.knn_search(points[q], k, found);
            auto expected = brute_sorted(points, points[q], GetParam());
            expected.resize(k);
            expect_same(found, expected);
        }
    }
}

TEST_P(NeighboursTest, AppendedPointsAreFoundAtOnce) {
    auto points = random_points(500, 9);
    PointIndex index(points, GetParam());
    std::vector<Neighbour> found;
    for (int i = 0; i < 50; ++i) {
        const Eigen::Vector3d p(0.1 * i, -0.05 * i, 1.0);
        EXPECT_EQ(index.add_point(p), points.size());
        points.push_back(p);
        index.radius_search(p, 1.2, found);
        auto expected = brute_sorted(points, p, GetParam());
        expected.erase(std::remove_if(expected.begin(), expected.end(),
                                      [](const Neighbour& n) { return n.distance_sq > 1.44; }),
                       expected.end());
        expect_same(found, expected);
        index.knn_search(p, 10, found);
        expected = brute_sorted(points, p, GetParam());
        expected.resize(10);
        expect_same(found, expected);
    }
}

INSTANTIATE_TEST_SUITE_P(Spaces, NeighboursTest,
                         ::testing::Values(SearchSpace::k3d, SearchSpace::kXy));

TEST(NeighbourLists, CsrListsEqualPerPointQueriesAndIgnoreThreadCount) {
    const auto points = random_points(5000, 3);
    const PointIndex index(points, SearchSpace::k3d);
    const NeighbourLists radius = build_radius_lists(index, 0.8, SelfPolicy::kExclude);
    const NeighbourLists knn = build_knn_lists(index, 8, SelfPolicy::kExclude);
    ASSERT_EQ(radius.point_count(), points.size());
    std::vector<Neighbour> found;
    for (std::size_t i = 0; i < points.size(); i += 7) {
        index.radius_search(points[i], 0.8, found);
        std::vector<std::int32_t> expected;
        for (const auto& n : found) {
            if (n.index != i) expected.push_back(static_cast<std::int32_t>(n.index));
        }
        EXPECT_EQ(std::vector<std::int32_t>(radius.begin(i), radius.end(i)), expected);
        EXPECT_EQ(knn.count(i), 8u);
        EXPECT_EQ(std::count(knn.begin(i), knn.end(i), static_cast<std::int32_t>(i)), 0);
    }
    setenv("LIDAR_REFINE_THREADS", "1", 1);
    const NeighbourLists serial = build_radius_lists(index, 0.8, SelfPolicy::kExclude);
    unsetenv("LIDAR_REFINE_THREADS");
    EXPECT_EQ(serial.offsets, radius.offsets);
    EXPECT_EQ(serial.indices, radius.indices);
}

TEST(NeighbourLists, EmptyAndSinglePointSets) {
    const PointIndex empty({}, SearchSpace::k3d);
    EXPECT_EQ(build_radius_lists(empty, 1.0, SelfPolicy::kInclude).point_count(), 0u);
    std::vector<Neighbour> found;
    empty.knn_search(Eigen::Vector3d::Zero(), 5, found);
    EXPECT_TRUE(found.empty());
    const PointIndex one({Eigen::Vector3d(1, 2, 3)}, SearchSpace::kXy);
    const auto lists = build_knn_lists(one, 4, SelfPolicy::kExclude);
    EXPECT_EQ(lists.count(0), 0u);
    const auto with_self = build_knn_lists(one, 4, SelfPolicy::kInclude);
    EXPECT_EQ(with_self.count(0), 1u);
}

TEST(NeighbourLists, RejectsNonFiniteCoordinates) {
    const std::vector<Eigen::Vector3d> points = {{0, 0, 0}, {std::nan(""), 0, 0}};
    EXPECT_THROW(PointIndex(points, SearchSpace::k3d), InputError);
}

}  // namespace
}  // namespace lidar_refine
