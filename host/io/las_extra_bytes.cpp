// The extra-bytes VLR (LAS 1.4 R15 section 2.6, record id 4): field descriptors, their place in
// the point record, and scalar values read and written through them.

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "io/las_bytes.hpp"
#include "io/las_format.hpp"
#include "lidar_refine/error.hpp"

namespace lidar_refine {
namespace las {
namespace {

constexpr std::size_t kNameAt = 4;
constexpr std::size_t kScaleFieldAt = 112;
constexpr std::size_t kOffsetFieldAt = 136;
constexpr std::size_t kDescriptionAt = 160;
constexpr std::uint8_t kScaleBit = 0x08;
constexpr std::uint8_t kOffsetBit = 0x10;

// Bytes of one element of the scalar types 1-10: u8 i8 u16 i16 u32 i32 u64 i64 f32 f64.
constexpr std::size_t kScalarSizes[10] = {1, 1, 2, 2, 4, 4, 8, 8, 4, 8};

std::size_t field_size(std::uint8_t data_type, std::uint8_t options) {
    if (data_type == 0) return options;  // undocumented bytes: options holds the count
    if (data_type <= 10) return kScalarSizes[data_type - 1];
    if (data_type <= 20) return 2 * kScalarSizes[data_type - 11];  // deprecated 2-arrays
    if (data_type <= 30) return 3 * kScalarSizes[data_type - 21];  // deprecated 3-arrays
    return 0;
}

template <typename T>
T clamp_round(double raw) {
    const double lo = static_cast<double>(std::numeric_limits<T>::lowest());
    const double hi = static_cast<double>(std::numeric_limits<T>::max());
    const double r = std::round(raw);
    if (!(r > lo)) return std::numeric_limits<T>::lowest();
    if (!(r < hi)) return std::numeric_limits<T>::max();
    return static_cast<T>(r);
}

}  // namespace

int find_extra_bytes_record(const std::vector<LasVariableRecord>& records) {
    for (std::size_t i = 0; i < records.size(); ++i) {
        if (records[i].user_id() == kSpecUserId && records[i].record_id() == kExtraBytesRecordId) {
            return static_cast<int>(i);
        }
    }
    return -1;
}

std::vector<ExtraBytesField> parse_extra_bytes(const std::vector<std::uint8_t>& payload,
                                               int point_format, std::size_t record_length,
                                               const std::string& path) {
    const std::string where = "las: '" + path + "': ";
    if (payload.size() % kExtraBytesDescriptorSize != 0) {
        throw IoError(where + "extra-bytes VLR has " + std::to_string(payload.size()) +
                      " bytes, not a multiple of 192");
    }
    std::vector<ExtraBytesField> fields;
    std::size_t offset = point_format_size(point_format);
    for (std::size_t at = 0; at < payload.size(); at += kExtraBytesDescriptorSize) {
        const std::uint8_t* d = payload.data() + at;
        ExtraBytesField field;
        field.data_type = d[2];
        field.options = d[3];
        field.name = load_string(d + kNameAt, 32);
        field.size = field_size(field.data_type, field.options);
        if (field.size == 0) {
            throw IoError(where + "extra-bytes field '" + field.name + "' has unknown data type " +
                          std::to_string(field.data_type) + " or size 0");
        }
        if (field.is_scalar()) {
            if (field.options & kScaleBit) field.scale = load_f64(d + kScaleFieldAt);
            if (field.options & kOffsetBit) field.value_offset = load_f64(d + kOffsetFieldAt);
        }
        field.offset = offset;
        offset += field.size;
        fields.push_back(std::move(field));
    }
    if (offset > record_length) {
        throw IoError(where + "extra-bytes VLR describes " +
                      std::to_string(offset - point_format_size(point_format)) +
                      " bytes per point, but the " + std::to_string(record_length) +
                      "-byte records of point format " + std::to_string(point_format) +
                      " have only " +
                      std::to_string(record_length - point_format_size(point_format)));
    }
    return fields;
}

const ExtraBytesField* find_field(const std::vector<ExtraBytesField>& fields,
                                  const std::string& name) {
    for (const auto& field : fields) {
        if (field.name == name) return &field;
    }
    return nullptr;
}

double decode_field(const ExtraBytesField& field, const std::uint8_t* record) {
    const std::uint8_t* p = record + field.offset;
    double raw = 0.0;
    switch (field.data_type) {
        case 1:
            raw = p[0];
            break;
        case 2:
            raw = static_cast<std::int8_t>(p[0]);
            break;
        case 3:
            raw = load_u16(p);
            break;
        case 4:
            raw = static_cast<std::int16_t>(load_u16(p));
            break;
        case 5:
            raw = load_u32(p);
            break;
        case 6:
            raw = load_i32(p);
            break;
        case 7:
            raw = static_cast<double>(load_u64(p));
            break;
        case 8:
            raw = static_cast<double>(static_cast<std::int64_t>(load_u64(p)));
            break;
        case 9:
            raw = load_f32(p);
            break;
        case 10:
            raw = load_f64(p);
            break;
        default:
            return std::numeric_limits<double>::quiet_NaN();
    }
    return raw * field.scale + field.value_offset;
}

void encode_field(const ExtraBytesField& field, double value, std::uint8_t* record) {
    std::uint8_t* p = record + field.offset;
    const double raw = (value - field.value_offset) / field.scale;
    switch (field.data_type) {
        case 1:
            p[0] = clamp_round<std::uint8_t>(raw);
            break;
        case 2:
            p[0] = static_cast<std::uint8_t>(clamp_round<std::int8_t>(raw));
            break;
        case 3:
            store_u16(p, clamp_round<std::uint16_t>(raw));
            break;
        case 4:
            store_u16(p, static_cast<std::uint16_t>(clamp_round<std::int16_t>(raw)));
            break;
        case 5:
            store_u32(p, clamp_round<std::uint32_t>(raw));
            break;
        case 6:
            store_i32(p, clamp_round<std::int32_t>(raw));
            break;
        case 7:
            store_u64(p, clamp_round<std::uint64_t>(raw));
            break;
        case 8:
            store_u64(p, static_cast<std::uint64_t>(clamp_round<std::int64_t>(raw)));
            break;
        case 9:
            store_f32(p, static_cast<float>(raw));
            break;
        case 10:
            store_f64(p, raw);
            break;
        default:
            break;
    }
}

std::vector<std::uint8_t> make_descriptor(const std::string& name, std::uint8_t data_type,
                                          const std::string& description) {
    std::vector<std::uint8_t> d(kExtraBytesDescriptorSize, 0);
    d[2] = data_type;
    store_string(d.data() + kNameAt, 32, name);
    store_string(d.data() + kDescriptionAt, 32, description);
    return d;
}

std::vector<std::uint8_t> make_undocumented_descriptors(std::size_t bytes) {
    std::vector<std::uint8_t> out;
    for (int part = 0; bytes > 0; ++part) {
        const std::size_t n = std::min<std::size_t>(bytes, 255);
        auto d = make_descriptor("undocumented_" + std::to_string(part), 0,
                                 "bytes the source left undescribed");
        d[3] = static_cast<std::uint8_t>(n);
        out.insert(out.end(), d.begin(), d.end());
        bytes -= n;
    }
    return out;
}

LasVariableRecord make_extra_bytes_vlr(std::vector<std::uint8_t> payload) {
    LasVariableRecord record;
    record.header.assign(kVlrHeaderSize, 0);
    store_string(record.header.data() + 2, 16, kSpecUserId);
    store_u16(record.header.data() + 18, kExtraBytesRecordId);
    store_string(record.header.data() + 22, 32, "Extra Bytes Record");
    record.payload = std::move(payload);
    record.update_length();
    return record;
}

}  // namespace las
}  // namespace lidar_refine
