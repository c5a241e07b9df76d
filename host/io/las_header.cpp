// LAS public header block and VLRs: parsing with checks, and the fields the writer recomputes.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <limits>

#include "io/las_bytes.hpp"
#include "io/las_format.hpp"
#include "lidar_refine/error.hpp"

namespace lidar_refine {
namespace las {
namespace {

std::string where(const std::string& path) { return "las: '" + path + "': "; }

std::string printable(const std::uint8_t* p, std::size_t size) {
    std::string text;
    for (std::size_t i = 0; i < size; ++i) {
        text += (p[i] >= 0x20 && p[i] < 0x7f) ? static_cast<char>(p[i]) : '?';
    }
    return text;
}

void check_scale_and_offset(const LasHeader& header, const std::string& path) {
    static const char* const kAxis[3] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a) {
        const double scale = header.scale[a];
        if (!std::isfinite(scale) || scale == 0.0) {
            throw IoError(where(path) + kAxis[a] + " scale factor " + format_number(scale) +
                          " is unusable (must be finite and non-zero)");
        }
        if (!std::isfinite(header.offset[a])) {
            throw IoError(where(path) + kAxis[a] + " offset is not finite");
        }
        // Every 32-bit integer must map to a finite coordinate.
        if (!std::isfinite(std::abs(scale) * 2147483648.0 + std::abs(header.offset[a]))) {
            throw IoError(where(path) + kAxis[a] + " scale factor " + format_number(scale) +
                          " and offset " + format_number(header.offset[a]) +
                          " overflow the coordinate range");
        }
    }
}

// Day of year and year for a new file's header; SOURCE_DATE_EPOCH makes builds reproducible.
std::pair<std::uint16_t, std::uint16_t> creation_date() {
    std::time_t now = std::time(nullptr);
    if (const char* epoch = std::getenv("SOURCE_DATE_EPOCH")) {
        now = static_cast<std::time_t>(std::strtoll(epoch, nullptr, 10));
    }
    std::tm utc{};
    gmtime_r(&now, &utc);
    return {static_cast<std::uint16_t>(utc.tm_yday + 1),
            static_cast<std::uint16_t>(utc.tm_year + 1900)};
}

}  // namespace

std::string format_number(double value) {
    char text[32];
    std::snprintf(text, sizeof text, "%.12g", value);
    return text;
}

std::size_t standard_header_size(int minor) {
    if (minor >= 4) return 375;
    if (minor == 3) return 235;
    return 227;
}

std::size_t point_format_size(int format) {
    static const std::size_t kSizes[kMaxPointFormat + 1] = {20, 28, 26, 34, 57, 63,
                                                            30, 36, 38, 59, 67};
    return kSizes[format];
}

std::string LasVariableRecord::user_id() const { return load_string(header.data() + 2, 16); }

std::uint16_t LasVariableRecord::record_id() const { return load_u16(header.data() + 18); }

void LasVariableRecord::update_length() {
    if (is_extended()) {
        store_u64(header.data() + 20, payload.size());
    } else {
        store_u16(header.data() + 20, static_cast<std::uint16_t>(payload.size()));
    }
}

std::string LasSourceFormat::description() const {
    return "LAS 1." + std::to_string(header.version_minor) + ", point format " +
           std::to_string(header.point_format) + ", " + std::to_string(header.record_length) +
           "-byte records";
}

std::string LasSourceFormat::crs_kind() const {
    bool wkt = false;
    bool geotiff = false;
    for (const auto* list : {&vlrs, &evlrs}) {
        for (const auto& record : *list) {
            if (record.user_id() != "LASF_Projection") continue;
            wkt = wkt || record.record_id() == 2112;
            geotiff = geotiff || record.record_id() == 34735;
        }
    }
    // A 1.4 file that sets the WKT bit declares WKT authoritative over any GeoTIFF keys.
    if (wkt && (!geotiff || (header.global_encoding & kWktGlobalEncodingBit))) return "WKT";
    if (geotiff) return "GeoTIFF";
    return "";
}

namespace {

// Signature, version and sizes: what must hold before any other field means anything.
LasHeader parse_identity(const std::vector<std::uint8_t>& bytes, std::uint64_t file_size,
                         const std::string& path) {
    if (file_size == 0) throw IoError(where(path) + "file is empty");
    if (bytes.size() < 4 || std::string(bytes.begin(), bytes.begin() + 4) != "LASF") {
        throw IoError(where(path) + "not a LAS file (signature '" +
                      printable(bytes.data(), std::min<std::size_t>(bytes.size(), 4)) +
                      "', expected 'LASF')");
    }
    if (bytes.size() <= kVersionMinorAt) {
        throw IoError(where(path) + "truncated header (file has " + std::to_string(file_size) +
                      " bytes)");
    }
    const int major = bytes[kVersionMajorAt];
    const int minor = bytes[kVersionMinorAt];
    if (major != 1 || minor > 4) {
        throw IoError(where(path) + "unsupported LAS version " + std::to_string(major) + "." +
                      std::to_string(minor) + " (supported: 1.0 to 1.4)");
    }
    const std::size_t standard = standard_header_size(minor);
    const std::string version = "LAS 1." + std::to_string(minor);
    if (file_size < standard || bytes.size() < standard) {
        throw IoError(where(path) + "truncated header (file has " + std::to_string(file_size) +
                      " bytes, a " + version + " header needs " + std::to_string(standard) + ")");
    }
    LasHeader h;
    h.version_minor = minor;
    h.header_size = load_u16(&bytes[kHeaderSizeAt]);
    if (h.header_size < standard) {
        throw IoError(where(path) + "header size " + std::to_string(h.header_size) +
                      " is too small for " + version + " (needs at least " +
                      std::to_string(standard) + ")");
    }
    if (file_size < h.header_size) {
        throw IoError(where(path) + "truncated header (header size " +
                      std::to_string(h.header_size) + ", file has " + std::to_string(file_size) +
                      " bytes)");
    }
    h.point_data_offset = load_u32(&bytes[kPointDataOffsetAt]);
    if (h.point_data_offset < h.header_size) {
        throw IoError(where(path) + "offset to point data " + std::to_string(h.point_data_offset) +
                      " lies inside the header (" + std::to_string(h.header_size) + " bytes)");
    }
    return h;
}

void parse_point_format(const std::vector<std::uint8_t>& bytes, const std::string& path,
                        LasHeader& h) {
    const std::uint8_t format_byte = bytes[kPointFormatAt];
    if (format_byte & kCompressionBits) {
        throw IoError(where(path) + "point format byte " + std::to_string(format_byte) +
                      " has the compression bits set: compressed LAS (LAZ) is not supported; "
                      "decompress it first (for example with laszip or pdal translate), or read "
                      "it with the Python package (python -m lidar_refine)");
    }
    if (format_byte > kMaxPointFormat) {
        throw IoError(where(path) + "unsupported point format " + std::to_string(format_byte) +
                      " (supported: 0 to 10)");
    }
    h.point_format = format_byte;
    h.record_length = load_u16(&bytes[kRecordLengthAt]);
    if (h.record_length < point_format_size(h.point_format)) {
        throw IoError(where(path) + "point record length " + std::to_string(h.record_length) +
                      " is smaller than point format " + std::to_string(h.point_format) +
                      " needs (" + std::to_string(point_format_size(h.point_format)) + " bytes)");
    }
}

}  // namespace

LasHeader parse_header(const std::vector<std::uint8_t>& bytes, std::uint64_t file_size,
                       const std::string& path) {
    LasHeader h = parse_identity(bytes, file_size, path);
    h.global_encoding = load_u16(&bytes[kGlobalEncodingAt]);
    h.vlr_count = load_u32(&bytes[kVlrCountAt]);
    parse_point_format(bytes, path, h);
    h.point_count = load_u32(&bytes[kLegacyCountAt]);
    for (int a = 0; a < 3; ++a) {
        h.scale[a] = load_f64(&bytes[kScaleAt + 8 * a]);
        h.offset[a] = load_f64(&bytes[kOffsetAt + 8 * a]);
    }
    check_scale_and_offset(h, path);
    if (h.version_minor >= 3) h.waveform_start = load_u64(&bytes[kWaveformStartAt]);
    if (h.version_minor >= 4) {
        h.first_evlr = load_u64(&bytes[kFirstEvlrAt]);
        h.evlr_count = load_u32(&bytes[kEvlrCountAt]);
        // The 64-bit count is authoritative in 1.4; some writers fill only the legacy field.
        const std::uint64_t count = load_u64(&bytes[kCountAt]);
        if (count != 0) h.point_count = count;
    }
    return h;
}

void parse_vlrs(const std::vector<std::uint8_t>& head, std::uint64_t file_size,
                const std::string& path, LasSourceFormat& source) {
    const LasHeader& h = source.header;
    std::size_t pos = h.header_size;
    const auto need = [&](std::size_t end, std::uint32_t k) {
        if (end <= head.size()) return;
        if (end > file_size) {
            throw IoError(where(path) + "truncated VLR " + std::to_string(k + 1) + " of " +
                          std::to_string(h.vlr_count) + " (it needs bytes up to " +
                          std::to_string(end) + ", the file has " + std::to_string(file_size) +
                          ")");
        }
        throw IoError(where(path) + "offset to point data " + std::to_string(h.point_data_offset) +
                      " lies inside VLR " + std::to_string(k + 1) + " of " +
                      std::to_string(h.vlr_count) + " (it ends at byte " + std::to_string(end) +
                      ")");
    };
    source.vlrs.reserve(std::min<std::uint32_t>(h.vlr_count, 1024));
    for (std::uint32_t k = 0; k < h.vlr_count; ++k) {
        need(pos + kVlrHeaderSize, k);
        LasVariableRecord record;
        record.header.assign(head.begin() + pos, head.begin() + pos + kVlrHeaderSize);
        const std::size_t length = load_u16(&head[pos + 20]);
        pos += kVlrHeaderSize;
        need(pos + length, k);
        record.payload.assign(head.begin() + pos, head.begin() + pos + length);
        pos += length;
        source.vlrs.push_back(std::move(record));
    }
    if (h.point_data_offset > file_size) {
        throw IoError(where(path) + "offset to point data " + std::to_string(h.point_data_offset) +
                      " is past the end of the file (" + std::to_string(file_size) + " bytes)");
    }
    source.gap.assign(head.begin() + pos, head.begin() + h.point_data_offset);
}

std::vector<std::uint8_t> make_fresh_header(int point_format, const Eigen::Vector3d& scale,
                                            const Eigen::Vector3d& offset) {
    std::vector<std::uint8_t> header(standard_header_size(4), 0);
    store_string(header.data(), 4, "LASF");
    // Formats 6-10 require the CRS, if any, as WKT; say so even when no CRS is attached.
    store_u16(&header[kGlobalEncodingAt], kWktGlobalEncodingBit);
    header[kVersionMajorAt] = 1;
    header[kVersionMinorAt] = 4;
    store_string(&header[kSystemIdAt], 32, "OTHER");
    store_string(&header[kSoftwareAt], 32, "lidar-refine");
    const auto date = creation_date();
    store_u16(&header[kCreationDayAt], date.first);
    store_u16(&header[kCreationYearAt], date.second);
    store_u16(&header[kHeaderSizeAt], static_cast<std::uint16_t>(header.size()));
    header[kPointFormatAt] = static_cast<std::uint8_t>(point_format);
    for (int a = 0; a < 3; ++a) {
        store_f64(&header[kScaleAt + 8 * a], scale[a]);
        store_f64(&header[kOffsetAt + 8 * a], offset[a]);
    }
    return header;
}

void finish_header(std::vector<std::uint8_t>& header, int minor, int point_format,
                   const Eigen::Vector3d& scale, const Eigen::Vector3d& offset,
                   const LasTotals& totals, const LasPlacement& placement,
                   const std::string& path) {
    constexpr std::uint64_t kMax32 = std::numeric_limits<std::uint32_t>::max();
    if (placement.point_data_offset > kMax32) {
        throw IoError(where(path) + "the VLRs are too large (point data would start at byte " +
                      std::to_string(placement.point_data_offset) + ")");
    }
    if (minor < 4 && totals.count > kMax32) {
        throw IoError(where(path) + std::to_string(totals.count) + " points exceed what a LAS 1." +
                      std::to_string(minor) + " file can count (4294967295)");
    }
    store_u32(&header[kPointDataOffsetAt], static_cast<std::uint32_t>(placement.point_data_offset));
    store_u32(&header[kVlrCountAt], placement.vlr_count);
    store_u16(&header[kRecordLengthAt], placement.record_length);
    // LAS 1.4 zeroes the legacy counts where they cannot describe the file.
    const bool legacy = minor < 4 || (!is_extended_format(point_format) && totals.count <= kMax32);
    store_u32(&header[kLegacyCountAt], legacy ? static_cast<std::uint32_t>(totals.count) : 0);
    for (int r = 0; r < 5; ++r) {
        const auto n = legacy ? static_cast<std::uint32_t>(totals.by_return[r]) : 0;
        store_u32(&header[kLegacyByReturnAt + 4 * r], n);
    }
    for (int a = 0; a < 3; ++a) {
        double lo = 0.0;
        double hi = 0.0;
        if (totals.count > 0) {
            const double p = totals.min[a] * scale[a] + offset[a];
            const double q = totals.max[a] * scale[a] + offset[a];
            lo = std::min(p, q);
            hi = std::max(p, q);
        }
        store_f64(&header[kBoundsAt + 16 * a], hi);
        store_f64(&header[kBoundsAt + 16 * a + 8], lo);
    }
    if (minor >= 3) store_u64(&header[kWaveformStartAt], placement.waveform_start);
    if (minor >= 4) {
        store_u64(&header[kFirstEvlrAt], placement.first_evlr);
        store_u32(&header[kEvlrCountAt], placement.evlr_count);
        store_u64(&header[kCountAt], totals.count);
        for (int r = 0; r < 15; ++r) store_u64(&header[kByReturnAt + 8 * r], totals.by_return[r]);
    }
}

}  // namespace las
}  // namespace lidar_refine
