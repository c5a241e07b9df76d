// Bad input through the library's front door (read_point_cloud / write_point_cloud): every
// failure is an IoError naming the file and the problem, and a failed write leaves nothing
// behind in the output folder.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "lidar_refine/error.hpp"
#include "lidar_refine/io.hpp"
#include "support/cli_runner.hpp"
#include "support/io_fixtures.hpp"

namespace lidar_refine {
namespace {

using testing::TempDir;
using testing::write_file;

const char* const kExtensions[] = {".las", ".ply", ".xyz"};

// The IoError message of reading `path`; fails the test when another exception or none comes.
std::string read_error(const std::string& path) {
    try {
        read_point_cloud(path);
    } catch (const IoError& e) {
        return e.what();
    } catch (const std::exception& e) {
        ADD_FAILURE() << "expected IoError, got: " << e.what();
        return "";
    }
    ADD_FAILURE() << "reading " << path << " did not throw";
    return "";
}

std::string write_error(const std::string& path, const PointCloud& cloud) {
    try {
        write_point_cloud(path, cloud);
    } catch (const IoError& e) {
        return e.what();
    } catch (const std::exception& e) {
        ADD_FAILURE() << "expected IoError, got: " << e.what();
        return "";
    }
    ADD_FAILURE() << "writing " << path << " did not throw";
    return "";
}

bool contains(const std::string& text, const std::string& fragment) {
    return text.find(fragment) != std::string::npos;
}

PointCloud small_cloud() {
    PointCloud cloud = make_point_cloud(
        {{500000.25, 4000000.5, 12.0}, {500001.25, 4000000.5, 12.5}, {500000.25, 4000001.5, 13.0}});
    cloud.normals.assign(3, Eigen::Vector3d::UnitZ());
    cloud.labels = {PointLabel::kInterior, PointLabel::kBoundary, PointLabel::kInterior};
    return cloud;
}

TEST(BadInput, MissingFileOfEachFormat) {
    TempDir dir("bad_missing");
    for (const char* ext : kExtensions) {
        const std::string path = dir.file(std::string("absent") + ext);
        const std::string message = read_error(path);
        EXPECT_TRUE(contains(message, path)) << message;
        EXPECT_TRUE(contains(message, "No such file or directory")) << message;
    }
}

TEST(BadInput, EmptyFileOfEachFormat) {
    TempDir dir("bad_empty");
    for (const char* ext : kExtensions) {
        const std::string path = dir.file(std::string("empty") + ext);
        write_file(path, "");
        if (std::string(ext) == ".xyz") {  // a text file without lines: 0 points, as written
            EXPECT_EQ(read_point_cloud(path).size(), 0u);
            continue;
        }
        const std::string message = read_error(path);
        EXPECT_TRUE(contains(message, path)) << message;
        EXPECT_TRUE(contains(message, "empty")) << message;
    }
}

TEST(BadInput, DirectoryInsteadOfAFile) {
    TempDir dir("bad_directory");
    const std::string path = dir.file("folder.xyz");
    std::filesystem::create_directory(path);
    const std::string message = read_error(path);
    EXPECT_EQ(message, "xyz: cannot open '" + path + "': it is a directory");
}

TEST(BadInput, UnknownAndCompressedExtensions) {
    TempDir dir("bad_extension");
    const std::string pcd = dir.file("cloud.pcd");
    write_file(pcd, "1 2 3\n");
    const std::string unknown = read_error(pcd);
    EXPECT_TRUE(contains(unknown, pcd)) << unknown;
    EXPECT_TRUE(contains(unknown, "unknown extension '.pcd'")) << unknown;
    EXPECT_TRUE(contains(write_error(dir.file("out.pcd"), small_cloud()), "unknown extension"));

    const std::string laz = dir.file("tile.LAZ");
    write_file(laz, "LASF");
    const std::string compressed = read_error(laz);
    EXPECT_TRUE(contains(compressed, laz)) << compressed;
    EXPECT_TRUE(contains(compressed, "compressed LAS (LAZ), which is not supported")) << compressed;
    EXPECT_TRUE(contains(compressed, "python -m lidar_refine refine IN.laz OUT.laz")) << compressed;
    EXPECT_EQ(dir.listing(), "cloud.pcd\ntile.LAZ\n");  // nothing was written for out.pcd
}

TEST(BadInput, NanAndGarbageInXyz) {
    TempDir dir("bad_xyz");
    const std::string nan_path = dir.file("nan.xyz");
    write_file(nan_path, "1 2 3\n4 NaN 6\n");
    EXPECT_EQ(read_error(nan_path), "xyz: '" + nan_path + "' line 2: value 'NaN' is not finite");
    const std::string garbage = dir.file("garbage.txt");
    write_file(garbage, "1 2 3\n\x89PNG\r\n");
    EXPECT_EQ(read_error(garbage),
              "xyz: '" + garbage +
                  "' line 2: value '?PNG' is not a number (expected whitespace-separated x y z "
                  "[nx ny nz])");
}

TEST(BadInput, PlyWithoutVertexElement) {
    TempDir dir("bad_ply_vertex");
    const std::string path = dir.file("mesh.ply");
    write_file(path,
               "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_index\n"
               "end_header\n3 0 1 2\n");
    EXPECT_EQ(read_error(path), "ply: '" + path + "' has no vertex element");
}

TEST(BadInput, TruncatedBinaryPly) {
    TempDir dir("bad_ply_truncated");
    const std::string path = dir.file("cut.ply");
    testing::LittleEndian data;
    for (int v = 0; v < 7; ++v) data.put(1.0 * v).put(2.0).put(3.0);  // 7 of 10 vertices
    write_file(path,
               "ply\nformat binary_little_endian 1.0\nelement vertex 10\nproperty double x\n"
               "property double y\nproperty double z\nend_header\n" +
                   data.bytes().substr(0, 7 * 24 - 5));
    EXPECT_EQ(read_error(path),
              "ply: '" + path +
                  "' is truncated: the header declares 10 vertices of 24 bytes (240 bytes) but "
                  "only 163 bytes of vertex data are there");
}

TEST(BadInput, UnwritableOutputFolderOfEachFormat) {
    TempDir dir("bad_output");
    // A regular file where the folder should be: ENOTDIR even for root, who ignores modes.
    write_file(dir.file("not_a_folder"), "x");
    for (const char* ext : kExtensions) {
        const std::string target = dir.file(std::string("not_a_folder/out") + ext);
        const std::string message = write_error(target, small_cloud());
        EXPECT_TRUE(contains(message, target)) << message;
        EXPECT_TRUE(contains(message, "Not a directory")) << message;

        const std::string missing = dir.file(std::string("missing/out") + ext);
        const std::string missing_message = write_error(missing, small_cloud());
        EXPECT_TRUE(contains(missing_message, missing)) << missing_message;
        EXPECT_TRUE(contains(missing_message, "No such file or directory")) << missing_message;
    }
    EXPECT_EQ(dir.listing(), "not_a_folder\n");
}

TEST(BadInput, FailedRenameLeavesNoTemporaryBehind) {
    // The temporary is written in full, then renaming it onto a directory fails: the folder must
    // hold exactly what it held before.
    for (const char* ext : kExtensions) {
        TempDir dir(std::string("bad_rename_") + (ext + 1));
        const std::string target = dir.file(std::string("taken") + ext);
        std::filesystem::create_directory(target);
        const std::string message = write_error(target, small_cloud());
        EXPECT_TRUE(contains(message, target)) << message;
        EXPECT_EQ(dir.listing(), std::string("taken") + ext + "\n");
    }
}

TEST(BadInput, ValidWriteLeavesExactlyOneFile) {
    for (const char* ext : kExtensions) {
        TempDir dir(std::string("good_write_") + (ext + 1));
        const std::string target = dir.file(std::string("out") + ext);
        write_point_cloud(target, small_cloud());
        EXPECT_EQ(dir.listing(), std::string("out") + ext + "\n");
        const PointCloud back = read_point_cloud(target);
        ASSERT_EQ(back.size(), 3u) << ext;
        EXPECT_NEAR((back.world(1) - small_cloud().world(1)).norm(), 0.0, 1e-3) << ext;
    }
}

}  // namespace
}  // namespace lidar_refine
