// XYZ / TXT reading and writing: column layouts, comments, CRLF, precision, malformed lines.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "lidar_refine/error.hpp"
#include "lidar_refine/io.hpp"
#include "support/cli_runner.hpp"
#include "support/io_fixtures.hpp"

namespace lidar_refine {
namespace {

using testing::TempDir;
using testing::write_file;

// The message of the IoError `read_xyz(path)` throws, or "" when it throws none.
std::string read_error(const std::string& path) {
    try {
        read_xyz(path);
    } catch (const IoError& e) {
        return e.what();
    }
    return "";
}

// x - origin is exact when |x - origin| <= |x| (Sterbenz), and adding the origin back then
// restores x exactly: always true for projected x and y. A z of 1.962 with origin 5 is
// shifted to -3.038, which has one bit less, so z comes back within one ulp of 5.
void expect_world(const PointCloud& cloud, std::size_t i, const Eigen::Vector3d& expected) {
    EXPECT_EQ(cloud.world(i).x(), expected.x()) << i;
    EXPECT_EQ(cloud.world(i).y(), expected.y()) << i;
    EXPECT_NEAR(cloud.world(i).z(), expected.z(), 1e-15) << i;
}

TEST(Xyz, ReadsThreeColumnsWithCommentsAndBlankLines) {
    TempDir dir("xyz_three");
    const std::string path = dir.file("roof.xyz");
    write_file(path,
               "# exported by a scanner\n"
               "// second comment style\n"
               "\n"
               "84890.881 447480.461 1.962\n"
               "   84890.834\t447480.242  5.045   \n"
               "\n"
               "84890.837 447480.705 8.639");  // no newline at the end
    const PointCloud cloud = read_xyz(path);
    ASSERT_EQ(cloud.size(), 3u);
    EXPECT_EQ(cloud.original_count, 3u);
    EXPECT_FALSE(cloud.has_normals());
    EXPECT_FALSE(cloud.has_labels());
    EXPECT_EQ(cloud.records, nullptr);
    // algorithm.md D1: bbox x 84890.834..84890.881 -> centre 84890.8575 -> 84891; y 447480.2415 ->
    // 447480; z (1.962 + 8.639) / 2 = 5.3005 -> 5.
    EXPECT_EQ(cloud.origin, Eigen::Vector3d(84891.0, 447480.0, 5.0));
    expect_world(cloud, 0, {84890.881, 447480.461, 1.962});
    expect_world(cloud, 1, {84890.834, 447480.242, 5.045});
    expect_world(cloud, 2, {84890.837, 447480.705, 8.639});
    EXPECT_DOUBLE_EQ(cloud.positions[0].x(), 84890.881 - 84891.0);
}

TEST(Xyz, ReadsSixColumnsAsNormals) {
    TempDir dir("xyz_six");
    const std::string path = dir.file("roof.txt");
    write_file(path, "1 2 3 0 0 1\n4 5 6 0.6 0 0.8\n");
    const PointCloud cloud = read_xyz(path);
    ASSERT_EQ(cloud.size(), 2u);
    ASSERT_TRUE(cloud.has_normals());
    EXPECT_EQ(cloud.normals[0], Eigen::Vector3d(0, 0, 1));
    EXPECT_EQ(cloud.normals[1], Eigen::Vector3d(0.6, 0, 0.8));
    EXPECT_EQ(cloud.origin, Eigen::Vector3d(3, 4, 5));  // centre (2.5, 3.5, 4.5) rounds away
    EXPECT_EQ(cloud.world(1), Eigen::Vector3d(4, 5, 6));
}

TEST(Xyz, ReadsCrlfLineEndingsSignsAndExponents) {
    TempDir dir("xyz_crlf");
    const std::string path = dir.file("dos.xyz");
    write_file(path, "# dos file\r\n+1e2 -2.5E-1 3\r\n\r\n7.25 8 -9.5\r\n");
    const PointCloud cloud = read_xyz(path);
    ASSERT_EQ(cloud.size(), 2u);
    EXPECT_EQ(cloud.world(0), Eigen::Vector3d(100.0, -0.25, 3.0));
    EXPECT_EQ(cloud.world(1), Eigen::Vector3d(7.25, 8.0, -9.5));
}

TEST(Xyz, WritesSixDecimalsAndReadsBackWithinAMicrometre) {
    std::mt19937 rng(20240611);
    std::uniform_real_distribution<double> dx(0.0, 100.0);
    std::vector<Eigen::Vector3d> world;
    for (int i = 0; i < 500; ++i) {
        world.emplace_back(5e5 + dx(rng), 4e6 + dx(rng), 20.0 + dx(rng) * 0.1);
    }
    PointCloud cloud = make_point_cloud(world);
    for (int i = 0; i < 500; ++i) {
        cloud.normals.push_back(Eigen::Vector3d(dx(rng) - 50, dx(rng) - 50, dx(rng)).normalized());
    }
    TempDir dir("xyz_precision");
    const std::string path = dir.file("out.xyz");
    write_xyz(path, cloud, WriteOptions{});
    const PointCloud back = read_xyz(path);
    ASSERT_EQ(back.size(), cloud.size());
    ASSERT_TRUE(back.has_normals());
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        // Six decimals round to within 0.5e-6; the double text conversion adds < 1e-9.
        EXPECT_LE((back.world(i) - world[i]).cwiseAbs().maxCoeff(), 0.5e-6 + 1e-9) << i;
        EXPECT_LE((back.normals[i] - cloud.normals[i]).cwiseAbs().maxCoeff(), 0.5e-6 + 1e-12);
    }
}

TEST(Xyz, WritesTheDocumentedText) {
    PointCloud cloud =
        make_point_cloud({{500000.1234564, 4000000.0, 12.5}, {-1.0, 2.0, 0.0000004}});
    cloud.normals = {{0, 0, 1}, {0.6, -0.8, 0}};
    cloud.labels = {PointLabel::kBoundary, PointLabel::kInterior};  // XYZ never carries labels
    TempDir dir("xyz_text");
    const std::string with = dir.file("with.xyz");
    const std::string without = dir.file("without.xyz");
    write_xyz(with, cloud, WriteOptions{});
    WriteOptions no_normals;
    no_normals.write_normals = false;
    write_xyz(without, cloud, no_normals);
    EXPECT_EQ(testing::read_file_bytes(with),
              "500000.123456 4000000.000000 12.500000 0.000000 0.000000 1.000000\n"
              "-1.000000 2.000000 0.000000 0.600000 -0.800000 0.000000\n");
    EXPECT_EQ(testing::read_file_bytes(without),
              "500000.123456 4000000.000000 12.500000\n"
              "-1.000000 2.000000 0.000000\n");
}

TEST(Xyz, RejectsMalformedLinesNamingTheLine) {
    TempDir dir("xyz_bad");
    struct Case {
        const char* content;
        const char* fragment;
    };
    const Case cases[] = {
        {"1 2 3\n4 5 6\n7 8\n", "line 3: has 2 values but line 1 has 3"},
        {"# c\n1 2 3 0 0 1\n1 2 3\n", "line 3: has 3 values but line 2 has 6"},
        {"1 2 3 4\n", "line 1: has 4 values; expected 3 (x y z) or 6"},
        {"1 2 3 4 5 6 7\n", "line 1: has 7 values; expected 3"},
        {"1 2\n", "line 1: has 2 values"},
        {"1 2 3\n1 nan 3\n", "line 2: value 'nan' is not finite"},
        {"1 2 3\n1 2 -inf\n", "line 2: value '-inf' is not finite"},
        {"1 2 3\n\n1.5 2.5 3.5abc\n", "line 3: value '3.5abc' is not a number"},
        {"x y z\n1 2 3\n", "line 1: value 'x' is not a number"},
        {"1,2,3\n", "line 1: value '1,2,3' is not a number"},
        {"1 2 1e999\n", "line 1: value '1e999' is not a number"},
    };
    for (const auto& c : cases) {
        const std::string path = dir.file("bad.xyz");
        write_file(path, c.content);
        const std::string message = read_error(path);
        EXPECT_NE(message.find("xyz: '" + path + "' " + c.fragment), std::string::npos)
            << "content: " << c.content << "\nmessage: " << message;
    }
}

// What the writer gives for a 0-point cloud (an empty file) reads back as 0 points.
TEST(Xyz, FileWithoutPointsReadsAsZeroPoints) {
    TempDir dir("xyz_empty");
    for (const char* content : {"", "\n\n", "# only a comment\n// and another\n"}) {
        const std::string path = dir.file("none.xyz");
        write_file(path, content);
        const PointCloud cloud = read_xyz(path);
        EXPECT_EQ(cloud.size(), 0u) << content;
        EXPECT_EQ(cloud.original_count, 0u) << content;
    }
}

TEST(Xyz, ReadsARealBuilding) {
    // delft_ahn3_1.xyz: 7581 points per data/real/README.md; its first line is
    // "84890.881 447480.461 1.962".
    const std::string path = std::string(LIDAR_REFINE_DATA_DIR) + "/buildings/delft_ahn3_1.xyz";
    const PointCloud cloud = read_xyz(path);
    ASSERT_EQ(cloud.size(), 7581u);
    expect_world(cloud, 0, {84890.881, 447480.461, 1.962});
    // README: z range 1.83 .. 12.04, so the origin's z is round((1.83 + 12.04) / 2) = 7.
    EXPECT_EQ(cloud.origin.z(), 7.0);
    // 38 x 28 m with the origin at the rounded centre: local coordinates stay within ~20 m.
    for (const auto& p : cloud.positions) EXPECT_LT(p.cwiseAbs().maxCoeff(), 20.0);
}

}  // namespace
}  // namespace lidar_refine
