// The up-sampling passes' growing grid must answer exactly as the k-d tree with appended points
// did (the same points, squared distances bit for bit, (distance, id) order), before and after
// insertions, in its dense table and its sparse one, or the passes' output would change.
#include "neighbours/insertable_grid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <utility>

#include "lidar_refine/error.hpp"
#include "neighbours/neighbours.hpp"
#include "support/neighbour_checks.hpp"

namespace lidar_refine {
namespace {

using testing::expect_same_neighbours;

// Queries at the points, between them and outside the extent, at radii around the grid's own
// (and ones far larger and smaller), compared with the tree; then the same after insertions
// (some outside the first extent, some exact duplicates, some exactly a radius away).
void check_against_tree(std::vector<Eigen::Vector3d> points, double radius,
                        const std::string& name) {
    InsertableGrid grid(points, {}, radius);
    PointIndex tree(points, SearchSpace::k3d);
    std::mt19937_64 rng(5);
    std::uniform_int_distribution<std::size_t> pick(0, points.size() - 1);
    std::uniform_real_distribution<double> jitter(-2.0 * radius, 2.0 * radius);
    std::vector<Neighbour> got, want;
    auto compare_all = [&](const std::string& stage) {
        for (int q = 0; q < 400; ++q) {
            Eigen::Vector3d centre = points[pick(rng)];
            if (q % 2 == 1) centre += Eigen::Vector3d(jitter(rng), jitter(rng), jitter(rng));
            for (const double r : {0.0, 0.5 * radius, radius, 2.0 * radius, 9.0 * radius}) {
                grid.radius_search(centre, r, got);
                tree.radius_search(centre, r, want);
                expect_same_neighbours(got, want,
                                       name + ", " + stage + ", query " + std::to_string(q));
                EXPECT_EQ(grid.any_within(centre, r), !want.empty()) << name << ", query " << q;
            }
        }
    };
    compare_all("before insertions");
    for (int k = 0; k < 300; ++k) {
        Eigen::Vector3d p = points[pick(rng)];
        if (k % 3 == 0) p += Eigen::Vector3d(jitter(rng), jitter(rng), 0.0);
        if (k % 7 == 0) p += Eigen::Vector3d(radius, 0.0, 0.0);  // exactly r from an original
        if (k % 50 == 0) p += Eigen::Vector3d(40.0 * radius, -30.0 * radius, 0.0);  // far out
        points.push_back(p);
        const auto id = static_cast<std::uint32_t>(points.size() - 1);
        grid.insert(p, id);
        EXPECT_EQ(tree.add_point(p), id);
    }
    EXPECT_EQ(grid.size(), points.size());
    compare_all("after insertions");
}

TEST(InsertableGrid, AnswersAsTheTreeOnARandomRoofWithDuplicates) {
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> xy(-10.0, 10.0), z(0.0, 2.0);
    std::vector<Eigen::Vector3d> points;
    for (int i = 0; i < 2000; ++i) points.push_back({xy(rng), xy(rng), z(rng)});
    for (std::size_t i = 0; i + 1 < points.size(); i += 13) points[i + 1] = points[i];
    check_against_tree(points, 1.0, "random");
}

TEST(InsertableGrid, AnswersAsTheTreeOnAnExactLatticeWithTiesAtTheRadius) {
    std::vector<Eigen::Vector3d> points;
    for (int x = 0; x < 30; ++x) {
        for (int y = 0; y < 30; ++y) points.push_back({0.5 * x, 0.5 * y, 0.0});
    }
    check_against_tree(points, 1.0, "lattice");
}

TEST(InsertableGrid, AnswersAsTheTreeOnAWallStackedInOneCell) {
    std::vector<Eigen::Vector3d> points;
    for (int x = 0; x < 20; ++x) {
        for (int h = 0; h < 30; ++h) points.push_back({0.25 * x, 3.0, 0.25 * h});
    }
    check_against_tree(points, 0.5, "wall");
}

TEST(InsertableGrid, AFarOutlierTakesTheSparseTableAndStillAnswersAsTheTree) {
    // 1000 points and one 1e7 radii away: a table of every cell would not fit.
    std::mt19937_64 rng(9);
    std::uniform_real_distribution<double> xy(0.0, 20.0);
    std::vector<Eigen::Vector3d> points;
    for (int i = 0; i < 1000; ++i) points.push_back({xy(rng), xy(rng), 5.0});
    points.push_back({1e7, 2e6, 5.0});
    check_against_tree(points, 1.0, "far outlier");
}

TEST(InsertableGrid, IdsAreReportedAndOrderTiesById) {
    const std::vector<Eigen::Vector3d> points = {{0, 0, 0}, {1, 0, 0}, {-1, 0, 0}};
    InsertableGrid grid(points, {10, 20, 30}, 1.0);
    grid.insert({0, 1, 0}, 40);
    std::vector<Neighbour> found;
    grid.radius_search({0, 0, 0}, 1.0, found);
    ASSERT_EQ(found.size(), 4u);
    EXPECT_EQ(found[0].index, 10u);
    EXPECT_EQ(found[1].index, 20u);  // three at distance 1: by id
    EXPECT_EQ(found[2].index, 30u);
    EXPECT_EQ(found[3].index, 40u);
    grid.radius_search({0, 0, 0}, -1.0, found);
    EXPECT_TRUE(found.empty());
    EXPECT_FALSE(grid.any_within({5, 5, 5}, 1.0));
}

TEST(InsertableGrid, RefusesNonFinitePointsAndRadii) {
    const std::vector<Eigen::Vector3d> bad = {{0, 0, 0}, {std::nan(""), 0, 0}};
    EXPECT_THROW(InsertableGrid(bad, {}, 1.0), InputError);
    const std::vector<Eigen::Vector3d> good = {{0, 0, 0}};
    EXPECT_THROW(InsertableGrid(good, {}, 0.0), InvalidParameter);
    InsertableGrid grid(good, {}, 1.0);
    EXPECT_THROW(grid.insert({0, std::numeric_limits<double>::infinity(), 0}, 1), InputError);
}

// The cylinder query against every point tested by hand: tilted axes, points on the rim and on
// the caps, heights above and below the radius; then known answers on one axis.
TEST(InsertableGrid, CylinderQueriesMatchABruteForceTest) {
    std::mt19937_64 rng(9);
    std::uniform_real_distribution<double> coordinate(0.0, 6.0), unit(-1.0, 1.0);
    std::vector<Eigen::Vector3d> points;
    for (int i = 0; i < 600; ++i) {
        points.emplace_back(coordinate(rng), coordinate(rng), 0.3 * unit(rng));
    }
    InsertableGrid grid(points, {}, 0.5);
    for (int q = 0; q < 300; ++q) {
        const Eigen::Vector3d centre(coordinate(rng), coordinate(rng), 0.3 * unit(rng));
        const Eigen::Vector3d axis =
            Eigen::Vector3d(0.4 * unit(rng), 0.4 * unit(rng), 1.0).normalized();
        for (const auto& [radius, height] : {std::pair{0.3, 0.5}, {0.5, 0.2}, {0.2, 1.5}}) {
            bool want = false;
            for (const Eigen::Vector3d& p : points) {
                const Eigen::Vector3d d = p - centre;
                const double along = d.dot(axis);
                want = want || (std::abs(along) <= height &&
                                d.squaredNorm() - along * along <= radius * radius);
            }
            EXPECT_EQ(grid.any_within_cylinder(centre, axis, radius, height), want)
                << "query " << q << ", radius " << radius << ", height " << height;
        }
    }
    InsertableGrid one({{0.0, 0.0, 0.9}}, {}, 0.5);
    const Eigen::Vector3d up(0.0, 0.0, 1.0);
    EXPECT_TRUE(one.any_within_cylinder({0.0, 0.0, 0.0}, up, 0.1, 1.0));   // far above, on axis
    EXPECT_FALSE(one.any_within({0.0, 0.0, 0.0}, 0.5));                    // the sphere misses
    EXPECT_FALSE(one.any_within_cylinder({0.0, 0.0, 0.0}, up, 0.1, 0.8));  // past the cap
    EXPECT_FALSE(one.any_within_cylinder({0.2, 0.0, 0.0}, up, 0.1, 1.0));  // off the axis
    EXPECT_FALSE(one.any_within_cylinder({0.0, 0.0, 0.0}, up, -1.0, 1.0));
}

}  // namespace
}  // namespace lidar_refine
