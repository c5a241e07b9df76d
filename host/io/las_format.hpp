#pragma once
// Private to host/io: the LAS byte layouts (ASPRS LAS 1.4 R15, written from the public
// specification), the parsed source description kept with the raw point records, and the
// helpers las.cpp composes into read_las / write_las.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "lidar_refine/io.hpp"
#include "lidar_refine/point_cloud.hpp"

namespace lidar_refine {
namespace las {

// Public header block field offsets (spec tables 3/4: identical prefix in every version).
inline constexpr std::size_t kGlobalEncodingAt = 6;
inline constexpr std::size_t kVersionMajorAt = 24;
inline constexpr std::size_t kVersionMinorAt = 25;
inline constexpr std::size_t kSystemIdAt = 26;
inline constexpr std::size_t kSoftwareAt = 58;
inline constexpr std::size_t kCreationDayAt = 90;
inline constexpr std::size_t kCreationYearAt = 92;
inline constexpr std::size_t kHeaderSizeAt = 94;
inline constexpr std::size_t kPointDataOffsetAt = 96;
inline constexpr std::size_t kVlrCountAt = 100;
inline constexpr std::size_t kPointFormatAt = 104;
inline constexpr std::size_t kRecordLengthAt = 105;
inline constexpr std::size_t kLegacyCountAt = 107;
inline constexpr std::size_t kLegacyByReturnAt = 111;  // 5 x uint32
inline constexpr std::size_t kScaleAt = 131;           // 3 x double
inline constexpr std::size_t kOffsetAt = 155;          // 3 x double
inline constexpr std::size_t kBoundsAt = 179;          // max x, min x, max y, min y, max z, min z
inline constexpr std::size_t kWaveformStartAt = 227;   // LAS 1.3+
inline constexpr std::size_t kFirstEvlrAt = 235;       // LAS 1.4
inline constexpr std::size_t kEvlrCountAt = 243;
inline constexpr std::size_t kCountAt = 247;
inline constexpr std::size_t kByReturnAt = 255;  // 15 x uint64

inline constexpr std::size_t kVlrHeaderSize = 54;
inline constexpr std::size_t kEvlrHeaderSize = 60;
inline constexpr std::size_t kExtraBytesDescriptorSize = 192;
inline constexpr std::uint16_t kExtraBytesRecordId = 4;
inline constexpr const char* kSpecUserId = "LASF_Spec";
inline constexpr std::uint8_t kCompressionBits = 0xC0;
inline constexpr std::uint16_t kWktGlobalEncodingBit = 0x10;
inline constexpr std::uint16_t kInternalWaveformBit = 0x02;
inline constexpr int kMaxPointFormat = 10;

/// `value` with up to 12 significant digits, for messages ("0.001", "1e-09", "inf").
std::string format_number(double value);

/// Size of the standard header of LAS 1.`minor` (227, 235 or 375 bytes).
std::size_t standard_header_size(int minor);
/// Bytes every record of `format` (0-10) needs before any extra bytes.
std::size_t point_format_size(int format);
/// Formats 6-10 (LAS 1.4 layout: 4-bit returns, separate flags byte).
inline bool is_extended_format(int format) { return format >= 6; }

/// The header fields lidar-refine interprets; the raw bytes carry everything else.
struct LasHeader {
    int version_minor = 4;  ///< major is always 1
    std::uint16_t global_encoding = 0;
    std::uint16_t header_size = 0;
    std::uint32_t point_data_offset = 0;
    std::uint32_t vlr_count = 0;
    int point_format = 0;
    std::uint16_t record_length = 0;
    std::uint64_t point_count = 0;
    Eigen::Vector3d scale = Eigen::Vector3d::Ones();
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();
    std::uint64_t waveform_start = 0;  ///< LAS 1.3+
    std::uint64_t first_evlr = 0;      ///< LAS 1.4
    std::uint32_t evlr_count = 0;      ///< LAS 1.4
};

/// A variable-length record (54-byte header) or extended one (60-byte header), kept raw.
struct LasVariableRecord {
    std::vector<std::uint8_t> header;
    std::vector<std::uint8_t> payload;

    bool is_extended() const { return header.size() == kEvlrHeaderSize; }
    std::string user_id() const;
    std::uint16_t record_id() const;
    std::size_t size() const { return header.size() + payload.size(); }
    /// Rewrites the length field of the header from payload.size().
    void update_length();
};

/// One field of the extra-bytes VLR (record id 4, user id "LASF_Spec").
struct ExtraBytesField {
    std::string name;
    std::uint8_t data_type = 0;  ///< 0 undocumented bytes, 1-10 scalars, 11-30 arrays
    std::uint8_t options = 0;    ///< bit 3: scale valid, bit 4: offset valid
    std::size_t offset = 0;      ///< byte offset inside the point record
    std::size_t size = 0;        ///< bytes
    double scale = 1.0;
    double value_offset = 0.0;

    bool is_scalar() const { return data_type >= 1 && data_type <= 10; }
};

/// Everything of a LAS source file but its point records, so the writer can reproduce it.
struct LasSourceFormat final : SourceFormat {
    LasHeader header;
    std::vector<std::uint8_t> header_bytes;  ///< header_size bytes, past-standard bytes included
    std::vector<LasVariableRecord> vlrs;
    std::vector<std::uint8_t> gap;  ///< bytes between the last VLR and the point data
    std::vector<LasVariableRecord> evlrs;
    std::vector<std::uint8_t> trailing;  ///< LAS < 1.4: bytes after the point data
    std::vector<ExtraBytesField> extra_fields;
    int waveform_evlr = -1;  ///< EVLR that header.waveform_start points at (LAS 1.4)

    std::string description() const override;
    std::string crs_kind() const override;
};

// --- las_header.cpp ---------------------------------------------------------------------------

/// Parses and checks the public header block; `bytes` holds at least its first 375 bytes or the
/// whole file. Throws IoError naming `path` and the problem.
LasHeader parse_header(const std::vector<std::uint8_t>& bytes, std::uint64_t file_size,
                       const std::string& path);

/// Splits [header_size, point_data_offset) of `head` into VLRs and the gap after them.
void parse_vlrs(const std::vector<std::uint8_t>& head, std::uint64_t file_size,
                const std::string& path, LasSourceFormat& source);

/// The 375-byte header of a LAS 1.4 file written from a cloud without a LAS source.
std::vector<std::uint8_t> make_fresh_header(int point_format, const Eigen::Vector3d& scale,
                                            const Eigen::Vector3d& offset);

/// What the writer accumulates over the records it writes.
struct LasTotals {
    std::uint64_t count = 0;
    std::array<std::uint64_t, 15> by_return{};
    std::array<std::int32_t, 3> min{};
    std::array<std::int32_t, 3> max{};
};

/// Where the parts of the output file landed.
struct LasPlacement {
    std::uint64_t point_data_offset = 0;
    std::uint32_t vlr_count = 0;
    std::uint16_t record_length = 0;
    std::uint64_t first_evlr = 0;
    std::uint32_t evlr_count = 0;
    std::uint64_t waveform_start = 0;
};

/// Writes counts, by-return counts, bounds and offsets into `header` (LAS 1.`minor`).
void finish_header(std::vector<std::uint8_t>& header, int minor, int point_format,
                   const Eigen::Vector3d& scale, const Eigen::Vector3d& offset,
                   const LasTotals& totals, const LasPlacement& placement, const std::string& path);

// --- las_extra_bytes.cpp ----------------------------------------------------------------------

/// Index of the extra-bytes record in `records`, or -1.
int find_extra_bytes_record(const std::vector<LasVariableRecord>& records);

/// The fields described by an extra-bytes record, with offsets inside records of
/// `record_length` bytes of `point_format`. Throws IoError if they do not fit.
std::vector<ExtraBytesField> parse_extra_bytes(const std::vector<std::uint8_t>& payload,
                                               int point_format, std::size_t record_length,
                                               const std::string& path);

/// The field called `name`, or nullptr.
const ExtraBytesField* find_field(const std::vector<ExtraBytesField>& fields,
                                  const std::string& name);

/// Value of a scalar field (scale and offset applied).
double decode_field(const ExtraBytesField& field, const std::uint8_t* record);
/// Stores `value` in a scalar field (scale and offset removed; integers rounded and clamped).
void encode_field(const ExtraBytesField& field, double value, std::uint8_t* record);

/// A 192-byte descriptor of a scalar field without scale, offset or no-data value.
std::vector<std::uint8_t> make_descriptor(const std::string& name, std::uint8_t data_type,
                                          const std::string& description);
/// Descriptors (data type 0) covering `bytes` undocumented bytes, at most 255 each.
std::vector<std::uint8_t> make_undocumented_descriptors(std::size_t bytes);
/// A fresh extra-bytes VLR holding `payload`.
LasVariableRecord make_extra_bytes_vlr(std::vector<std::uint8_t> payload);

// --- las_layout.cpp ---------------------------------------------------------------------------

/// The shape of the file write_las produces: header template, records, fields to fill.
struct LasOutputLayout {
    std::vector<std::uint8_t> header;
    int version_minor = 4;
    int point_format = 6;
    Eigen::Vector3d scale = Eigen::Vector3d::Constant(0.001);
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();
    const SourceRecords* records = nullptr;  ///< null: records are built from defaults
    std::size_t source_record_length = 0;    ///< bytes copied from each source record
    std::size_t record_length = 0;
    std::vector<LasVariableRecord> vlrs;
    std::vector<std::uint8_t> gap;
    std::vector<LasVariableRecord> evlrs;
    std::vector<std::uint8_t> trailing;
    std::vector<ExtraBytesField> normal_fields;  ///< empty or x, y, z
    std::optional<ExtraBytesField> label_field;
    int waveform_evlr = -1;
    std::uint64_t source_waveform_start = 0;
    std::uint64_t source_points_end = 0;  ///< where the source's point data ended
};

/// Lays out the output for `cloud`: a copy of its LAS source with the tool's fields added or
/// overwritten, or a fresh LAS 1.4 point format 6 file.
LasOutputLayout plan_output(const PointCloud& cloud, const WriteOptions& options,
                            const std::string& path);

/// Builds output records [begin, end) of `cloud` into `out` and adds them to `totals`.
void build_records(const LasOutputLayout& layout, const PointCloud& cloud, std::size_t begin,
                   std::size_t end, std::uint8_t* out, LasTotals& totals, const std::string& path);

}  // namespace las
}  // namespace lidar_refine
