// The grid's radius search must give exactly the k-d tree's answer (the same points, the same
// squared distances bit for bit, the same (distance, index) order), or the engine's lists would
// stop matching the reference's.
#include "neighbours/grid_index.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "lidar_refine/error.hpp"
#include "neighbours/neighbours.hpp"
#include "support/neighbour_checks.hpp"

namespace lidar_refine {
namespace {

struct Cloud {
    std::string name;
    std::vector<Eigen::Vector3d> points;
    double radius;
};

std::vector<Cloud> clouds() {
    std::vector<Cloud> out;
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> xy(-10.0, 10.0), z(0.0, 2.0);
    Cloud random{"random with duplicates", {}, 1.0};
    for (int i = 0; i < 3000; ++i) random.points.push_back({xy(rng), xy(rng), z(rng)});
    for (std::size_t i = 0; i + 1 < random.points.size(); i += 17) {
        random.points[i + 1] = random.points[i];
    }
    out.push_back(random);
    // An exact grid at the radius: neighbours exactly at distance r, ties everywhere.
    Cloud grid{"grid 0.5 m, r = 1 m", {}, 1.0};
    for (int x = 0; x < 40; ++x) {
        for (int y = 0; y < 40; ++y) grid.points.push_back({0.5 * x, 0.5 * y, 0.0});
    }
    out.push_back(grid);
    // A wall: every point of a column in one cell, stacked in z.
    Cloud wall{"wall", {}, 0.5};
    for (int x = 0; x < 30; ++x) {
        for (int h = 0; h < 40; ++h) wall.points.push_back({0.25 * x, 3.0, 0.25 * h});
    }
    out.push_back(wall);
    // UTM-size coordinates and one point 20 km away.
    Cloud utm{"UTM offset with a far outlier", {}, 1.5};
    for (const auto& p : random.points) utm.points.push_back(p + Eigen::Vector3d(5e5, 4e6, 300));
    utm.points.push_back({5e5 + 2e4, 4e6, 300});
    out.push_back(utm);
    // Rows longer than the grid's insertion-sort cutoff (16): a bucket pass by distance orders
    // those of an even roof; a clump of points within a millimetre crowds one bucket and sends
    // the queries near it to a comparison sort.
    Cloud roof{"even roof, about 50 neighbours a row", {}, 1.0};
    std::uniform_real_distribution<double> jitter(-0.1, 0.1);
    for (int x = 0; x < 40; ++x) {
        for (int y = 0; y < 40; ++y) {
            roof.points.push_back({0.25 * x + jitter(rng), 0.25 * y + jitter(rng), jitter(rng)});
        }
    }
    out.push_back(roof);
    Cloud clump{"a clump among even points", roof.points, 1.0};
    std::uniform_real_distribution<double> millimetre(-1e-3, 1e-3);
    for (int k = 0; k < 300; ++k) {
        clump.points.push_back({5.0 + millimetre(rng), 5.0 + millimetre(rng), millimetre(rng)});
    }
    out.push_back(clump);
    return out;
}

using testing::expect_same_neighbours;

TEST(GridIndex, EveryPointsRadiusQueryEqualsTheTree) {
    for (const Cloud& c : clouds()) {
        const GridIndex grid(c.points, c.radius);
        const PointIndex tree(c.points, SearchSpace::k3d);
        std::vector<Neighbour> got, want;
        std::size_t total = 0;
        for (std::size_t i = 0; i < c.points.size(); ++i) {
            for (const double r : {c.radius, 0.5 * c.radius, 0.0}) {
                grid.radius_search(c.points[i], r, got);
                tree.radius_search(c.points[i], r, want);
                expect_same_neighbours(got, want, c.name + ", point " + std::to_string(i));
                total += got.size();
            }
        }
        EXPECT_GT(total, c.points.size()) << c.name;
    }
}

TEST(GridIndex, QueriesAwayFromThePointsAreAnsweredToo) {
    const Cloud c = clouds()[0];
    const GridIndex grid(c.points, c.radius);
    const PointIndex tree(c.points, SearchSpace::k3d);
    std::vector<Neighbour> got, want;
    for (const Eigen::Vector3d& q :
         {Eigen::Vector3d(10.5, 0.0, 1.0), Eigen::Vector3d(-10.9, -10.9, 0.0),
          Eigen::Vector3d(0.0, 0.0, 50.0), Eigen::Vector3d(1e200, -1e200, 0.0)}) {
        grid.radius_search(q, c.radius, got);
        tree.radius_search(q, c.radius, want);
        expect_same_neighbours(got, want,
                               "query (" + std::to_string(q.x()) + ", " + std::to_string(q.y()));
    }
}

TEST(GridIndex, QueriesWiderThanTheGridsRadiusEqualTheTree) {
    // The rare sparse point asks beyond max_radius: the grid reads more cells, and still gives
    // the tree's answer, up to radii that cover the whole cloud.
    for (const Cloud& c : clouds()) {
        const GridIndex grid(c.points, c.radius);
        const PointIndex tree(c.points, SearchSpace::k3d);
        std::vector<Neighbour> got, want;
        for (std::size_t i = 0; i < c.points.size(); i += 97) {
            for (const double r : {1.01 * c.radius, 3.0 * c.radius, 7.5 * c.radius, 1e5}) {
                grid.radius_search(c.points[i], r, got);
                tree.radius_search(c.points[i], r, want);
                expect_same_neighbours(got, want, c.name + ", point " + std::to_string(i));
            }
        }
        const Eigen::Vector3d far = c.points[0] + Eigen::Vector3d(3e4, -2e4, 5.0);
        grid.radius_search(far, 1e3, got);
        EXPECT_TRUE(got.empty()) << c.name;
        grid.radius_search(far, 1e6, got);
        EXPECT_EQ(got.size(), c.points.size()) << c.name;
    }
}

TEST(GridIndex, NearestEqualsTheTreesNearestWithinTheRadius) {
    // Queries off the points (half a spacing away, and the points themselves, where duplicates
    // tie): the grid's nearest is the tree's first of k = 1 whenever that lies within the
    // radius, and none otherwise.
    for (const Cloud& c : clouds()) {
        const GridIndex grid(c.points, c.radius);
        const PointIndex tree(c.points, SearchSpace::k3d);
        std::vector<Neighbour> want;
        std::size_t found = 0, beyond = 0;
        for (std::size_t i = 0; i < c.points.size(); ++i) {
            for (const Eigen::Vector3d& shift :
                 {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.13, -0.21, 0.07),
                  Eigen::Vector3d(0.9 * c.radius, 0.4 * c.radius, 0.6 * c.radius)}) {
                const Eigen::Vector3d q = c.points[i] + shift;
                tree.knn_search(q, 1, want);
                Neighbour got{0, 0.0};
                const bool has = grid.nearest(q, 0.5 * c.radius, got);
                const bool within = want.front().distance_sq <= 0.25 * c.radius * c.radius;
                ASSERT_EQ(has, within) << c.name << ", point " << i;
                if (!has) {
                    ++beyond;
                    continue;
                }
                ++found;
                EXPECT_EQ(got.index, want.front().index) << c.name << ", point " << i;
                EXPECT_EQ(got.distance_sq, want.front().distance_sq) << c.name << ", point " << i;
            }
        }
        EXPECT_GT(found, c.points.size()) << c.name;
        EXPECT_GT(beyond, 0u) << c.name;
    }
    const GridIndex empty({}, 1.0);
    Neighbour none{7, 1.0};
    EXPECT_FALSE(empty.nearest({0, 0, 0}, 1.0, none));
    EXPECT_EQ(none.index, 7u);
}

TEST(GridIndex, RejectsWhatItCannotAnswer) {
    std::vector<Eigen::Vector3d> points{{0, 0, 0}, {1, 0, 0}};
    EXPECT_THROW(GridIndex(points, 0.0), InvalidParameter);
    EXPECT_THROW(GridIndex(points, std::nan("")), InvalidParameter);
    const GridIndex grid(points, 1.0);
    std::vector<Neighbour> out;
    EXPECT_THROW(grid.radius_search(points[0], std::numeric_limits<double>::infinity(), out),
                 InvalidParameter);
    points.push_back({std::nan(""), 0, 0});
    EXPECT_THROW(GridIndex(points, 1.0), InputError);
    // An extent of 1e300 cells does not fit the keys: the caller takes the tree instead.
    EXPECT_FALSE(GridIndex::fits({{0, 0, 0}, {1e300, 1e300, 0}}, 1.0));
    EXPECT_TRUE(GridIndex::fits({}, 1.0));
    const GridIndex empty({}, 1.0);
    empty.radius_search({0, 0, 0}, 1.0, out);
    EXPECT_TRUE(out.empty());
}

}  // namespace
}  // namespace lidar_refine
