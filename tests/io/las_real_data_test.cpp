// The real aerial LiDAR samples (LIDAR_REFINE_DATA_DIR, counts from its README.md): point and
// per-class counts, CRS kind, extents, and a read-write-read that keeps every record.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <map>

#include "lidar_refine/io.hpp"
#include "support/las_fixtures.hpp"

namespace lidar_refine {
namespace {

struct RealFile {
    std::string name;
    std::string format;
    std::string crs_kind;
    std::size_t points;
    std::map<int, std::size_t> classes;
};

std::string data_path(const std::string& name) {
    return std::string(LIDAR_REFINE_DATA_DIR) + "/" + name;
}

const std::vector<RealFile>& real_files() {
    static const std::vector<RealFile> files = {
        {"delft_ahn3_crop.las",
         "LAS 1.2, point format 1, 28-byte records",
         "",
         347317,
         {{1, 106833}, {2, 109913}, {6, 129944}, {9, 118}, {26, 509}}},
        {"zurich_lastools.las",
         "LAS 1.2, point format 1, 28-byte records",
         "",
         656837,
         {{2, 171354},
          {3, 20228},
          {4, 37072},
          {5, 98061},
          {6, 156178},
          {7, 579},
          {12, 172798},
          {17, 567}}},
        {"fusa_lastools.las",
         "LAS 1.1, point format 1, 28-byte records",
         "GeoTIFF",
         277573,
         {{1, 17553}, {2, 180868}, {5, 37030}, {6, 42122}}},
        {"house_lastools.las",
         "LAS 1.2, point format 1, 28-byte records",
         "GeoTIFF",
         57084,
         {{1, 3579}, {2, 25545}, {5, 20885}, {6, 7075}}},
    };
    return files;
}

class LasRealData : public ::testing::TestWithParam<RealFile> {};

TEST_P(LasRealData, CountsClassesAndCrsMatchTheDataReadme) {
    const RealFile& expected = GetParam();
    const PointCloud cloud = read_las(data_path(expected.name));
    ASSERT_EQ(cloud.size(), expected.points);
    EXPECT_EQ(cloud.original_count, expected.points);
    std::map<int, std::size_t> classes;
    for (const auto c : cloud.classification) ++classes[c];
    EXPECT_EQ(classes, expected.classes);
    const FileSummary summary = summarise_source(cloud);
    EXPECT_EQ(summary.format, expected.format);
    EXPECT_EQ(summary.crs_kind, expected.crs_kind);
    // The local frame keeps coordinates small: every point within the tile's half-extent.
    for (const auto& p : cloud.positions) ASSERT_LT(p.cwiseAbs().maxCoeff(), 300.0);
}

std::string sample_name(const ::testing::TestParamInfo<RealFile>& param) {
    return param.param.name.substr(0, param.param.name.find('_'));
}

INSTANTIATE_TEST_SUITE_P(Samples, LasRealData, ::testing::ValuesIn(real_files()), sample_name);

TEST(LasRealFiles, HouseExtentMatchesTheHeader) {
    const PointCloud cloud = read_las(data_path("house_lastools.las"));
    Eigen::Vector3d lo = cloud.world(0);
    Eigen::Vector3d hi = lo;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        lo = lo.cwiseMin(cloud.world(i));
        hi = hi.cwiseMax(cloud.world(i));
    }
    // Header bounds of house_lastools.las (README: x 309227-309269, y 6143455-6143497).
    EXPECT_NEAR(lo.x(), 309227.0, 1e-6);
    EXPECT_NEAR(hi.x(), 309268.99, 1e-6);
    EXPECT_NEAR(lo.y(), 6143455.0, 1e-6);
    EXPECT_NEAR(hi.y(), 6143496.99, 1e-6);
    EXPECT_NEAR(lo.z(), 451.4, 1e-6);
    EXPECT_NEAR(hi.z(), 471.39, 1e-6);
}

TEST(LasRealFiles, HouseReadWriteReadReproducesTheFile) {
    test::TempDir dir;
    const std::string input = data_path("house_lastools.las");
    write_las(dir.file("house.las"), read_las(input), {});
    const PointCloud again = read_las(dir.file("house.las"));
    const PointCloud original = read_las(input);
    ASSERT_EQ(again.records->bytes, original.records->bytes);
    EXPECT_EQ(test::read_bytes(dir.file("house.las")), test::read_bytes(input));
}

TEST(LasRealFiles, ZurichRewriteCorrectsOnlyItsStaleZBounds) {
    // zurich_lastools.las declares z in [547.29, 573.87]; its points span [506.23, 573.9]
    // (checked independently with laspy). Everything else of the file comes out unchanged.
    test::TempDir dir;
    const std::string input = data_path("zurich_lastools.las");
    write_las(dir.file("zurich.las"), read_las(input), {});
    const auto in = test::read_bytes(input);
    const auto out = test::read_bytes(dir.file("zurich.las"));
    ASSERT_EQ(in.size(), out.size());
    EXPECT_NEAR(test::get_f64(out, 211), 573.9, 1e-9);
    EXPECT_NEAR(test::get_f64(out, 219), 506.23, 1e-9);
    EXPECT_TRUE(std::equal(in.begin(), in.begin() + 211, out.begin()));
    EXPECT_TRUE(std::equal(in.begin() + 227, in.end(), out.begin() + 227));
}

}  // namespace
}  // namespace lidar_refine
