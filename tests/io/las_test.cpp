// LAS reader and writer: every version/format pair round-trips byte for byte; extra bytes,
// VLRs and EVLRs are carried; moved and inserted points change exactly what they should; the
// header totals are recomputed (hand-derived cases).

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "io/las_format.hpp"
#include "lidar_refine/io.hpp"
#include "support/las_fixtures.hpp"

namespace lidar_refine {
namespace {

using test::get_f64;
using test::get_u16;
using test::get_u32;
using test::get_u64;
using test::LasFileBuilder;
using test::read_bytes;
using test::TempDir;

struct FormatCase {
    int minor;
    int format;
};

std::string case_name(const ::testing::TestParamInfo<FormatCase>& info) {
    return "v1_" + std::to_string(info.param.minor) + "_format" + std::to_string(info.param.format);
}

std::vector<FormatCase> all_cases() {
    std::vector<FormatCase> cases;
    for (int minor = 0; minor <= 4; ++minor) {
        for (int format = 0; format <= 5; ++format) cases.push_back({minor, format});
    }
    for (int format = 6; format <= 10; ++format) cases.push_back({4, format});
    return cases;
}

class LasRoundTrip : public ::testing::TestWithParam<FormatCase> {};

TEST_P(LasRoundTrip, RewriteReproducesTheFileByteForByte) {
    const auto [minor, format] = GetParam();
    SCOPED_TRACE("seed " + std::to_string(100 * minor + format));
    // Odd formats carry 3 undocumented extra bytes; LAS 1.0 has its point data start signature.
    const std::size_t length = test::las_format_size(format) + (format % 2 ? 3 : 0);
    LasFileBuilder builder(minor, format, length);
    builder.add_vlr("fixture", 17, std::vector<std::uint8_t>(10, 0x5A), "opaque bytes");
    if (minor == 0) builder.set_gap({0xDD, 0xCC});
    builder.add_random_records(300, static_cast<std::uint32_t>(100 * minor + format));
    TempDir dir;
    builder.write(dir.file("in.las"));

    const PointCloud cloud = read_las(dir.file("in.las"));
    ASSERT_EQ(cloud.size(), 300u);
    EXPECT_EQ(cloud.original_count, 300u);
    ASSERT_TRUE(cloud.records);
    ASSERT_EQ(cloud.records->record_size, length);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const auto& rec = builder.record(i);
        ASSERT_EQ(std::memcmp(cloud.records->record(i), rec.data(), length), 0) << "record " << i;
        ASSERT_EQ(cloud.source_index[i], i);
        for (int a = 0; a < 3; ++a) {
            const double world =
                test::get_i32(rec, 4 * a) * builder.scale()[a] + builder.offset()[a];
            ASSERT_NEAR(cloud.world(i)[a], world, 1e-6) << "point " << i << " axis " << a;
        }
        const int expected_class = format >= 6 ? rec[16] : (rec[15] & 0x1F);
        ASSERT_EQ(cloud.classification[i], expected_class) << "point " << i;
    }
    EXPECT_EQ(summarise_source(cloud).format, "LAS 1." + std::to_string(minor) + ", point format " +
                                                  std::to_string(format) + ", " +
                                                  std::to_string(length) + "-byte records");

    write_las(dir.file("out.las"), cloud, {});
    EXPECT_EQ(read_bytes(dir.file("out.las")), builder.bytes());
    write_las(dir.file("again.las"), read_las(dir.file("out.las")), {});
    EXPECT_EQ(read_bytes(dir.file("again.las")), builder.bytes());
}

INSTANTIATE_TEST_SUITE_P(AllVersionsAndFormats, LasRoundTrip, ::testing::ValuesIn(all_cases()),
                         case_name);

TEST(LasRoundTrip, FileWithoutPointsRoundTrips) {
    LasFileBuilder builder(4, 8);
    builder.add_evlr("fixture", 1, {4, 5, 6});
    TempDir dir;
    builder.write(dir.file("in.las"));
    const PointCloud cloud = read_las(dir.file("in.las"));
    EXPECT_TRUE(cloud.empty());
    write_las(dir.file("out.las"), cloud, {});
    EXPECT_EQ(read_bytes(dir.file("out.las")), builder.bytes());
}

TEST(LasWrite, MovedPointsChangeOnlyTheirXyzBytes) {
    LasFileBuilder builder(2, 1);
    builder.add_random_records(50, 11);
    TempDir dir;
    builder.write(dir.file("in.las"));
    PointCloud cloud = read_las(dir.file("in.las"));
    // Scale (0.01, 0.01, 0.001): these moves are whole multiples of it.
    const Eigen::Vector3d move(1.5, -2.25, 0.125);
    cloud.positions[3] += move;
    cloud.positions[7] -= move;
    write_las(dir.file("out.las"), cloud, {});
    const PointCloud out = read_las(dir.file("out.las"));
    ASSERT_EQ(out.size(), 50u);
    const std::int32_t delta[3] = {150, -225, 125};
    for (std::size_t i = 0; i < 50; ++i) {
        const auto& in = builder.record(i);
        const std::uint8_t* rec = out.records->record(i);
        EXPECT_EQ(std::memcmp(rec + 12, in.data() + 12, 28 - 12), 0) << "point " << i;
        const int sign = i == 3 ? 1 : (i == 7 ? -1 : 0);
        for (int a = 0; a < 3; ++a) {
            std::int32_t written;
            std::memcpy(&written, rec + 4 * a, 4);
            EXPECT_EQ(written, test::get_i32(in, 4 * a) + sign * delta[a]) << "point " << i;
        }
    }
}

// Inserted points copy every attribute of their source record and carry the synthetic flag:
// bit 5 of the classification byte (formats 0-5) or bit 0 of the flags byte (6-10).
void check_inserted_points(int minor, int format) {
    SCOPED_TRACE("format " + std::to_string(format));
    LasFileBuilder builder(minor, format);
    builder.add_random_records(20, 21);
    for (std::size_t i = 0; i < 20; ++i) builder.record(i)[15] &= format >= 6 ? 0xFE : 0xDF;
    TempDir dir;
    builder.write(dir.file("in.las"));
    PointCloud cloud = read_las(dir.file("in.las"));
    const Eigen::Vector3d shift(0.31, -0.42, 0.053);
    append_inserted_point(cloud, cloud.positions[4] + shift, Eigen::Vector3d::UnitZ(),
                          PointLabel::kInsertedBoundary, 4);
    append_inserted_point(cloud, cloud.positions[9] - shift, Eigen::Vector3d::UnitZ(),
                          PointLabel::kInsertedInterior, 9);
    write_las(dir.file("out.las"), cloud, {});
    const PointCloud out = read_las(dir.file("out.las"));
    ASSERT_EQ(out.size(), 22u);
    const std::size_t length = builder.record_length();
    const std::uint8_t flag = format >= 6 ? 0x01 : 0x20;
    const std::size_t sources[2] = {4, 9};
    for (std::size_t k = 0; k < 2; ++k) {
        std::vector<std::uint8_t> expected = builder.record(sources[k]);
        expected[15] |= flag;
        const std::uint8_t* rec = out.records->record(20 + k);
        EXPECT_EQ(std::memcmp(rec + 12, expected.data() + 12, length - 12), 0);
        EXPECT_EQ(out.classification[20 + k], out.classification[sources[k]]);
        const Eigen::Vector3d expected_world = cloud.world(20 + k);
        for (int a = 0; a < 3; ++a) EXPECT_NEAR(out.world(20 + k)[a], expected_world[a], 0.006);
    }
    for (std::size_t i = 0; i < 20; ++i) EXPECT_EQ(out.records->record(i)[15] & flag, 0);
    const auto bytes = read_bytes(dir.file("out.las"));
    EXPECT_EQ(minor >= 4 ? get_u64(bytes, 247) : get_u32(bytes, 107), 22u);
}

TEST(LasWrite, InsertedPointsAreSyntheticCopiesOfTheirSource) {
    check_inserted_points(2, 1);
    check_inserted_points(3, 5);
    check_inserted_points(4, 6);
    check_inserted_points(4, 10);
}

std::vector<std::uint8_t> core_record(int format, std::int32_t x, std::int32_t y, std::int32_t z,
                                      std::uint8_t return_byte) {
    std::vector<std::uint8_t> rec(test::las_format_size(format), 0);
    test::put_u32(rec, 0, static_cast<std::uint32_t>(x));
    test::put_u32(rec, 4, static_cast<std::uint32_t>(y));
    test::put_u32(rec, 8, static_cast<std::uint32_t>(z));
    rec[14] = return_byte;
    return rec;
}

TEST(LasWrite, HeaderTotalsAreRecomputedFromTheWrittenRecords) {
    // Format 1, scale (0.01, 0.01, 0.001), offset (1000, 2000, 50). Return byte: number | n << 3.
    LasFileBuilder builder(2, 1);
    builder.set_offset({1000.0, 2000.0, 50.0});
    builder.add_record(core_record(1, 100, 200, 300, 1 | 2 << 3));  // return 1 of 2
    builder.add_record(core_record(1, -50, 400, 10, 2 | 2 << 3));   // return 2 of 2
    builder.add_record(core_record(1, 70, -30, 5, 1 | 1 << 3));     // return 1 of 1
    builder.add_record(core_record(1, 0, 0, 0, 3 | 3 << 3));        // return 3 of 3
    builder.add_record(core_record(1, 10, 10, 10, 0));              // return 0: counted nowhere
    auto file = builder.bytes();
    // Stale by-return counts and bounds: the writer must not carry them.
    for (std::size_t at = 111; at < 131; ++at) file[at] = 0x77;
    for (std::size_t at = 179; at < 227; ++at) file[at] = 0x77;
    TempDir dir;
    test::write_bytes(dir.file("in.las"), file);
    PointCloud cloud = read_las(dir.file("in.las"));
    cloud.positions[2].x() += 20.0;  // X 70 -> 2070
    // Inserted copy of point 1 (return 2) at world (1001, 2001, 50.1): X = Y = Z = 100.
    append_inserted_point(cloud, Eigen::Vector3d(1001, 2001, 50.1) - cloud.origin,
                          Eigen::Vector3d::UnitZ(), PointLabel::kInsertedInterior, 1);
    write_las(dir.file("out.las"), cloud, {});
    const auto out = read_bytes(dir.file("out.las"));
    EXPECT_EQ(get_u32(out, 96), 227u);  // offset to point data: header only
    EXPECT_EQ(get_u32(out, 107), 6u);
    const std::uint32_t by_return[5] = {2, 2, 1, 0, 0};  // returns 1,2,1,3,-,2
    for (int r = 0; r < 5; ++r) EXPECT_EQ(get_u32(out, 111 + 4 * r), by_return[r]) << r;
    // X in [-50, 2070], Y in [-30, 400], Z in [0, 300].
    const double bounds[6] = {1020.7, 999.5, 2004.0, 1999.7, 50.3, 50.0};
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(get_f64(out, 179 + 8 * k), bounds[k], 1e-9) << k;
    EXPECT_EQ(out.size(), 227u + 6 * 28);
}

TEST(LasWrite, Las14HeaderCountsFifteenReturnsAndZeroesLegacyFields) {
    LasFileBuilder builder(4, 6);
    builder.add_record(core_record(6, 1, 2, 3, 9 | 12 << 4));   // return 9 of 12
    builder.add_record(core_record(6, 4, 5, 6, 15 | 15 << 4));  // return 15 of 15
    builder.add_record(core_record(6, 7, 8, 9, 1 | 1 << 4));    // return 1 of 1
    builder.add_evlr("fixture", 3, {1, 2, 3});
    TempDir dir;
    builder.write(dir.file("in.las"));
    write_las(dir.file("out.las"), read_las(dir.file("in.las")), {});
    const auto out = read_bytes(dir.file("out.las"));
    EXPECT_EQ(get_u32(out, 107), 0u);  // legacy count: format 6
    for (int r = 0; r < 5; ++r) EXPECT_EQ(get_u32(out, 111 + 4 * r), 0u);
    EXPECT_EQ(get_u64(out, 247), 3u);
    for (int r = 0; r < 15; ++r) {
        EXPECT_EQ(get_u64(out, 255 + 8 * r), (r == 0 || r == 8 || r == 14) ? 1u : 0u) << r;
    }
    EXPECT_EQ(get_u64(out, 235), 375u + 3 * 30);  // first EVLR right after the points
    EXPECT_EQ(get_u32(out, 243), 1u);
    EXPECT_EQ(out.size(), 375u + 3 * 30 + 60 + 3);

    LasFileBuilder legacy(4, 1);  // formats 0-5 in LAS 1.4 keep the legacy count
    legacy.add_random_records(7, 5);
    legacy.write(dir.file("legacy.las"));
    write_las(dir.file("legacy_out.las"), read_las(dir.file("legacy.las")), {});
    EXPECT_EQ(get_u32(read_bytes(dir.file("legacy_out.las")), 107), 7u);
}

TEST(LasWrite, CrsKindComesFromTheProjectionRecords) {
    TempDir dir;
    LasFileBuilder geo(2, 1);
    geo.add_vlr("LASF_Projection", 34735, std::vector<std::uint8_t>(16, 1));
    geo.add_random_records(3, 1);
    geo.write(dir.file("geo.las"));
    EXPECT_EQ(summarise_source(read_las(dir.file("geo.las"))).crs_kind, "GeoTIFF");
    LasFileBuilder none(2, 1);
    none.add_random_records(3, 1);
    none.write(dir.file("none.las"));
    EXPECT_EQ(summarise_source(read_las(dir.file("none.las"))).crs_kind, "");
}

}  // namespace
}  // namespace lidar_refine
