// Malformed LAS input and failed writes: each is an IoError naming the file and the problem,
// and no output or temporary file is left behind.

#include <gtest/gtest.h>

#include <functional>
#include <random>

#include "lidar_refine/error.hpp"
#include "lidar_refine/io.hpp"
#include "support/las_fixtures.hpp"

namespace lidar_refine {
namespace {

using test::LasFileBuilder;
using test::TempDir;

void expect_io_error(const std::function<void()>& action, const std::string& fragment) {
    try {
        action();
        ADD_FAILURE() << "no IoError; expected one containing '" << fragment << "'";
    } catch (const IoError& e) {
        EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos)
            << "message: " << e.what() << "\nexpected fragment: " << fragment;
    }
}

// Writes `bytes` as in.las, expects read_las to fail with `fragment` (and to name the file),
// and checks the folder still holds only the input.
void expect_read_error(const std::vector<std::uint8_t>& bytes, const std::string& fragment) {
    TempDir dir;
    const std::string path = dir.file("in.las");
    test::write_bytes(path, bytes);
    expect_io_error([&] { read_las(path); }, fragment);
    expect_io_error([&] { read_las(path); }, "las: '" + path + "'");
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"in.las"});
}

std::vector<std::uint8_t> valid_file(int minor = 2, int format = 1, std::size_t points = 10) {
    LasFileBuilder builder(minor, format);
    builder.add_vlr("fixture", 1, std::vector<std::uint8_t>(20, 1));
    builder.add_random_records(points, 3);
    return builder.bytes();
}

TEST(LasErrors, MissingFile) {
    TempDir dir;
    expect_io_error([&] { read_las(dir.file("absent.las")); }, "cannot open");
    expect_io_error([&] { read_las(dir.file("absent.las")); }, "No such file");
    EXPECT_TRUE(dir.entries().empty());
}

TEST(LasErrors, EmptyFile) { expect_read_error({}, "file is empty"); }

TEST(LasErrors, WrongSignature) {
    auto bytes = valid_file();
    bytes[0] = 'P';
    expect_read_error(bytes, "not a LAS file (signature 'PASF'");
}

TEST(LasErrors, UnsupportedVersion) {
    auto bytes = valid_file();
    bytes[24] = 2;
    expect_read_error(bytes, "unsupported LAS version 2.2");
    bytes[24] = 1;
    bytes[25] = 5;
    expect_read_error(bytes, "unsupported LAS version 1.5");
}

TEST(LasErrors, TruncatedHeader) {
    auto bytes = valid_file();
    bytes.resize(100);
    expect_read_error(bytes, "truncated header (file has 100 bytes, a LAS 1.2 header needs 227)");
    auto tiny = valid_file();
    tiny.resize(10);
    expect_read_error(tiny, "truncated header");
}

TEST(LasErrors, HeaderSizeTooSmall) {
    auto bytes = valid_file(4, 6);
    test::put_u16(bytes, 94, 227);  // a 1.2 header size in a 1.4 file
    expect_read_error(bytes, "header size 227 is too small for LAS 1.4 (needs at least 375)");
}

TEST(LasErrors, PointDataOffsetInsideHeaderOrVlrs) {
    auto bytes = valid_file();
    test::put_u32(bytes, 96, 200);
    expect_read_error(bytes, "offset to point data 200 lies inside the header");
    test::put_u32(bytes, 96, 240);  // the VLR spans bytes 227..300
    expect_read_error(bytes, "offset to point data 240 lies inside VLR 1 of 1");
}

TEST(LasErrors, TruncatedVlr) {
    auto bytes = valid_file(2, 1, 0);  // header + one 74-byte VLR, no points
    bytes.resize(227 + 60);
    test::put_u32(bytes, 96, 227 + 74);
    expect_read_error(bytes, "truncated VLR 1 of 1");
}

TEST(LasErrors, PointCountLargerThanTheFile) {
    auto bytes = valid_file();  // 10 points of 28 bytes from byte 301
    test::put_u32(bytes, 107, 100);
    expect_read_error(bytes, "point count 100 exceeds file size (expected 2800 bytes");
    expect_read_error(bytes, "got 280)");
}

TEST(LasErrors, RecordLengthSmallerThanTheFormat) {
    auto bytes = valid_file();
    test::put_u16(bytes, 105, 20);
    expect_read_error(bytes, "point record length 20 is smaller than point format 1 needs (28");
}

TEST(LasErrors, UnknownPointFormat) {
    auto bytes = valid_file();
    bytes[104] = 11;
    expect_read_error(bytes, "unsupported point format 11");
}

TEST(LasErrors, CompressedPointFormatBit) {
    auto bytes = valid_file();
    bytes[104] = 0x80 | 1;
    expect_read_error(bytes, "compressed LAS (LAZ) is not supported; decompress it first");
    bytes[104] = 0x40 | 1;
    expect_read_error(bytes, "compressed LAS (LAZ) is not supported");
}

TEST(LasErrors, UnusableScale) {
    auto bytes = valid_file();
    test::put_f64(bytes, 139, 0.0);
    expect_read_error(bytes, "y scale factor 0 is unusable");
    test::put_f64(bytes, 139, std::numeric_limits<double>::infinity());
    expect_read_error(bytes, "y scale factor inf is unusable");
    test::put_f64(bytes, 139, 1e300);
    expect_read_error(bytes, "y scale factor 1e+300 and offset 4000000 overflow the coordinate");
}

TEST(LasErrors, TruncatedOrMisplacedEvlr) {
    LasFileBuilder builder(4, 6);
    builder.add_random_records(5, 1);
    builder.add_evlr("fixture", 2, std::vector<std::uint8_t>(100, 3));
    auto bytes = builder.bytes();
    auto cut = bytes;
    cut.resize(cut.size() - 10);
    expect_read_error(cut, "truncated EVLR 1 of 1");
    test::put_u64(bytes, 235, 400);  // inside the point data (375 + 5 * 30)
    expect_read_error(bytes, "first EVLR at byte 400 overlaps the point data");
}

TEST(LasErrors, ExtraBytesLargerThanTheRecord) {
    LasFileBuilder builder(4, 6, 32);
    builder.add_vlr("LASF_Spec", 4, test::extra_bytes_descriptor("big", 10, 0, "8 bytes"));
    builder.add_random_records(3, 1);
    expect_read_error(builder.bytes(),
                      "extra-bytes VLR describes 8 bytes per point, but the 32-byte records");
}

TEST(LasErrors, UnwritableOutputFolder) {
    TempDir dir;
    test::write_bytes(dir.file("in.las"), valid_file());
    const PointCloud cloud = read_las(dir.file("in.las"));
    expect_io_error([&] { write_las(dir.file("missing/out.las"), cloud, {}); }, "cannot create");
    // A regular file where a folder should be.
    expect_io_error([&] { write_las(dir.file("in.las/out.las"), cloud, {}); }, "out.las");
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"in.las"});
}

TEST(LasErrors, CoordinateOutsideTheIntegerRangeLeavesNoFile) {
    TempDir dir;
    test::write_bytes(dir.file("in.las"), valid_file());
    PointCloud cloud = read_las(dir.file("in.las"));
    cloud.positions[6].x() += 3.0e7;  // 3e9 steps of 0.01 m: beyond int32
    expect_io_error([&] { write_las(dir.file("out.las"), cloud, {}); }, "point 6: x = ");
    expect_io_error([&] { write_las(dir.file("out.las"), cloud, {}); },
                    "does not fit a 32-bit integer with scale 0.01 and offset 500000");
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"in.las"});
}

TEST(LasErrors, CorruptedHeadersGiveIoErrorOrAValidCloud) {
    // Any byte of the header, VLRs and EVLR headers overwritten at random (fixed seed): the
    // reader either reads the file or throws IoError; it never crashes or throws anything else.
    LasFileBuilder builder(4, 7, 40);
    builder.add_vlr("LASF_Spec", 4, test::extra_bytes_descriptor("h", 5, 0, "u32"));
    builder.add_vlr("LASF_Projection", 2112, std::vector<std::uint8_t>(30, 'W'));
    builder.add_random_records(20, 2);
    builder.add_evlr("fixture", 5, std::vector<std::uint8_t>(40, 9));
    const auto original = builder.bytes();
    const std::size_t evlr_header = original.size() - 100;
    TempDir dir;
    const std::string path = dir.file("fuzz.las");
    std::mt19937 rng(12345);
    int read_ok = 0;
    for (int trial = 0; trial < 3000; ++trial) {
        auto bytes = original;
        const int edits = std::uniform_int_distribution<int>(1, 4)(rng);
        for (int e = 0; e < edits; ++e) {
            std::size_t at = std::uniform_int_distribution<std::size_t>(0, 375 + 2 * 54 + 222)(rng);
            if (trial % 7 == 0) at = evlr_header + at % 60;
            bytes[at] = static_cast<std::uint8_t>(rng());
        }
        if (trial % 11 == 0)
            bytes.resize(std::uniform_int_distribution<std::size_t>(0, bytes.size())(rng));
        test::write_bytes(path, bytes);
        try {
            const PointCloud cloud = read_las(path);
            validate_point_cloud(cloud, "fuzz");
            ++read_ok;
        } catch (const IoError&) {
        } catch (const std::exception& e) {
            ADD_FAILURE() << "trial " << trial << ": unexpected exception " << e.what();
        }
    }
    EXPECT_GT(read_ok, 100);  // many edits hit bytes the reader carries without interpreting
}

}  // namespace
}  // namespace lidar_refine
