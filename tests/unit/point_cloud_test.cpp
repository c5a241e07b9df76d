// The point cloud model: local frame (D1), selection and merge of refined points, insertion.
#include "lidar_refine/point_cloud.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "cli/class_selection.hpp"
#include "lidar_refine/error.hpp"

namespace lidar_refine {
namespace {

TEST(LocalFrame, OriginIsTheRoundedBoundingBoxCentre) {
    // Box x [500000.2, 500010.9] -> centre 500005.55 -> 500006; y [4e6, 4e6+3] -> 4000001.5 ->
    // 4000002.
    const std::vector<Eigen::Vector3d> world = {
        {500000.2, 4000000.0, 10.0}, {500010.9, 4000003.0, 12.4}, {500004.0, 4000001.0, 11.0}};
    const PointCloud cloud = make_point_cloud(world);
    EXPECT_EQ(cloud.origin, Eigen::Vector3d(500006.0, 4000002.0, 11.0));
    EXPECT_EQ(cloud.original_count, 3u);
    for (std::size_t i = 0; i < world.size(); ++i) {
        EXPECT_LT(cloud.positions[i].norm(), 10.0);
        EXPECT_NEAR((cloud.world(i) - world[i]).norm(), 0.0, 1e-9);
    }
    EXPECT_EQ(choose_local_origin({}), Eigen::Vector3d::Zero());
}

PointCloud small_classified_cloud() {
    PointCloud cloud = make_point_cloud({{0, 0, 0}, {1, 0, 0}, {2, 0, 5}, {3, 0, 5}, {4, 0, 0}});
    cloud.classification = {2, 6, 6, 5, 6};
    return cloud;
}

TEST(SelectAndMerge, RefinedPointsReturnToTheirPlacesAndInsertedOnesFollow) {
    const PointCloud full = small_classified_cloud();
    const std::vector<std::uint32_t> picked = {1, 2, 4};
    PointCloud sub = select_points(full, picked);
    ASSERT_EQ(sub.size(), 3u);
    EXPECT_EQ(sub.positions[1], full.positions[2]);
    sub.normals.assign(3, Eigen::Vector3d::UnitZ());
    sub.labels.assign(3, PointLabel::kBoundary);
    sub.positions[0].z() += 0.25;
    append_inserted_point(sub, Eigen::Vector3d(1.5, 0, 0), Eigen::Vector3d::UnitZ(),
                          PointLabel::kInsertedInterior, 0);
    const PointCloud out = merge_refined(full, picked, sub);
    ASSERT_EQ(out.size(), 6u);
    EXPECT_EQ(out.original_count, 5u);
    EXPECT_DOUBLE_EQ(out.positions[1].z(), full.positions[1].z() + 0.25);
    EXPECT_EQ(out.positions[3], full.positions[3]);  // class 5 passes through untouched
    EXPECT_EQ(out.labels[0], PointLabel::kInterior);
    EXPECT_EQ(out.labels[2], PointLabel::kBoundary);
    EXPECT_EQ(out.labels[5], PointLabel::kInsertedInterior);
    EXPECT_EQ(out.classification[5], 6);  // copied from the nearest original (sub point 0)
    EXPECT_EQ(out.positions[5], Eigen::Vector3d(1.5, 0, 0));
}

TEST(SelectAndMerge, RejectsInsertedPointsInTheSelection) {
    PointCloud full = small_classified_cloud();
    append_inserted_point(full, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(),
                          PointLabel::kInsertedInterior, 0);
    EXPECT_THROW(select_points(full, {5}), InputError);
}

TEST(Validate, NamesTheFirstNonFinitePoint) {
    PointCloud cloud = make_point_cloud({{0, 0, 0}, {1, 1, 1}});
    cloud.positions[1].y() = std::nan("");
    try {
        validate_point_cloud(cloud, "test");
        FAIL() << "expected InputError";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("point 1"), std::string::npos) << e.what();
    }
    PointCloud mismatched = make_point_cloud({{0, 0, 0}, {1, 1, 1}});
    mismatched.normals.resize(1);
    EXPECT_THROW(validate_point_cloud(mismatched, "test"), InputError);
}

TEST(Classes, DefaultRefinesBuildingsWhenPresentOtherwiseEverything) {
    const PointCloud cloud = small_classified_cloud();
    EXPECT_EQ(select_points_by_class(cloud, {}, false), (std::vector<std::uint32_t>{1, 2, 4}));
    EXPECT_EQ(select_points_by_class(cloud, parse_class_list("2,5"), true),
              (std::vector<std::uint32_t>{0, 3}));
    EXPECT_EQ(select_points_by_class(cloud, parse_class_list("all"), true).size(), 5u);
    PointCloud no_buildings = cloud;
    no_buildings.classification = {2, 2, 5, 5, 1};
    EXPECT_EQ(select_points_by_class(no_buildings, {}, false).size(), 5u);
    PointCloud unclassified = cloud;
    unclassified.classification.clear();
    EXPECT_EQ(select_points_by_class(unclassified, {}, false).size(), 5u);
    EXPECT_THROW(select_points_by_class(unclassified, {6}, true), InputError);
}

TEST(Classes, BadListsAndAbsentClassesAreErrors) {
    EXPECT_THROW(parse_class_list("6,x"), InvalidParameter);
    EXPECT_THROW(parse_class_list("256"), InvalidParameter);
    EXPECT_THROW(parse_class_list(""), InvalidParameter);
    try {
        select_points_by_class(small_classified_cloud(), {9}, true);
        FAIL() << "expected InputError";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("2,5,6"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace lidar_refine
