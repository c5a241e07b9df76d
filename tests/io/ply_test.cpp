// PLY reading and writing: ascii and binary round trips, carried vertex properties of every
// type, inserted points, skipped elements, the local frame of UTM-size coordinates, and the
// messages of malformed files.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "io/ply_header.hpp"
#include "lidar_refine/error.hpp"
#include "lidar_refine/io.hpp"
#include "support/cli_runner.hpp"
#include "support/io_fixtures.hpp"

namespace lidar_refine {
namespace {

using testing::LittleEndian;
using testing::TempDir;
using testing::write_file;

std::string binary_header(const std::string& body) {
    return "ply\nformat binary_little_endian 1.0\n" + body + "end_header\n";
}

std::string ascii_header(const std::string& body) {
    return "ply\nformat ascii 1.0\n" + body + "end_header\n";
}

std::string read_error(const std::string& path) {
    try {
        read_ply(path);
    } catch (const IoError& e) {
        return e.what();
    }
    return "";
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

const PlySourceFormat& ply_source(const PointCloud& cloud) {
    EXPECT_NE(cloud.records, nullptr);
    const auto* format = dynamic_cast<const PlySourceFormat*>(cloud.records->format.get());
    EXPECT_NE(format, nullptr);
    return *format;
}

// The carried value `name` of point i, converted to double.
double carried_value(const PointCloud& cloud, std::size_t i, const std::string& name) {
    const PlySourceFormat& format = ply_source(cloud);
    for (const auto index : format.carried) {
        const PlyProperty& property = format.properties[index];
        if (property.name == name) {
            const std::uint8_t* record = cloud.records->record(cloud.source_index[i]);
            return load_ply_value(property.type, record + property.offset);
        }
    }
    ADD_FAILURE() << "no carried property " << name;
    return 0.0;
}

// The raw little-endian bytes of the carried property `name` of point i.
std::string carried_bytes(const PointCloud& cloud, std::size_t i, const std::string& name) {
    const PlySourceFormat& format = ply_source(cloud);
    for (const auto index : format.carried) {
        const PlyProperty& property = format.properties[index];
        if (property.name == name) {
            const std::uint8_t* record = cloud.records->record(cloud.source_index[i]);
            return std::string(reinterpret_cast<const char*>(record + property.offset),
                               ply_type_size(property.type));
        }
    }
    ADD_FAILURE() << "no carried property " << name;
    return "";
}

// Points of several magnitudes whose decimal expansions need all 17 digits.
PointCloud awkward_cloud() {
    std::vector<Eigen::Vector3d> world;
    for (int i = 0; i < 12; ++i) {
        world.emplace_back(500000.0 + i / 3.0, 4000000.0 + std::sqrt(2.0 + i), 10.0 + i * 0.1);
    }
    PointCloud cloud = make_point_cloud(world);
    for (int i = 0; i < 12; ++i) {
        cloud.normals.push_back(Eigen::Vector3d(std::sin(i), std::cos(i), 2.0).normalized());
        cloud.labels.push_back(static_cast<PointLabel>(i % 5));
    }
    return cloud;
}

class PlyRoundTrip : public ::testing::TestWithParam<bool> {};

TEST_P(PlyRoundTrip, PositionsNormalsAndLabelsComeBackExactly) {
    const bool binary = GetParam();
    const PointCloud cloud = awkward_cloud();
    TempDir dir(binary ? "ply_rt_binary" : "ply_rt_ascii");
    const std::string path = dir.file("cloud.ply");
    WriteOptions options;
    options.ply_binary = binary;
    write_ply(path, cloud, options);
    const std::string bytes = testing::read_file_bytes(path);
    EXPECT_NE(bytes.find(binary ? "format binary_little_endian 1.0\n" : "format ascii 1.0\n"),
              std::string::npos);
    const PointCloud back = read_ply(path);
    ASSERT_EQ(back.size(), cloud.size());
    EXPECT_EQ(back.origin, cloud.origin);
    ASSERT_TRUE(back.has_normals());
    ASSERT_TRUE(back.has_labels());
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        for (int k = 0; k < 3; ++k) {
            // Binary doubles are copied; ascii uses 17 significant digits, which round-trip.
            EXPECT_TRUE(same_bits(back.world(i)[k], cloud.world(i)[k])) << i << " " << k;
            // Normals are written as float.
            EXPECT_EQ(back.normals[i][k],
                      static_cast<double>(static_cast<float>(cloud.normals[i][k])));
        }
        EXPECT_EQ(back.labels[i], cloud.labels[i]);
    }
    // A cloud without source records gets the documented properties and nothing else.
    EXPECT_TRUE(ply_source(back).carried.empty());
}

TEST_P(PlyRoundTrip, NormalsAndLabelsAreLeftOutOnRequest) {
    const bool binary = GetParam();
    TempDir dir(binary ? "ply_opt_binary" : "ply_opt_ascii");
    const std::string path = dir.file("cloud.ply");
    WriteOptions options;
    options.ply_binary = binary;
    options.write_normals = false;
    options.write_labels = false;
    write_ply(path, awkward_cloud(), options);
    const std::string bytes = testing::read_file_bytes(path);
    EXPECT_EQ(bytes.find("property float nx"), std::string::npos);
    EXPECT_EQ(bytes.find("label"), std::string::npos);
    const PointCloud back = read_ply(path);
    EXPECT_EQ(back.size(), 12u);
    EXPECT_FALSE(back.has_normals());
    EXPECT_FALSE(back.has_labels());
}

INSTANTIATE_TEST_SUITE_P(Encodings, PlyRoundTrip, ::testing::Values(true, false),
                         [](const ::testing::TestParamInfo<bool>& param) {
                             return param.param ? "Binary" : "Ascii";
                         });

// Three vertices with float coordinates placed among carried properties of every type.
std::string every_type_file() {
    const std::string header = binary_header(
        "comment made by scanner X\n"
        "obj_info sensor 7\n"
        "element vertex 3\n"
        "property uchar red\n"
        "property float x\nproperty float32 y\nproperty float z\n"
        "property char c\nproperty int16 s\nproperty ushort us\nproperty int i\n"
        "property uint32 ui\nproperty float f\nproperty float64 d\n");
    LittleEndian data;
    const float xs[3] = {1.5f, -2.25f, 1e-3f};
    const std::uint8_t reds[3] = {0, 128, 255};
    const std::int8_t cs[3] = {-128, 0, 127};
    const std::int16_t ss[3] = {-32768, 1, 32767};
    const std::uint16_t uss[3] = {0, 1000, 65535};
    const std::int32_t is[3] = {std::numeric_limits<std::int32_t>::min(), -1,
                                std::numeric_limits<std::int32_t>::max()};
    const std::uint32_t uis[3] = {0, 123456789, std::numeric_limits<std::uint32_t>::max()};
    const float fs[3] = {std::numeric_limits<float>::denorm_min(), -0.0f, 0.1f};
    const double ds[3] = {1.0 / 3.0, -0.0, 123456789.123456789};
    for (int v = 0; v < 3; ++v) {
        data.put(reds[v]).put(xs[v]).put(xs[v] * 2).put(xs[v] * 4);
        data.put(cs[v]).put(ss[v]).put(uss[v]).put(is[v]).put(uis[v]).put(fs[v]).put(ds[v]);
    }
    return header + data.bytes();
}

TEST(Ply, CarriesPropertiesOfEveryTypeBitExact) {
    TempDir dir("ply_every_type");
    const std::string source_path = dir.file("source.ply");
    write_file(source_path, every_type_file());
    const PointCloud cloud = read_ply(source_path);
    ASSERT_EQ(cloud.size(), 3u);
    EXPECT_EQ(cloud.world(1), Eigen::Vector3d(-2.25, -4.5, -9.0));
    EXPECT_EQ(cloud.world(2).x(), static_cast<double>(1e-3f));
    const PlySourceFormat& format = ply_source(cloud);
    ASSERT_EQ(format.carried.size(), 8u);
    const char* const names[8] = {"red", "c", "s", "us", "i", "ui", "f", "d"};
    const PlyType types[8] = {PlyType::kUint8,   PlyType::kInt8,   PlyType::kInt16,
                              PlyType::kUint16,  PlyType::kInt32,  PlyType::kUint32,
                              PlyType::kFloat32, PlyType::kFloat64};
    for (int k = 0; k < 8; ++k) {
        EXPECT_EQ(format.properties[format.carried[k]].name, names[k]);
        EXPECT_EQ(format.properties[format.carried[k]].type, types[k]);
    }
    EXPECT_EQ(cloud.records->record_size, 1 + 12 + 1 + 2 + 2 + 4 + 4 + 4 + 8u);
    EXPECT_EQ(carried_value(cloud, 2, "red"), 255.0);
    EXPECT_EQ(carried_value(cloud, 0, "i"), -2147483648.0);
    EXPECT_EQ(carried_value(cloud, 2, "ui"), 4294967295.0);
    EXPECT_EQ(carried_value(cloud, 0, "d"), 1.0 / 3.0);

    for (const bool binary : {true, false}) {
        const std::string path = dir.file(binary ? "binary.ply" : "ascii.ply");
        WriteOptions options;
        options.ply_binary = binary;
        write_ply(path, cloud, options);
        const std::string header = testing::read_file_bytes(path).substr(0, 600);
        EXPECT_NE(header.find("property uchar red\nproperty char c\nproperty short s\n"
                              "property ushort us\nproperty int i\nproperty uint ui\n"
                              "property float f\nproperty double d\nend_header\n"),
                  std::string::npos)
            << header;
        const PointCloud back = read_ply(path);
        ASSERT_EQ(back.size(), 3u);
        for (std::size_t v = 0; v < 3; ++v) {
            EXPECT_EQ(back.world(v), cloud.world(v));
            for (const char* name : names) {
                EXPECT_EQ(carried_bytes(back, v, name), carried_bytes(cloud, v, name))
                    << (binary ? "binary " : "ascii ") << name << " of vertex " << v;
            }
        }
    }
}

TEST(Ply, AsciiSourceValuesAreExactAndWrittenWithFullPrecision) {
    TempDir dir("ply_ascii_source");
    const std::string path = dir.file("source.ply");
    write_file(path, ascii_header("element vertex 2\nproperty double x\nproperty double y\n"
                                  "property double z\nproperty uchar intensity\n"
                                  "property double gps_time\nproperty float weight\n") +
                         "1 2 3 255 0.1 0.1\n"
                         "4 5 6 7 270000.123456789 3.5\n");
    const PointCloud cloud = read_ply(path);
    ASSERT_EQ(cloud.size(), 2u);
    EXPECT_EQ(carried_value(cloud, 0, "intensity"), 255.0);
    EXPECT_EQ(carried_value(cloud, 0, "gps_time"), 0.1);
    EXPECT_EQ(carried_value(cloud, 0, "weight"), static_cast<double>(0.1f));
    EXPECT_EQ(carried_value(cloud, 1, "gps_time"), 270000.123456789);
    const std::string out = dir.file("out.ply");
    WriteOptions ascii;
    ascii.ply_binary = false;
    write_ply(out, cloud, ascii);
    // 0.1 needs 17 significant digits as a double and 9 as a float.
    EXPECT_NE(testing::read_file_bytes(out).find("1 2 3 255 0.10000000000000001 0.100000001\n"),
              std::string::npos)
        << testing::read_file_bytes(out);
    const PointCloud back = read_ply(out);
    EXPECT_EQ(carried_value(back, 1, "gps_time"), 270000.123456789);
    EXPECT_EQ(carried_value(back, 0, "weight"), static_cast<double>(0.1f));
}

TEST(Ply, InsertedPointsCopyTheNearestSourcesProperties) {
    TempDir dir("ply_inserted");
    const std::string path = dir.file("source.ply");
    LittleEndian data;
    for (int v = 0; v < 3; ++v) {
        data.put(static_cast<float>(v))
            .put(0.0f)
            .put(0.0f)
            .put(static_cast<std::uint8_t>(10 * (v + 1)));
        data.put(1000.5 + v);
    }
    write_file(path, binary_header("element vertex 3\nproperty float x\nproperty float y\n"
                                   "property float z\nproperty uchar red\n"
                                   "property double gps_time\n") +
                         data.bytes());
    PointCloud cloud = read_ply(path);
    cloud.normals.assign(3, Eigen::Vector3d::UnitZ());
    cloud.labels.assign(3, PointLabel::kInterior);
    append_inserted_point(cloud, Eigen::Vector3d(0.9, 0.5, 0.0), Eigen::Vector3d::UnitZ(),
                          PointLabel::kInsertedBoundary, 2);
    append_inserted_point(cloud, Eigen::Vector3d(-0.9, 0.5, 0.0), Eigen::Vector3d::UnitZ(),
                          PointLabel::kInsertedFeature, 0);
    const std::string out = dir.file("refined.ply");
    write_ply(out, cloud, WriteOptions{});
    const PointCloud back = read_ply(out);
    ASSERT_EQ(back.size(), 5u);
    const double reds[5] = {10, 20, 30, 30, 10};
    const double times[5] = {1000.5, 1001.5, 1002.5, 1002.5, 1000.5};
    for (std::size_t i = 0; i < 5; ++i) {
        EXPECT_EQ(carried_value(back, i, "red"), reds[i]) << i;
        EXPECT_EQ(carried_value(back, i, "gps_time"), times[i]) << i;
    }
    // The origin is 1 (centre of x 0..2); inserted positions are local to it.
    EXPECT_EQ(back.world(3), Eigen::Vector3d(1.9, 0.5, 0.0));
    EXPECT_EQ(back.labels[3], PointLabel::kInsertedBoundary);
    EXPECT_EQ(back.labels[4], PointLabel::kInsertedFeature);
    // On reading, every point is an original one again with its own record.
    EXPECT_EQ(back.original_count, 5u);
    EXPECT_EQ(back.source_index[4], 4u);
}

TEST(Ply, SkipsOtherElementsAndKeepsTheVerticesIntact) {
    // Faces before the vertices with lists of lengths 3, 4 and 0 (ushort length type), edges
    // after them.
    LittleEndian binary;
    const int lengths[3] = {3, 4, 0};
    for (int f = 0; f < 3; ++f) {
        binary.put(static_cast<std::uint8_t>(f)).put(static_cast<std::uint16_t>(lengths[f]));
        for (int k = 0; k < lengths[f]; ++k) binary.put(static_cast<std::int32_t>(k));
    }
    for (int v = 0; v < 4; ++v) binary.put(v + 0.5).put(v * 2.0).put(-1.0 * v);
    binary.put(std::int32_t{0}).put(std::int32_t{1}).put(std::int32_t{2}).put(std::int32_t{3});
    const std::string elements =
        "element face 3\nproperty uchar flag\nproperty list ushort int vertex_indices\n"
        "element vertex 4\nproperty double x\nproperty double y\nproperty double z\n"
        "element edge 2\nproperty int vertex1\nproperty int vertex2\n";
    const std::string ascii = ascii_header(elements) +
                              "0 3 0 1 2\n1 4 0 1 2 3\n2 0\n"
                              "0.5 0 -0\n1.5 2 -1\n2.5 4 -2\n3.5 6 -3\n"
                              "0 1\n2 3\n";
    TempDir dir("ply_faces");
    for (const bool is_binary : {true, false}) {
        const std::string path = dir.file(is_binary ? "mesh_binary.ply" : "mesh_ascii.ply");
        write_file(path, is_binary ? binary_header(elements) + binary.bytes() : ascii);
        const testing::CapturedWarnings warnings;
        const PointCloud cloud = read_ply(path);
        ASSERT_EQ(cloud.size(), 4u);
        for (int v = 0; v < 4; ++v) {
            EXPECT_EQ(cloud.world(v), Eigen::Vector3d(v + 0.5, v * 2.0, -1.0 * v)) << v;
        }
        ASSERT_EQ(warnings.messages().size(), 2u);
        EXPECT_NE(warnings.messages()[0].find("element 'face' (3 entries) is dropped"),
                  std::string::npos);
        EXPECT_NE(warnings.messages()[1].find("element 'edge' (2 entries) is dropped"),
                  std::string::npos);
        EXPECT_EQ(ply_source(cloud).dropped_elements, (std::vector<std::string>{"face", "edge"}));
    }
}

TEST(Ply, UtmCoordinatesGetALocalFrameAndSurviveToTheLastBit) {
    const double world[3][3] = {{500000.123456789, 4000000.987654321, 101.25},
                                {500099.000000001, 4000050.5, 99.0000000001},
                                {500050.3, 4000020.1, 130.7}};
    LittleEndian data;
    for (const auto& p : world) data.put(p[0]).put(p[1]).put(p[2]);
    TempDir dir("ply_utm");
    const std::string path = dir.file("utm.ply");
    write_file(path, binary_header("element vertex 3\nproperty double x\nproperty double y\n"
                                   "property double z\n") +
                         data.bytes());
    const PointCloud cloud = read_ply(path);
    // Bounding-box centre (500049.56..., 4000025.74..., 114.85...) rounded to whole metres.
    EXPECT_EQ(cloud.origin, Eigen::Vector3d(500050.0, 4000026.0, 115.0));
    for (int v = 0; v < 3; ++v) {
        for (int k = 0; k < 3; ++k) {
            EXPECT_EQ(cloud.positions[v][k], world[v][k] - cloud.origin[k]);
            EXPECT_LT(std::abs(cloud.positions[v][k]), 60.0);  // safe for float32 kernels
        }
    }
    const std::string out = dir.file("out.ply");
    write_ply(out, cloud, WriteOptions{});
    // Decode the written body by hand: three doubles per vertex right after end_header.
    const std::string bytes = testing::read_file_bytes(out);
    const std::size_t body = bytes.find("end_header\n") + 11;
    ASSERT_EQ(bytes.size(), body + 3 * 24);
    for (int v = 0; v < 3; ++v) {
        for (int k = 0; k < 3; ++k) {
            const double written = testing::get_little_endian<double>(bytes, body + 24 * v + 8 * k);
            EXPECT_TRUE(same_bits(written, world[v][k])) << v << " " << k;
        }
    }
}

TEST(Ply, KeepsCommentsAndSaysOnceThatLidarRefineWroteIt) {
    TempDir dir("ply_comments");
    const std::string path = dir.file("source.ply");
    write_file(path, ascii_header("comment made by scanner X\nobj_info sensor 7\n"
                                  "element vertex 1\nproperty float x\nproperty float y\n"
                                  "property float z\n") +
                         "1 2 3\n");
    const std::string once = dir.file("once.ply");
    const std::string twice = dir.file("twice.ply");
    write_ply(once, read_ply(path), WriteOptions{});
    write_ply(twice, read_ply(once), WriteOptions{});
    const std::string expected_start =
        "ply\nformat binary_little_endian 1.0\ncomment made by scanner X\n"
        "comment generated by lidar-refine\nobj_info sensor 7\nelement vertex 1\n";
    EXPECT_EQ(testing::read_file_bytes(once).substr(0, expected_start.size()), expected_start);
    EXPECT_EQ(testing::read_file_bytes(twice).substr(0, expected_start.size()), expected_start);
    const PointCloud back = read_ply(twice);
    EXPECT_EQ(ply_source(back).comments,
              (std::vector<std::string>{"made by scanner X", "generated by lidar-refine"}));
    EXPECT_EQ(summarise_source(back).format, "PLY binary little endian, 3 vertex properties");
}

TEST(Ply, PartialNormalsAreDroppedWithAWarning) {
    TempDir dir("ply_partial_normals");
    const std::string path = dir.file("partial.ply");
    write_file(path, ascii_header("element vertex 1\nproperty float x\nproperty float y\n"
                                  "property float z\nproperty float nx\nproperty uchar red\n") +
                         "1 2 3 0.5 9\n");
    const testing::CapturedWarnings warnings;
    const PointCloud cloud = read_ply(path);
    EXPECT_FALSE(cloud.has_normals());
    ASSERT_EQ(warnings.messages().size(), 1u);
    EXPECT_NE(warnings.messages()[0].find("only some of nx, ny, nz"), std::string::npos);
    EXPECT_EQ(summarise_source(cloud).format, "PLY ascii, 5 vertex properties (carried: red)");
}

// A header of n properties parses in O(n) (a linear search per property made 160,000 take 41 s;
// ctest's timeout bounds this test), and a summary names 16 carried properties and counts the
// rest.
TEST(Ply, HeadersWithVeryManyPropertiesParseAndSummariseBriefly) {
    TempDir dir("ply_many_properties");
    constexpr int kExtra = 100000;
    std::string header = "element vertex 1\nproperty float x\nproperty float y\nproperty float z\n";
    std::string values = "1 2 3";
    for (int i = 0; i < kExtra; ++i) {
        header += "property uchar p" + std::to_string(i) + "\n";
        values += " 7";
    }
    write_file(dir.file("many.ply"), ascii_header(header) + values + "\n");
    const PointCloud cloud = read_ply(dir.file("many.ply"));
    ASSERT_EQ(cloud.size(), 1u);
    const std::string summary = summarise_source(cloud).format;
    EXPECT_NE(summary.find("100003 vertex properties (carried: p0 p1"), std::string::npos)
        << summary.substr(0, 200);
    EXPECT_NE(summary.find("p15 and 99984 more)"), std::string::npos) << summary.substr(0, 200);
    // The duplicate check still holds at that size.
    write_file(dir.file("twice.ply"),
               ascii_header(header + "property uchar p99999\n") + values + " 7\n");
    EXPECT_THROW(read_ply(dir.file("twice.ply")), IoError);
}

// Every prefix and many single-byte corruptions of valid files are read or rejected with an
// IoError; nothing else escapes (run under the sanitizers, this also checks every access).
TEST(Ply, CorruptedFilesAreReadOrRejectedCleanly) {
    LittleEndian faces;
    faces.put(std::uint8_t{3}).put(std::int32_t{0}).put(std::int32_t{1}).put(std::int32_t{2});
    const std::string binary =
        binary_header(
            "element face 1\nproperty list uchar int vertex_indices\n"
            "element vertex 2\nproperty float x\nproperty float y\nproperty float z\n"
            "property uchar label\nproperty double t\n") +
        faces.bytes() +
        LittleEndian().put(1.0f).put(2.0f).put(3.0f).put(std::uint8_t{1}).put(0.5).bytes() +
        LittleEndian().put(4.0f).put(5.0f).put(6.0f).put(std::uint8_t{0}).put(1.5).bytes();
    const std::string ascii = ascii_header(
                                  "element vertex 2\nproperty double x\nproperty double y\n"
                                  "property double z\nproperty short s\n") +
                              "1 2 3 -4\n5 6 7 8\n";
    TempDir dir("ply_corrupt");
    const std::string path = dir.file("corrupt.ply");
    std::size_t read_ok = 0;
    const auto try_read = [&](const std::string& content) {
        write_file(path, content);
        try {
            read_ply(path);
            ++read_ok;
        } catch (const IoError&) {
        }
    };
    for (const std::string* original : {&binary, &ascii}) {
        for (std::size_t n = 0; n <= original->size(); ++n) try_read(original->substr(0, n));
        std::mt19937 rng(7);
        for (int k = 0; k < 1000; ++k) {
            std::string mutated = *original;
            mutated[rng() % mutated.size()] = static_cast<char>(rng() % 256);
            try_read(mutated);
        }
    }
    // The complete files (and mutations of float bytes) must have been readable.
    EXPECT_GT(read_ok, 2u);
}

TEST(Ply, RejectsMalformedFilesNamingTheProblem) {
    const std::string xyz_float =
        "element vertex 2\nproperty float x\nproperty float y\n"
        "property float z\n";
    const std::string with_label = xyz_float + "property uchar label\n";
    LittleEndian nan_data;
    nan_data.put(1.0f).put(2.0f).put(3.0f).put(1.0f).put(std::nanf("")).put(3.0f);
    LittleEndian face_data;
    face_data.put(std::uint8_t{200}).put(std::int32_t{1});
    struct Case {
        std::string content;
        std::string fragment;
    };
    const Case cases[] = {
        {"", "is empty (0 bytes)"},
        {"plyx\nformat ascii 1.0\nend_header\n", "is not a PLY file"},
        {"PK\x03\x04 zip", "is not a PLY file"},
        {"ply\nformat binary_big_endian 1.0\n" + xyz_float + "end_header\n",
         "header line 2: binary_big_endian PLY is not supported"},
        {"ply\nformat foo 1.0\nend_header\n",
         "header line 2: unknown format line 'format foo 1.0'"},
        {"ply\nformat ascii 2.0\nend_header\n", "unknown format line"},
        {"ply\nformat ascii 1.0\n" + xyz_float + "1 2 3\n", "header has no end_header line"},
        {"ply\n" + xyz_float + "end_header\n", "header has no format line"},
        {ascii_header("element vertex 1\nproperty int128 x\n"),
         "header line 4: unknown property type 'int128'"},
        {ascii_header("element vertex 1\nproperty float x\nproperty float x\n"),
         "header line 5: property 'x' appears twice"},
        {ascii_header("property float x\n"), "header line 3: property before any element"},
        {ascii_header("element vertex many\n"), "element count 'many' is not a number"},
        {ascii_header("elephant 3\n"), "header line 3: unknown keyword 'elephant'"},
        {ascii_header("element face 1\nproperty list uchar int vertex_indices\n") + "0\n",
         "has no vertex element"},
        {ascii_header("element vertex 1\nproperty float x\nproperty float z\n") + "1 2\n",
         "vertex element has no 'y' property"},
        {ascii_header("element vertex 1\nproperty int x\nproperty float y\nproperty float z\n"),
         "vertex property 'x' has type int; x, y and z must be float or double"},
        {ascii_header(xyz_float + "property list uchar float extra\n"),
         "vertex property 'extra' is a list"},
        {binary_header(xyz_float) + std::string(20, '\0'),
         "is truncated: the header declares 2 vertices of 12 bytes (24 bytes) but only 20 bytes "
         "of vertex data are there"},
        {binary_header("element face 1\nproperty list uchar int vertex_indices\n" + xyz_float) +
             face_data.bytes(),
         "is truncated inside element 'face' (instance 0 of 1)"},
        {binary_header(xyz_float) + nan_data.bytes(),
         "vertex 1 has a non-finite coordinate (y = nan)"},
        {ascii_header(xyz_float) + "1 2 3\n4 5\n", "line 9 (vertex 1): expected 3 values, found 2"},
        {ascii_header(xyz_float) + "1 2 3\n4 5 6 7\n", "(vertex 1): expected 3 values, found 4"},
        {ascii_header(xyz_float) + "1 abc 3\n4 5 6\n",
         "line 8 (vertex 0): value 'abc' of property 'y' is not a valid float"},
        {ascii_header(xyz_float) + "1 2 3\n-inf 5 6\n",
         "vertex 1 has a non-finite coordinate (x = -inf)"},
        {ascii_header(xyz_float) + "1 2 3\n", "ends after 1 of 2 vertices"},
        {ascii_header(with_label) + "1 2 3 0\n1 2 3 256\n",
         "(vertex 1): value '256' of property 'label' is not a valid uchar"},
        {ascii_header(with_label) + "1 2 3 4\n1 2 3 5\n",
         "vertex 1 has label 5 (expected an integer 0-4)"},
    };
    TempDir dir("ply_bad");
    for (const auto& c : cases) {
        const std::string path = dir.file("bad.ply");
        write_file(path, c.content);
        const std::string message = read_error(path);
        EXPECT_EQ(message.rfind("ply: '" + path + "'", 0), 0u) << message;
        EXPECT_NE(message.find(c.fragment), std::string::npos)
            << "content:\n"
            << c.content << "\nmessage: " << message;
    }
}

}  // namespace
}  // namespace lidar_refine
