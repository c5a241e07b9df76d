#include "io/las_stream.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <limits>

#include "lidar_refine/error.hpp"
#include "lidar_refine/log.hpp"

namespace lidar_refine {
namespace las {
namespace {

std::string where(const std::string& path) { return "las: '" + path + "': "; }

void check_point_block(const LasHeader& h, std::uint64_t file_size, const std::string& path) {
    const std::uint64_t available = file_size - h.point_data_offset;
    if (h.point_count > available / h.record_length) {
        const long double expected = static_cast<long double>(h.point_count) * h.record_length;
        throw IoError(where(path) + "point count " + std::to_string(h.point_count) +
                      " exceeds file size (expected " +
                      std::to_string(static_cast<unsigned long long>(
                          std::min<long double>(expected, 1.8e19L))) +
                      " bytes of " + std::to_string(h.record_length) + "-byte records from byte " +
                      std::to_string(h.point_data_offset) + ", got " + std::to_string(available) +
                      ")");
    }
    if (h.point_count > std::numeric_limits<std::uint32_t>::max()) {
        throw IoError(where(path) + std::to_string(h.point_count) +
                      " points exceed the 4294967295 lidar-refine can index");
    }
}

void read_evlrs(InputFile& file, std::uint64_t points_end, const std::string& path,
                LasSourceFormat& source) {
    const LasHeader& h = source.header;
    if (h.evlr_count == 0) {
        if (file.size() > points_end) {
            log_warning(where(path) + std::to_string(file.size() - points_end) +
                        " bytes after the point data belong to no EVLR; they are not carried");
        }
        return;
    }
    if (h.first_evlr < points_end) {
        throw IoError(where(path) + "first EVLR at byte " + std::to_string(h.first_evlr) +
                      " overlaps the point data (which ends at byte " + std::to_string(points_end) +
                      ")");
    }
    std::uint64_t pos = h.first_evlr;
    for (std::uint32_t k = 0; k < h.evlr_count; ++k) {
        const auto truncated = [&] {
            return IoError(where(path) + "truncated EVLR " + std::to_string(k + 1) + " of " +
                           std::to_string(h.evlr_count) + " at byte " + std::to_string(pos) +
                           " (file has " + std::to_string(file.size()) + " bytes)");
        };
        if (pos > file.size() || file.size() - pos < kEvlrHeaderSize) throw truncated();
        LasVariableRecord record;
        record.header = file.read(pos, kEvlrHeaderSize);
        const std::uint64_t length = load_u64(record.header.data() + 20);
        if (length > file.size() - pos - kEvlrHeaderSize) throw truncated();
        if (pos == h.waveform_start) source.waveform_evlr = static_cast<int>(k);
        record.payload = file.read(pos + kEvlrHeaderSize, static_cast<std::size_t>(length));
        pos += kEvlrHeaderSize + length;
        source.evlrs.push_back(std::move(record));
    }
}

void read_extra_fields(const std::string& path, LasSourceFormat& source) {
    const int in_vlrs = find_extra_bytes_record(source.vlrs);
    const int in_evlrs = find_extra_bytes_record(source.evlrs);
    const LasVariableRecord* record = nullptr;
    if (in_vlrs >= 0) record = &source.vlrs[in_vlrs];
    if (!record && in_evlrs >= 0) record = &source.evlrs[in_evlrs];
    if (!record) return;
    source.extra_fields = parse_extra_bytes(record->payload, source.header.point_format,
                                            source.header.record_length, path);
}

void put(std::ofstream& out, const std::vector<std::uint8_t>& bytes) {
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
}

}  // namespace

InputFile::InputFile(const std::string& path) : path_(path) {
    file_ = std::fopen(path.c_str(), "rb");
    if (!file_) throw IoError("las: cannot open '" + path + "': " + std::strerror(errno));
    struct stat info {};
    if (::fstat(::fileno(file_), &info) != 0 || !S_ISREG(info.st_mode)) {
        std::fclose(file_);
        throw IoError("las: '" + path + "' is not a regular file");
    }
    size_ = static_cast<std::uint64_t>(info.st_size);
}

InputFile::~InputFile() { std::fclose(file_); }

void InputFile::read(std::uint64_t offset, std::size_t count, std::uint8_t* out) {
    if (count == 0) return;
    if (::fseeko(file_, static_cast<off_t>(offset), SEEK_SET) != 0 ||
        std::fread(out, 1, count, file_) != count) {
        throw IoError(where(path_) + "read of " + std::to_string(count) + " bytes at " +
                      std::to_string(offset) + " failed");
    }
}

std::vector<std::uint8_t> InputFile::read(std::uint64_t offset, std::size_t count) {
    std::vector<std::uint8_t> bytes(count);
    read(offset, count, bytes.data());
    return bytes;
}

std::shared_ptr<LasSourceFormat> read_source_format(InputFile& file, const std::string& path) {
    auto source = std::make_shared<LasSourceFormat>();
    const auto prefix = file.read(
        0, static_cast<std::size_t>(std::min<std::uint64_t>(file.size(), standard_header_size(4))));
    source->header = parse_header(prefix, file.size(), path);
    const LasHeader& h = source->header;
    const auto head = file.read(
        0, static_cast<std::size_t>(std::min<std::uint64_t>(file.size(), h.point_data_offset)));
    source->header_bytes.assign(head.begin(), head.begin() + h.header_size);
    parse_vlrs(head, file.size(), path, *source);
    check_point_block(h, file.size(), path);
    const std::uint64_t points_end = h.point_data_offset + h.point_count * h.record_length;
    if (h.version_minor >= 4) {
        read_evlrs(file, points_end, path, *source);
    } else {
        source->trailing = file.read(points_end, file.size() - points_end);
    }
    read_extra_fields(path, *source);
    return source;
}

std::uint8_t record_class(int point_format, const std::uint8_t* record) {
    return is_extended_format(point_format) ? record[16]
                                            : static_cast<std::uint8_t>(record[15] & 0x1F);
}

LasRecordReader::LasRecordReader(const std::string& path)
    : path_(path), file_(path), source_(read_source_format(file_, path)) {}

std::size_t LasRecordReader::read(std::size_t max_records, std::vector<std::uint8_t>& out) {
    const LasHeader& h = source_->header;
    const auto count =
        static_cast<std::size_t>(std::min<std::uint64_t>(max_records, h.point_count - next_));
    out.resize(count * h.record_length);
    file_.read(h.point_data_offset + next_ * h.record_length, out.size(), out.data());
    next_ += count;
    return count;
}

LasRecordWriter::LasRecordWriter(const std::string& path,
                                 std::shared_ptr<const LasSourceFormat> format)
    : path_(path), format_(std::move(format)), file_(path) {
    const LasSourceFormat& f = *format_;
    const bool internal_waveform =
        f.header.version_minor >= 3 && (f.header.global_encoding & kInternalWaveformBit) != 0;
    if (f.waveform_evlr >= 0 || internal_waveform) {
        throw IoError(where(path) + "the source keeps waveform data inside the file, which " +
                      "records written a block at a time cannot carry");
    }
    std::ofstream& out = file_.stream();
    put(out, f.header_bytes);  // rewritten by commit() once the totals are known
    point_data_offset_ = f.header_bytes.size() + f.gap.size();
    for (const auto& vlr : f.vlrs) {
        put(out, vlr.header);
        put(out, vlr.payload);
        point_data_offset_ += vlr.size();
    }
    put(out, f.gap);
}

void LasRecordWriter::write(const std::uint8_t* records, std::size_t count) {
    const int point_format = format_->header.point_format;
    const std::size_t length = format_->header.record_length;
    const int return_mask = is_extended_format(point_format) ? 0x0F : 0x07;
    for (std::size_t i = 0; i < count; ++i) {
        const std::uint8_t* rec = records + i * length;
        for (int a = 0; a < 3; ++a) {
            const std::int32_t q = load_i32(rec + 4 * a);
            if (totals_.count == 0 || q < totals_.min[a]) totals_.min[a] = q;
            if (totals_.count == 0 || q > totals_.max[a]) totals_.max[a] = q;
        }
        const int return_number = rec[14] & return_mask;
        if (return_number >= 1) ++totals_.by_return[return_number - 1];
        ++totals_.count;
    }
    file_.stream().write(reinterpret_cast<const char*>(records),
                         static_cast<std::streamsize>(count * length));
}

void LasRecordWriter::commit() {
    const LasSourceFormat& f = *format_;
    std::ofstream& out = file_.stream();
    for (const auto& evlr : f.evlrs) {
        put(out, evlr.header);
        put(out, evlr.payload);
    }
    LasPlacement placement;
    placement.point_data_offset = point_data_offset_;
    placement.vlr_count = static_cast<std::uint32_t>(f.vlrs.size());
    placement.record_length = f.header.record_length;
    placement.evlr_count = static_cast<std::uint32_t>(f.evlrs.size());
    placement.first_evlr =
        f.evlrs.empty() ? 0 : point_data_offset_ + totals_.count * f.header.record_length;
    placement.waveform_start = 0;
    std::vector<std::uint8_t> header = f.header_bytes;
    finish_header(header, f.header.version_minor, f.header.point_format, f.header.scale,
                  f.header.offset, totals_, placement, path_);
    out.seekp(0);
    put(out, header);
    file_.commit();
}

}  // namespace las
}  // namespace lidar_refine
