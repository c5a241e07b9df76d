// LAS records a block at a time (host/io/las_stream): a file read in blocks and written back
// through LasRecordWriter is the same file byte for byte, in every version and format without
// waveform data in the file; the reader's blocks are the file's records; the writer recomputes
// counts and bounds, and refuses what it cannot carry.

#include "io/las_stream.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include "lidar_refine/error.hpp"
#include "lidar_refine/io.hpp"
#include "support/las_fixtures.hpp"

namespace lidar_refine {
namespace {

using test::LasFileBuilder;
using test::read_bytes;
using test::TempDir;

// Copies `in` to `out` through blocks of `block` records.
void copy_in_blocks(const std::string& in, const std::string& out, std::size_t block) {
    las::LasRecordReader reader(in);
    las::LasRecordWriter writer(out, reader.shared_format());
    std::vector<std::uint8_t> records;
    while (const std::size_t count = reader.read(block, records)) {
        writer.write(records.data(), count);
    }
    writer.commit();
}

struct StreamCase {
    int minor;
    int format;
};

class LasStreamRoundTrip : public ::testing::TestWithParam<StreamCase> {};

TEST_P(LasStreamRoundTrip, BlocksWrittenBackReproduceTheFile) {
    const auto [minor, format] = GetParam();
    LasFileBuilder builder(minor, format, test::las_format_size(format) + 2);
    builder.add_vlr("fixture", 7, std::vector<std::uint8_t>(9, 0x3C), "opaque bytes");
    if (minor == 4) builder.add_evlr("fixture", 8, {1, 2, 3, 4});
    builder.add_random_records(257, static_cast<std::uint32_t>(10 * minor + format));
    TempDir dir;
    builder.write(dir.file("in.las"));

    las::LasRecordReader reader(dir.file("in.las"));
    EXPECT_EQ(reader.point_count(), 257u);
    std::vector<std::uint8_t> block;
    std::size_t seen = 0;
    while (const std::size_t count = reader.read(100, block)) {
        ASSERT_LE(count, 100u);
        for (std::size_t i = 0; i < count; ++i, ++seen) {
            ASSERT_EQ(std::memcmp(block.data() + i * reader.record_length(),
                                  builder.record(seen).data(), reader.record_length()),
                      0)
                << "record " << seen;
        }
    }
    EXPECT_EQ(seen, 257u);

    copy_in_blocks(dir.file("in.las"), dir.file("out.las"), 13);
    EXPECT_EQ(read_bytes(dir.file("out.las")), builder.bytes());
}

std::vector<StreamCase> stream_cases() {
    std::vector<StreamCase> cases;
    for (int minor = 0; minor <= 4; ++minor) {
        for (int format : {0, 1, 2, 3}) cases.push_back({minor, format});
    }
    for (int format : {6, 7, 8}) cases.push_back({4, format});
    return cases;
}

INSTANTIATE_TEST_SUITE_P(VersionsAndFormats, LasStreamRoundTrip,
                         ::testing::ValuesIn(stream_cases()),
                         [](const ::testing::TestParamInfo<StreamCase>& param) {
                             return "v1_" + std::to_string(param.param.minor) + "_format" +
                                    std::to_string(param.param.format);
                         });

TEST(LasRecordWriter, RecomputesCountsAndBoundsOfTheRecordsWritten) {
    LasFileBuilder builder(4, 6);
    builder.add_random_records(40, 5);
    TempDir dir;
    builder.write(dir.file("in.las"));
    // Every other record only: the header must describe those, as the builder does.
    LasFileBuilder half(4, 6);
    las::LasRecordReader reader(dir.file("in.las"));
    las::LasRecordWriter writer(dir.file("half.las"), reader.shared_format());
    std::vector<std::uint8_t> records;
    reader.read(40, records);
    for (std::size_t i = 0; i < 40; i += 2) {
        writer.write(records.data() + i * reader.record_length(), 1);
        half.add_record(builder.record(i));
    }
    EXPECT_EQ(writer.count(), 20u);
    writer.commit();
    EXPECT_EQ(read_bytes(dir.file("half.las")), half.bytes());
}

TEST(LasRecordWriter, AnUncommittedWriteLeavesNothing) {
    LasFileBuilder builder(2, 0);
    builder.add_random_records(5, 1);
    TempDir dir;
    builder.write(dir.file("in.las"));
    {
        las::LasRecordReader reader(dir.file("in.las"));
        las::LasRecordWriter writer(dir.file("out.las"), reader.shared_format());
        std::vector<std::uint8_t> records;
        writer.write(records.data(), reader.read(5, records));
    }
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"in.las"});
}

TEST(LasRecordWriter, RefusesWaveformDataInsideTheFile) {
    LasFileBuilder builder(3, 4);
    builder.add_random_records(3, 2);
    TempDir dir;
    auto bytes = builder.bytes();
    test::put_u16(bytes, 6, 0x02);  // global encoding: waveform packets inside the file
    test::write_bytes(dir.file("in.las"), bytes);
    las::LasRecordReader reader(dir.file("in.las"));
    try {
        las::LasRecordWriter writer(dir.file("out.las"), reader.shared_format());
        FAIL() << "a waveform file was accepted";
    } catch (const IoError& e) {
        EXPECT_NE(std::string(e.what()).find("waveform"), std::string::npos) << e.what();
    }
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"in.las"});
}

TEST(LasRecordReader, TruncatedFilesFailAsReadLasFails) {
    LasFileBuilder builder(4, 6);
    builder.add_random_records(10, 3);
    TempDir dir;
    auto bytes = builder.bytes();
    bytes.resize(bytes.size() - 15);
    test::write_bytes(dir.file("cut.las"), bytes);
    EXPECT_THROW(las::LasRecordReader{dir.file("cut.las")}, IoError);
    EXPECT_THROW(las::LasRecordReader{dir.file("missing.las")}, IoError);
}

}  // namespace
}  // namespace lidar_refine
