// LAS extra bytes, VLRs and EVLRs: the input's own fields and records are carried byte for
// byte; the tool's NormalX/Y/Z and label fields go after them, once, and clouds without a LAS
// source become LAS 1.4 point format 6.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "lidar_refine/io.hpp"
#include "lidar_refine/log.hpp"
#include "support/las_fixtures.hpp"

namespace lidar_refine {
namespace {

using test::extra_bytes_descriptor;
using test::get_f64;
using test::get_u16;
using test::get_u32;
using test::get_u64;
using test::LasFileBuilder;
using test::read_bytes;
using test::TempDir;

std::vector<std::uint8_t> concat(const std::vector<std::vector<std::uint8_t>>& parts) {
    std::vector<std::uint8_t> out;
    for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
    return out;
}

std::string descriptor_name(const std::vector<std::uint8_t>& payload, std::size_t k) {
    const char* p = reinterpret_cast<const char*>(payload.data() + 192 * k + 4);
    return std::string(p, strnlen(p, 32));
}

// A variable-length record of a file image, found by walking the VLRs.
std::vector<std::uint8_t> find_vlr(const std::vector<std::uint8_t>& file, const std::string& user,
                                   std::uint16_t id) {
    std::size_t pos = get_u16(file, 94);
    for (std::uint32_t k = 0; k < get_u32(file, 100); ++k) {
        const std::size_t length = get_u16(file, pos + 20);
        const char* name = reinterpret_cast<const char*>(file.data() + pos + 2);
        if (std::string(name, strnlen(name, 16)) == user && get_u16(file, pos + 18) == id) {
            return std::vector<std::uint8_t>(file.begin() + pos + 54,
                                             file.begin() + pos + 54 + length);
        }
        pos += 54 + length;
    }
    return {};
}

void add_tool_fields(PointCloud& cloud, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> gauss;
    cloud.normals.resize(cloud.size());
    cloud.labels.resize(cloud.size());
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        cloud.normals[i] = Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng)).normalized();
        cloud.labels[i] = static_cast<PointLabel>(i % 5);
    }
}

void expect_tool_fields(const PointCloud& read, const PointCloud& written) {
    ASSERT_EQ(read.normals.size(), written.size());
    ASSERT_EQ(read.labels.size(), written.size());
    for (std::size_t i = 0; i < written.size(); ++i) {
        for (int a = 0; a < 3; ++a) {
            ASSERT_EQ(read.normals[i][a], static_cast<float>(written.normals[i][a])) << i;
        }
        ASSERT_EQ(read.labels[i], written.labels[i]) << i;
    }
}

// Format 7 (36 bytes) + double "height" + scaled uint16 "count" + 3 opaque bytes (type 0) +
// a deprecated 3 x uint16 array: 36 + 8 + 2 + 3 + 6 = 55-byte records.
LasFileBuilder extra_bytes_file() {
    LasFileBuilder builder(4, 7, 55);
    builder.set_header_padding({9, 8, 7, 6, 5});
    builder.add_vlr("LASF_Spec", 4,
                    concat({extra_bytes_descriptor("height", 10, 0, "metres above ground"),
                            extra_bytes_descriptor("count", 3, 0x18, "scaled", 0.5, 10.0),
                            extra_bytes_descriptor("opaque", 0, 3, "kept untouched"),
                            extra_bytes_descriptor("triple", 23, 0, "deprecated array")}));
    const std::string wkt = "PROJCS[\"WGS 84 / UTM zone 32N\",AUTHORITY[\"EPSG\",\"32632\"]]";
    std::vector<std::uint8_t> wkt_bytes(wkt.begin(), wkt.end());
    wkt_bytes.push_back(0);
    builder.add_vlr("LASF_Projection", 2112, wkt_bytes, "OGC WKT");
    std::vector<std::uint8_t> evlr(1000);
    for (std::size_t i = 0; i < evlr.size(); ++i) evlr[i] = static_cast<std::uint8_t>(i * 7);
    builder.add_evlr("fixture", 900, evlr, "large record");
    builder.add_random_records(400, 77);
    return builder;
}

TEST(LasExtraBytes, FieldsWktVlrAndEvlrRoundTripByteForByte) {
    const LasFileBuilder builder = extra_bytes_file();
    TempDir dir;
    builder.write(dir.file("in.las"));
    const PointCloud cloud = read_las(dir.file("in.las"));
    EXPECT_EQ(summarise_source(cloud).crs_kind, "WKT");
    EXPECT_FALSE(cloud.has_normals());
    EXPECT_FALSE(cloud.has_labels());
    write_las(dir.file("out.las"), cloud, {});
    EXPECT_EQ(read_bytes(dir.file("out.las")), builder.bytes());
}

TEST(LasExtraBytes, ToolFieldsFollowTheInputsOwnAndAreNotDuplicated) {
    LasFileBuilder builder = extra_bytes_file();
    TempDir dir;
    builder.write(dir.file("in.las"));
    const auto input = builder.bytes();
    PointCloud cloud = read_las(dir.file("in.las"));
    add_tool_fields(cloud, 5);
    write_las(dir.file("out.las"), cloud, {});
    const auto out = read_bytes(dir.file("out.las"));

    // Header padding, WKT VLR and EVLR unchanged; descriptors extended: own 4 first, then ours.
    EXPECT_EQ(get_u16(out, 105), 55 + 3 * 4 + 1);
    EXPECT_TRUE(std::equal(input.begin() + 375, input.begin() + 380, out.begin() + 375));
    EXPECT_EQ(find_vlr(out, "LASF_Projection", 2112), find_vlr(input, "LASF_Projection", 2112));
    const auto own = find_vlr(input, "LASF_Spec", 4);
    const auto descriptors = find_vlr(out, "LASF_Spec", 4);
    ASSERT_EQ(descriptors.size(), 8u * 192);
    EXPECT_TRUE(std::equal(own.begin(), own.end(), descriptors.begin()));
    const char* names[4] = {"NormalX", "NormalY", "NormalZ", "label"};
    for (int k = 0; k < 4; ++k) {
        EXPECT_EQ(descriptor_name(descriptors, 4 + k), names[k]);
        EXPECT_EQ(descriptors[192 * (4 + k) + 2], k < 3 ? 9 : 1);  // float32, uint8
    }
    const std::size_t points = get_u32(out, 96);
    const std::uint64_t first_evlr = get_u64(out, 235);
    EXPECT_EQ(first_evlr, points + 400 * 68);
    EXPECT_TRUE(std::equal(input.end() - 1060, input.end(), out.begin() + first_evlr));
    for (std::size_t i = 0; i < 400; ++i) {
        const auto& rec = builder.record(i);
        ASSERT_TRUE(std::equal(rec.begin(), rec.end(), out.begin() + points + 68 * i)) << i;
    }
    const PointCloud second = read_las(dir.file("out.las"));
    expect_tool_fields(second, cloud);

    // Re-refining our own output overwrites the fields in place.
    PointCloud again = second;
    add_tool_fields(again, 6);
    write_las(dir.file("again.las"), again, {});
    const auto twice = read_bytes(dir.file("again.las"));
    EXPECT_EQ(get_u16(twice, 105), 68);
    EXPECT_EQ(find_vlr(twice, "LASF_Spec", 4), descriptors);
    EXPECT_EQ(twice.size(), out.size());
    expect_tool_fields(read_las(dir.file("again.las")), again);
}

TEST(LasExtraBytes, UndescribedBytesAreDescribedBeforeTheToolsFields) {
    LasFileBuilder builder(4, 6, 33);  // 3 bytes past format 6, no extra-bytes VLR
    builder.add_random_records(30, 3);
    TempDir dir;
    builder.write(dir.file("in.las"));
    PointCloud cloud = read_las(dir.file("in.las"));
    add_tool_fields(cloud, 8);
    write_las(dir.file("out.las"), cloud, {});
    const auto out = read_bytes(dir.file("out.las"));
    const auto descriptors = find_vlr(out, "LASF_Spec", 4);
    ASSERT_EQ(descriptors.size(), 5u * 192);
    EXPECT_EQ(descriptors[2], 0);  // undocumented bytes
    EXPECT_EQ(descriptors[3], 3);  // ... three of them
    EXPECT_EQ(descriptor_name(descriptors, 1), "NormalX");
    const PointCloud back = read_las(dir.file("out.las"));
    expect_tool_fields(back, cloud);
    for (std::size_t i = 0; i < 30; ++i) {
        ASSERT_EQ(std::memcmp(back.records->record(i), builder.record(i).data(), 33), 0) << i;
    }
}

TEST(LasExtraBytes, ForeignLabelFieldIsNotTakenForLabels) {
    LasFileBuilder builder(4, 6, 31);
    builder.add_vlr("LASF_Spec", 4, extra_bytes_descriptor("label", 1, 0, "someone else's"));
    builder.add_random_records(5, 4);
    for (std::size_t i = 0; i < 5; ++i) builder.record(i)[30] = static_cast<std::uint8_t>(i);
    builder.record(3)[30] = 9;  // not a lidar-refine label
    TempDir dir;
    builder.write(dir.file("in.las"));
    std::vector<std::string> warnings;
    set_log_sink([&](LogLevel, const std::string& m) { warnings.push_back(m); });
    const PointCloud cloud = read_las(dir.file("in.las"));
    set_log_sink(nullptr);
    EXPECT_FALSE(cloud.has_labels());
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("field 'label' of point 3 is 9"), std::string::npos);
}

TEST(LasExtraBytes, LasBefore14GetsNoNewFields) {
    LasFileBuilder builder(2, 3);
    builder.add_random_records(25, 4);
    TempDir dir;
    builder.write(dir.file("in.las"));
    PointCloud cloud = read_las(dir.file("in.las"));
    add_tool_fields(cloud, 9);
    write_las(dir.file("out.las"), cloud, {});
    EXPECT_EQ(read_bytes(dir.file("out.las")), builder.bytes());
}

TEST(LasExtraBytes, UpgradeTo14KeepsEveryRecordAndAddsTheToolsFields) {
    LasFileBuilder builder(2, 3);  // LAS 1.2, point format 3 (34-byte records)
    builder.add_vlr("LASF_Projection", 34735, std::vector<std::uint8_t>(40, 3), "GeoTIFF keys");
    builder.add_random_records(30, 8);
    TempDir dir;
    builder.write(dir.file("in.las"));
    PointCloud cloud = read_las(dir.file("in.las"));
    add_tool_fields(cloud, 5);
    WriteOptions options;
    options.las_upgrade_to_1_4 = true;
    write_las(dir.file("out.las"), cloud, options);
    const auto in = builder.bytes();
    const auto out = read_bytes(dir.file("out.las"));
    EXPECT_EQ(out[24], 1);
    EXPECT_EQ(out[25], 4);
    EXPECT_EQ(get_u16(out, 94), 375u);
    EXPECT_EQ(out[104], 3);                        // same point format
    EXPECT_EQ(get_u16(out, 105), 34u + 12u + 1u);  // + NormalX/Y/Z floats + label byte
    EXPECT_EQ(get_u64(out, 247), 30u);             // 64-bit point count
    EXPECT_EQ(get_u32(out, 107), 30u);             // legacy count kept for format 3
    EXPECT_EQ(find_vlr(out, "LASF_Projection", 34735), std::vector<std::uint8_t>(40, 3));
    // Every source record is carried byte for byte ahead of the added fields.
    const std::size_t in_points = get_u32(in, 96), out_points = get_u32(out, 96);
    for (std::size_t i = 0; i < 30; ++i) {
        EXPECT_TRUE(std::equal(in.begin() + in_points + 34 * i,
                               in.begin() + in_points + 34 * (i + 1),
                               out.begin() + out_points + 47 * i))
            << "record " << i;
    }
    const PointCloud back = read_las(dir.file("out.las"));
    expect_tool_fields(back, cloud);
    for (std::size_t i = 0; i < cloud.size(); ++i) ASSERT_EQ(back.world(i), cloud.world(i)) << i;
}

TEST(LasExtraBytes, OptionsCanLeaveTheToolsFieldsOut) {
    LasFileBuilder builder(4, 6);
    builder.add_random_records(10, 4);
    TempDir dir;
    builder.write(dir.file("in.las"));
    PointCloud cloud = read_las(dir.file("in.las"));
    add_tool_fields(cloud, 9);
    WriteOptions options;
    options.write_normals = false;
    write_las(dir.file("labels.las"), cloud, options);
    const PointCloud back = read_las(dir.file("labels.las"));
    EXPECT_FALSE(back.has_normals());
    EXPECT_EQ(back.labels, cloud.labels);
    EXPECT_EQ(back.records->record_size, 31u);
}

TEST(LasFreshWrite, CloudWithoutLasSourceBecomesFormat6) {
    std::vector<Eigen::Vector3d> world;
    for (int i = 0; i < 40; ++i) {
        world.emplace_back(431000.0 + 0.25 * i, 5400000.0 - 0.5 * i, 200.0 + 0.001 * i);
    }
    PointCloud cloud = make_point_cloud(world);
    cloud.classification.assign(40, 6);
    cloud.classification[0] = 2;
    add_tool_fields(cloud, 10);
    append_inserted_point(cloud, cloud.positions[5] + Eigen::Vector3d(0.1, 0.1, 0.0),
                          Eigen::Vector3d::UnitZ(), PointLabel::kInsertedFeature, 5);
    TempDir dir;
    write_las(dir.file("fresh.las"), cloud, {});
    const auto bytes = read_bytes(dir.file("fresh.las"));
    EXPECT_EQ(bytes[25], 4);   // LAS 1.4
    EXPECT_EQ(bytes[104], 6);  // point format 6
    EXPECT_EQ(get_u16(bytes, 105), 30 + 13);
    EXPECT_EQ(std::string(reinterpret_cast<const char*>(&bytes[58])), "lidar-refine");
    for (int a = 0; a < 3; ++a) {
        EXPECT_EQ(get_f64(bytes, 131 + 8 * a), 0.001);
        EXPECT_EQ(get_f64(bytes, 155 + 8 * a), cloud.origin[a]);
    }
    EXPECT_EQ(get_u64(bytes, 247), 41u);
    EXPECT_EQ(get_u64(bytes, 255), 41u);  // every point is return 1

    const PointCloud back = read_las(dir.file("fresh.las"));
    ASSERT_EQ(back.size(), 41u);
    expect_tool_fields(back, cloud);
    for (std::size_t i = 0; i < 41; ++i) {
        const std::uint8_t* rec = back.records->record(i);
        EXPECT_EQ(rec[14], 0x11) << i;                   // return 1 of 1
        EXPECT_EQ(rec[15], i == 40 ? 0x01 : 0x00) << i;  // synthetic flag on the inserted one
        EXPECT_EQ(back.classification[i], i == 0 ? 2 : 6) << i;
        double gps;
        std::memcpy(&gps, rec + 22, 8);
        EXPECT_EQ(gps, 0.0);
        for (int a = 0; a < 3; ++a) EXPECT_NEAR(back.world(i)[a], cloud.world(i)[a], 0.0005);
    }
    EXPECT_EQ(summarise_source(back).crs_kind, "");
}

// Records from another format's reader (PLY, say) are not LAS records: write fresh.
struct OtherFormat : SourceFormat {
    std::string description() const override { return "other"; }
};

TEST(LasFreshWrite, RecordsOfAnotherFormatAreNotCopied) {
    PointCloud cloud = make_point_cloud({{1.0, 2.0, 3.0}, {4.0, 5.0, 6.0}});
    auto records = std::make_shared<SourceRecords>();
    records->format = std::make_shared<OtherFormat>();
    records->record_size = 4;
    records->bytes.assign(8, 0xFF);
    cloud.records = records;
    cloud.source_index = {0, 1};
    TempDir dir;
    write_las(dir.file("out.las"), cloud, {});
    const PointCloud back = read_las(dir.file("out.las"));
    ASSERT_EQ(back.size(), 2u);
    EXPECT_EQ(back.records->record_size, 30u);
    EXPECT_EQ(back.classification, (std::vector<std::uint8_t>{1, 1}));  // unclassified
    EXPECT_NEAR(back.world(1).z(), 6.0, 1e-9);
}

}  // namespace
}  // namespace lidar_refine
