// Synthetic scenes: sizes, sampling patterns, noise, determinism, offsets and options, each
// checked against values derived by hand in the comments (the truth: synth_truth_test.cpp).
#include "synth/synth.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "core/constants.hpp"
#include "lidar_refine/error.hpp"
#include "neighbours/neighbours.hpp"

namespace lidar_refine {
namespace {

const double kTan30 = std::tan(kPi / 6.0);

SceneOptions clean(Sampling sampling = Sampling::kGrid) {
    SceneOptions options;
    options.sampling = sampling;
    options.noise_sigma = 0.0;
    return options;
}

std::vector<Eigen::Vector3d> world_points(const PointCloud& cloud) {
    std::vector<Eigen::Vector3d> out;
    for (std::size_t i = 0; i < cloud.size(); ++i) out.push_back(cloud.world(i));
    return out;
}

// Distance from each point to its nearest other point.
std::vector<double> nearest_distances(const std::vector<Eigen::Vector3d>& points) {
    const PointIndex index(points, SearchSpace::k3d);
    std::vector<double> out;
    std::vector<Neighbour> found;
    for (std::size_t i = 0; i < points.size(); ++i) {
        index.knn_search(points[i], 2, found);
        out.push_back(std::sqrt(found[1].distance_sq));
    }
    return out;
}

double median(std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
}

TEST(SynthTest, CatalogueNamesEveryScene) {
    std::set<std::string> names;
    for (const auto& [name, description] : scene_catalogue()) {
        EXPECT_FALSE(description.empty()) << name;
        names.insert(name);
    }
    const std::set<std::string> expected = {
        "two-blocks", "square-hole", "wedge", "nonuniform-plane", "gable", "plane", "hip",
        "l-shape",    "round",       "tile"};
    EXPECT_EQ(names, expected);
}

TEST(SynthTest, UnknownSceneListsValidNames) {
    try {
        make_scene("castle", clean());
        FAIL() << "no exception";
    } catch (const InvalidParameter& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find("'castle'"), std::string::npos) << message;
        EXPECT_NE(message.find("square-hole"), std::string::npos) << message;
    }
}

TEST(SynthTest, NoiseFreeScenesScoreZero) {
    for (const auto& [name, description] : scene_catalogue()) {
        for (const Sampling sampling : {Sampling::kGrid, Sampling::kJitter, Sampling::kScanlines}) {
            SceneOptions options = clean(sampling);
            options.target_points = 20000;
            const SyntheticScene scene = make_scene(name, options);
            ASSERT_GT(scene.cloud.size(), 900u) << name;
            EXPECT_EQ(scene.cloud.classification.size(), scene.cloud.size()) << name;
            EXPECT_TRUE(scene.cloud.normals.empty() && scene.cloud.roof_blocks.empty()) << name;
            const double s = scene.nominal_spacing;
            EXPECT_DOUBLE_EQ(s, 0.5) << name;
            const SceneMetrics m = evaluate_scene(*scene.truth, scene.cloud, 1.5 * s);
            const std::string where = name + " sampling " + std::to_string(int(sampling));
            EXPECT_LT(m.interior_mean, 1e-9) << where;
            EXPECT_EQ(m.outside_fraction, 0.0) << where;
            // Grid and jitter leave no sample farther than s / sqrt(2) from a point. Scan lines
            // leave at most sqrt(3) s / 2 between lines, but up to sqrt(3) s between the outline
            // and the first line: thin strips along the edges. The graded scene thins random
            // lines, which leaves gaps.
            if (sampling != Sampling::kScanlines) {
                EXPECT_LT(m.uncovered_fraction, 1e-3) << where;
            } else if (name != "nonuniform-plane") {
                EXPECT_LT(m.uncovered_fraction, 1e-2) << where;
            }
            EXPECT_LT(m.ground_mean, 1e-9) << where;
        }
    }
}

TEST(SynthTest, NoisyPlaneInteriorMeanIsHalfNormalMean) {
    // Isotropic noise moves a point off the plane by |N(0, sigma^2)| in z; away from the edges
    // that is its distance, whose mean is sigma sqrt(2 / pi).
    SceneOptions options = clean();
    options.density = 16.0;  // 6561 points: the mean's standard error is under 1%
    options.noise_sigma = 0.05;
    const SyntheticScene scene = make_scene("plane", options);
    const SceneMetrics m = evaluate_scene(*scene.truth, scene.cloud, scene.nominal_spacing);
    const double expected = 0.05 * std::sqrt(2.0 / kPi);
    EXPECT_NEAR(m.interior_mean, expected, 0.05 * expected) << "seed " << options.seed;
}

TEST(SynthTest, WedgeSampleCounts) {
    SceneOptions options = clean();
    EXPECT_EQ(make_scene("wedge", options).cloud.size(), 15625u);  // 125 x 125
    options.sampling = Sampling::kRandom;
    EXPECT_EQ(make_scene("wedge", options).cloud.size(), 15625u);
    options.keep_fraction = 0.2;
    EXPECT_EQ(make_scene("wedge", options).cloud.size(), 3125u);
    options.keep_fraction = 0.05;
    EXPECT_EQ(make_scene("wedge", options).cloud.size(), 781u);  // round(781.25)
}

TEST(SynthTest, WedgeDefaultNoiseIsOnePercentOfDiagonal) {
    // The wedge spans 62 x 62 m and rises 31 tan(30 deg) m to its ridge.
    const double diagonal = std::sqrt(2.0 * 62.0 * 62.0 + std::pow(31.0 * kTan30, 2));
    SceneOptions options = clean();
    const PointCloud exact = make_scene("wedge", options).cloud;
    options.noise_sigma = -1.0;
    const PointCloud noisy = make_scene("wedge", options).cloud;
    ASSERT_EQ(exact.size(), noisy.size());
    double squares = 0.0;
    for (std::size_t i = 0; i < exact.size(); ++i) {
        squares += (noisy.world(i) - exact.world(i)).squaredNorm();
    }
    const double sigma = std::sqrt(squares / (3.0 * static_cast<double>(exact.size())));
    // 46,875 draws: the estimate's relative standard error is 0.3%.
    EXPECT_NEAR(sigma, 0.01 * diagonal, 0.01 * 0.01 * diagonal);
}

TEST(SynthTest, ScanlinesAreThreeTimesFinerAlongTrack) {
    const SyntheticScene scene = make_scene("plane", clean(Sampling::kScanlines));
    const auto points = world_points(scene.cloud);
    const PointIndex index(points, SearchSpace::k3d);
    // Along-track direction: the mean direction of nearest-neighbour vectors (angles doubled
    // so that v and -v agree).
    double c = 0.0, s = 0.0;
    std::vector<double> along;
    std::vector<Neighbour> found;
    for (const auto& p : points) {
        index.knn_search(p, 2, found);
        const Eigen::Vector3d d = points[found[1].index] - p;
        const double angle = std::atan2(d.y(), d.x());
        c += std::cos(2.0 * angle);
        s += std::sin(2.0 * angle);
        along.push_back(d.norm());
    }
    const double direction = 0.5 * std::atan2(s, c);
    EXPECT_NEAR(std::abs(direction) * 180.0 / kPi, 7.0, 0.5);  // not grid aligned
    // Across-track: gaps between the distinct perpendicular offsets of the lines.
    std::vector<double> offsets;
    for (const auto& p : points) {
        offsets.push_back(-p.x() * std::sin(direction) + p.y() * std::cos(direction));
    }
    std::sort(offsets.begin(), offsets.end());
    std::vector<double> gaps;
    for (std::size_t i = 1; i < offsets.size(); ++i) {
        if (offsets[i] - offsets[i - 1] > 0.05) gaps.push_back(offsets[i] - offsets[i - 1]);
    }
    const double along_track = median(along);
    const double across_track = median(gaps);
    EXPECT_NEAR(along_track, 0.5 / std::sqrt(3.0), 1e-3);
    EXPECT_NEAR(across_track, 0.5 * std::sqrt(3.0), 1e-3);
    EXPECT_NEAR(across_track / along_track, 3.0, 0.01);
    // Density stays 1 / s^2 = 4 per m^2 over the 400 m^2 roof.
    EXPECT_NEAR(static_cast<double>(points.size()), 1600.0, 0.03 * 1600.0);
}

TEST(SynthTest, TileReachesTargetWithBothClasses) {
    for (const std::size_t target : {std::size_t{30000}, std::size_t{0}}) {
        SceneOptions options = clean();
        options.target_points = target;
        const SyntheticScene scene = make_scene("tile", options);
        const double wanted = target ? static_cast<double>(target) : 100000.0;
        EXPECT_NEAR(static_cast<double>(scene.cloud.size()), wanted, 0.1 * wanted);
        std::size_t ground = 0, building = 0;
        for (std::size_t i = 0; i < scene.cloud.size(); ++i) {
            const std::uint8_t c = scene.cloud.classification[i];
            ASSERT_TRUE(c == 2 || c == 6) << "point " << i;
            const Eigen::Vector3d w = scene.cloud.world(i);
            if (c == 2) {
                ++ground;
                EXPECT_EQ(w.z(), 0.0);
                EXPECT_FALSE(scene.truth->inside_footprint(w)) << "ground point " << i;
            } else {
                ++building;
                EXPECT_GE(w.z(), 4.0);  // eaves are at least 4 m up
            }
        }
        EXPECT_GT(ground, scene.cloud.size() / 5);
        EXPECT_GT(building, scene.cloud.size() / 5);
    }
}

TEST(SynthTest, OffsetShiftsWorldAndKeepsLocalFrameSmall) {
    SceneOptions options = clean(Sampling::kJitter);
    options.noise_sigma = 0.1;
    const SyntheticScene base = make_scene("gable", options);
    options.offset = Eigen::Vector3d(5e5, 4e6, 0.0);
    const SyntheticScene shifted = make_scene("gable", options);
    ASSERT_EQ(base.cloud.size(), shifted.cloud.size());
    EXPECT_GT(shifted.cloud.origin.y(), 4e6);
    for (std::size_t i = 0; i < base.cloud.size(); ++i) {
        EXPECT_LT(shifted.cloud.positions[i].cwiseAbs().maxCoeff(), 20.0);
        const Eigen::Vector3d delta = shifted.cloud.world(i) - base.cloud.world(i);
        EXPECT_LT((delta - options.offset).norm(), 1e-8) << "point " << i;
    }
    const SceneMetrics a = evaluate_scene(*base.truth, base.cloud, 0.75);
    const SceneMetrics b = evaluate_scene(*shifted.truth, shifted.cloud, 0.75);
    EXPECT_NEAR(a.interior_mean, b.interior_mean, 1e-8);
    EXPECT_NEAR(a.uncovered_fraction, b.uncovered_fraction, 1e-12);
    EXPECT_EQ(a.outside_fraction, b.outside_fraction);
    // The truth moved too: a point on the shifted ridge is on the surface.
    const Eigen::Vector3d ridge(5e5 + 5.0, 4e6 + 6.0, 10.0 + 6.0 * kTan30);
    EXPECT_LT(shifted.truth->distance_to_surface(ridge), 1e-8);
}

TEST(SynthTest, SameSeedSameCloudOtherSeedOtherCloud) {
    for (const std::string name : {"square-hole", "tile"}) {
        SceneOptions options;
        options.sampling = Sampling::kRandom;
        options.noise_sigma = 0.1;
        options.keep_fraction = 0.7;
        options.holes = 3;
        options.target_points = 10000;
        const PointCloud a = make_scene(name, options).cloud;
        const PointCloud b = make_scene(name, options).cloud;
        EXPECT_EQ(a.positions, b.positions) << name;
        EXPECT_EQ(a.classification, b.classification) << name;
        options.seed = 2;
        const PointCloud c = make_scene(name, options).cloud;
        EXPECT_NE(a.positions, c.positions) << name;
    }
}

TEST(SynthTest, TwoBlocksWedgeEaveSitsAboveTheFlatEdge) {
    const SyntheticScene scene = make_scene("two-blocks", clean());
    std::vector<Eigen::Vector3d> flat, wedge;
    for (std::size_t i = 0; i < scene.cloud.size(); ++i) {
        const Eigen::Vector3d w = scene.cloud.world(i);
        (w.z() < 8.0 ? flat : wedge).push_back(w);
    }
    ASSERT_FALSE(flat.empty());
    ASSERT_FALSE(wedge.empty());
    double min_gap = 1e9;
    std::size_t stacked = 0;  // wedge eave samples straight above flat edge samples
    for (const auto& f : flat) {
        EXPECT_NEAR(f.z(), 6.0, 1e-12);
        for (const auto& w : wedge) {
            min_gap = std::min(min_gap, (f - w).norm());
            if ((f.head<2>() - w.head<2>()).norm() < 1e-9) {
                EXPECT_NEAR(w.z() - f.z(), 4.0, 1e-12);
                ++stacked;
            }
        }
    }
    EXPECT_EQ(stacked, 25u);  // the shared 12 m edge at x = 16 in 0.5 m steps
    // The nearest cross-block samples are the stacked pairs, 4 m apart: far more than the
    // 2 s = 1 m height step of the roof-block rule, so the blocks stay apart.
    EXPECT_GT(min_gap, 3.0);
}

TEST(SynthTest, NonuniformPlaneDensityGrowsFourfold) {
    // Density grows as 4^t across x (t in [0, 1]); the east quarter over the west quarter
    // holds (4 - 4^0.75) / (4^0.25 - 1) = 2.83 times the points.
    const double expected = (4.0 - std::pow(4.0, 0.75)) / (std::pow(4.0, 0.25) - 1.0);
    for (const Sampling sampling : {Sampling::kGrid, Sampling::kRandom}) {
        SceneOptions options = clean(sampling);
        options.density = 16.0;  // enough points for the ratio to be within 4% (1 SE)
        const SyntheticScene scene = make_scene("nonuniform-plane", options);
        double west = 0.0, east = 0.0;
        for (std::size_t i = 0; i < scene.cloud.size(); ++i) {
            const double x = scene.cloud.world(i).x();
            west += x < 7.5 ? 1.0 : 0.0;
            east += x > 22.5 ? 1.0 : 0.0;
        }
        EXPECT_NEAR(east / west, expected, 0.1 * expected) << "sampling " << int(sampling);
        // Local spacing s 2^(0.5 - t): the quarters' median nearest-neighbour distances,
        // taken near t = 1/8 and t = 7/8, differ by about 2^0.75 = 1.68.
        const auto points = world_points(scene.cloud);
        const auto spacing = nearest_distances(points);
        std::vector<double> west_spacing, east_spacing;
        for (std::size_t i = 0; i < points.size(); ++i) {
            if (points[i].x() < 7.5) west_spacing.push_back(spacing[i]);
            if (points[i].x() > 22.5) east_spacing.push_back(spacing[i]);
        }
        const double spacing_ratio = median(west_spacing) / median(east_spacing);
        EXPECT_NEAR(spacing_ratio, std::pow(2.0, 0.75), 0.1 * std::pow(2.0, 0.75));
    }
}

TEST(SynthTest, BadOptionsNameTheField) {
    const auto expect_message = [](SceneOptions options, const std::string& text) {
        try {
            options.validate();
            FAIL() << "no exception for " << text;
        } catch (const InvalidParameter& e) {
            EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
        }
    };
    SceneOptions o;
    o.density = -1.0;
    expect_message(o, "density -1");
    o = {};
    o.density = 2e4;
    expect_message(o, "density 20000");
    o = {};
    o.noise_sigma = std::nan("");
    expect_message(o, "noise_sigma nan");
    o = {};
    o.keep_fraction = 0.0;
    expect_message(o, "keep_fraction 0");
    o = {};
    o.keep_fraction = 1.5;
    expect_message(o, "keep_fraction 1.5");
    o = {};
    o.holes = 1001;
    expect_message(o, "holes 1001");
    o = {};
    o.holes = -2;
    expect_message(o, "holes -2");
    o = {};
    o.target_points = 60000000;
    expect_message(o, "target_points 60000000");
    o = {};
    o.offset.x() = std::numeric_limits<double>::infinity();
    expect_message(o, "offset (inf");
    o = {};
    o.sampling = static_cast<Sampling>(9);
    expect_message(o, "sampling 9");
}

}  // namespace
}  // namespace lidar_refine
