// Progress of the long passes: reported at most as often as asked, never backwards, never 1
// before the stage's end; and the pipeline's stages each go from 0 to 1.
#include "pipeline/progress_meter.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <map>
#include <string>
#include <vector>

#include "lidar_refine/refine.hpp"
#include "synth/synth.hpp"

namespace lidar_refine {
namespace {

TEST(ProgressMeter, ReportsEveryStrideNeverBackwardsAndBelowOne) {
    std::vector<double> heard;
    ProgressMeter meter([&](double f) { heard.push_back(f); }, std::chrono::seconds(0), 3);
    for (const double f : {0.1, 0.2, 0.3, 0.25, 0.5, 0.4, 0.9, 1.5, 2.0, -1.0, 0.6, 0.7}) {
        meter.update(f);
    }
    // The 3rd, 6th, 9th and 12th updates: 0.3, 0.4, 2.0 and 0.7.
    ASSERT_EQ(heard.size(), 4u);
    EXPECT_DOUBLE_EQ(heard[0], 0.3);
    EXPECT_DOUBLE_EQ(heard[1], 0.4);  // the 6th update; 0.5 was the 5th, not reported
    EXPECT_LT(heard[2], 1.0);         // 2.0 clamped below 1: the caller announces 1
    EXPECT_GT(heard[2], 0.99);
    EXPECT_DOUBLE_EQ(heard[3], heard[2]);  // 0.7 after 0.999: held, never backwards
}

TEST(ProgressMeter, WaitsForTheInterval) {
    int heard = 0;
    ProgressMeter meter([&](double) { ++heard; }, std::chrono::hours(1), 1);
    for (int k = 0; k < 1000; ++k) meter.update(k / 1000.0);
    EXPECT_EQ(heard, 0);
    ProgressMeter silent({}, std::chrono::seconds(0), 1);
    silent.update(0.5);  // no sink: nothing to call, nothing to crash
}

TEST(ProgressMeter, EveryStageOfARefineGoesFromZeroToOne) {
    SceneOptions options;
    options.target_points = 3000;
    options.noise_sigma = 0.03;
    PointCloud cloud = make_scene("gable", options).cloud;
    std::map<std::string, std::vector<double>> heard;
    const ProgressSink sink = [&](const std::string& stage, double f) {
        heard[stage].push_back(f);
    };
    auto backend = make_reference_backend();
    refine_point_cloud(cloud, RefineParams{}, *backend, RefineSteps{}, sink);
    for (const char* stage : {"neighbour_lists", "boundary_detection", "interior_upsampling",
                              "boundary_upsampling", "feature_enhancing"}) {
        ASSERT_TRUE(heard.count(stage)) << stage;
    }
    for (const auto& [stage, fractions] : heard) {
        ASSERT_GE(fractions.size(), 2u) << stage;
        EXPECT_EQ(fractions.front(), 0.0) << stage;
        EXPECT_EQ(fractions.back(), 1.0) << stage;
        for (std::size_t k = 1; k < fractions.size(); ++k) {
            EXPECT_GE(fractions[k], fractions[k - 1]) << stage;
            EXPECT_LE(fractions[k], 1.0) << stage;
        }
    }
}

}  // namespace
}  // namespace lidar_refine
