#include "support/las_fixtures.hpp"

#include <stdlib.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace lidar_refine {
namespace test {
namespace {

void put_string(std::vector<std::uint8_t>& bytes, std::size_t at, std::size_t size,
                const std::string& text) {
    std::fill(bytes.begin() + at, bytes.begin() + at + size, 0);
    std::copy_n(text.begin(), std::min(size, text.size()), bytes.begin() + at);
}

std::vector<std::uint8_t> variable_record(bool extended, const std::string& user_id,
                                          std::uint16_t record_id,
                                          const std::vector<std::uint8_t>& payload,
                                          const std::string& description) {
    std::vector<std::uint8_t> out(extended ? 60 : 54, 0);
    put_u16(out, 0, 0);
    put_string(out, 2, 16, user_id);
    put_u16(out, 18, record_id);
    if (extended) {
        put_u64(out, 20, payload.size());
        put_string(out, 28, 32, description);
    } else {
        put_u16(out, 20, static_cast<std::uint16_t>(payload.size()));
        put_string(out, 22, 32, description);
    }
    out.insert(out.end(), payload.begin(), payload.end());
    return out;
}

}  // namespace

std::size_t las_format_size(int format) {
    // Spec tables 7-17: 0 core, +8 GPS, +6 RGB, +29 wave packet; 6 core, +6 RGB, +2 NIR.
    static const std::size_t kSizes[11] = {20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};
    return kSizes[format];
}

std::vector<std::uint8_t> random_las_record(int format, std::size_t record_length,
                                            std::mt19937& rng, std::int32_t coordinate_range) {
    std::vector<std::uint8_t> rec(record_length);
    std::uniform_int_distribution<int> byte(0, 255);
    for (auto& b : rec) b = static_cast<std::uint8_t>(byte(rng));
    std::uniform_int_distribution<std::int32_t> coordinate(-coordinate_range, coordinate_range);
    for (int a = 0; a < 3; ++a) put_u32(rec, 4 * a, static_cast<std::uint32_t>(coordinate(rng)));
    const bool extended = format >= 6;
    const int max_returns = extended ? 15 : 7;
    const int returns = std::uniform_int_distribution<int>(1, max_returns)(rng);
    const int number = std::uniform_int_distribution<int>(1, returns)(rng);
    if (extended) {
        rec[14] = static_cast<std::uint8_t>(number | (returns << 4));
        const int angle = std::uniform_int_distribution<int>(-30000, 30000)(rng);
        put_u16(rec, 18, static_cast<std::uint16_t>(static_cast<std::int16_t>(angle)));
    } else {
        rec[14] = static_cast<std::uint8_t>(number | (returns << 3) | (rec[14] & 0xC0));
        rec[16] = static_cast<std::uint8_t>(
            static_cast<std::int8_t>(std::uniform_int_distribution<int>(-90, 90)(rng)));
    }
    const bool has_gps = format != 0 && format != 2;
    if (has_gps) {
        put_f64(rec, extended ? 22 : 20, std::uniform_real_distribution<double>(0.0, 1e6)(rng));
    }
    return rec;
}

std::vector<std::uint8_t> extra_bytes_descriptor(const std::string& name, std::uint8_t data_type,
                                                 std::uint8_t options,
                                                 const std::string& description, double scale,
                                                 double offset) {
    std::vector<std::uint8_t> d(192, 0);
    d[2] = data_type;
    d[3] = options;
    put_string(d, 4, 32, name);
    put_f64(d, 112, scale);
    put_f64(d, 136, offset);
    put_string(d, 160, 32, description);
    return d;
}

LasFileBuilder::LasFileBuilder(int minor, int format, std::size_t record_length)
    : minor_(minor),
      format_(format),
      record_length_(record_length == 0 ? las_format_size(format) : record_length) {}

void LasFileBuilder::add_vlr(const std::string& user_id, std::uint16_t record_id,
                             std::vector<std::uint8_t> payload, const std::string& description) {
    vlrs_.push_back(variable_record(false, user_id, record_id, payload, description));
}

void LasFileBuilder::add_evlr(const std::string& user_id, std::uint16_t record_id,
                              std::vector<std::uint8_t> payload, const std::string& description) {
    evlrs_.push_back(variable_record(true, user_id, record_id, payload, description));
}

void LasFileBuilder::add_random_records(std::size_t count, std::uint32_t seed,
                                        std::int32_t coordinate_range) {
    std::mt19937 rng(seed);
    for (std::size_t i = 0; i < count; ++i) {
        records_.push_back(random_las_record(format_, record_length_, rng, coordinate_range));
    }
}

std::size_t LasFileBuilder::header_size() const {
    const std::size_t standard = minor_ >= 4 ? 375 : (minor_ == 3 ? 235 : 227);
    return standard + padding_.size();
}

std::vector<std::uint8_t> LasFileBuilder::header(std::uint64_t point_data_offset,
                                                 std::uint64_t first_evlr) const {
    std::vector<std::uint8_t> h(header_size(), 0);
    put_string(h, 0, 4, "LASF");
    put_u16(h, 4, 4242);
    put_u16(h, 6, minor_ >= 4 && format_ >= 6 ? 0x11 : 0x01);
    for (int i = 0; i < 16; ++i) h[8 + i] = static_cast<std::uint8_t>(0xA0 + i);
    h[24] = 1;
    h[25] = static_cast<std::uint8_t>(minor_);
    put_string(h, 26, 32, "las_fixtures");
    put_string(h, 58, 32, "lidar-refine tests");
    put_u16(h, 90, 123);
    put_u16(h, 92, 2024);
    put_u16(h, 94, static_cast<std::uint16_t>(header_size()));
    put_u32(h, 96, static_cast<std::uint32_t>(point_data_offset));
    put_u32(h, 100, static_cast<std::uint32_t>(vlrs_.size()));
    h[104] = static_cast<std::uint8_t>(format_);
    put_u16(h, 105, static_cast<std::uint16_t>(record_length_));
    std::uint64_t by_return[15] = {};
    std::int32_t lo[3] = {0, 0, 0};
    std::int32_t hi[3] = {0, 0, 0};
    for (std::size_t i = 0; i < records_.size(); ++i) {
        const int number = records_[i][14] & (format_ >= 6 ? 0x0F : 0x07);
        if (number >= 1) ++by_return[number - 1];
        for (int a = 0; a < 3; ++a) {
            const std::int32_t v = get_i32(records_[i], 4 * a);
            lo[a] = i == 0 ? v : std::min(lo[a], v);
            hi[a] = i == 0 ? v : std::max(hi[a], v);
        }
    }
    const std::uint64_t count = records_.size();
    const bool legacy = minor_ < 4 || format_ < 6;
    put_u32(h, 107, legacy ? static_cast<std::uint32_t>(count) : 0);
    for (int r = 0; r < 5; ++r) {
        put_u32(h, 111 + 4 * r, legacy ? static_cast<std::uint32_t>(by_return[r]) : 0);
    }
    for (int a = 0; a < 3; ++a) {
        put_f64(h, 131 + 8 * a, scale_[a]);
        put_f64(h, 155 + 8 * a, offset_[a]);
        put_f64(h, 179 + 16 * a, count ? hi[a] * scale_[a] + offset_[a] : 0.0);
        put_f64(h, 187 + 16 * a, count ? lo[a] * scale_[a] + offset_[a] : 0.0);
    }
    if (minor_ >= 4) {
        put_u64(h, 235, evlrs_.empty() ? 0 : first_evlr);
        put_u32(h, 243, static_cast<std::uint32_t>(evlrs_.size()));
        put_u64(h, 247, count);
        for (int r = 0; r < 15; ++r) put_u64(h, 255 + 8 * r, by_return[r]);
    }
    std::copy(padding_.begin(), padding_.end(), h.end() - padding_.size());
    return h;
}

std::vector<std::uint8_t> LasFileBuilder::bytes() const {
    std::uint64_t offset = header_size() + gap_.size();
    for (const auto& v : vlrs_) offset += v.size();
    const std::uint64_t first_evlr = offset + records_.size() * record_length_;
    std::vector<std::uint8_t> out = header(offset, first_evlr);
    for (const auto& v : vlrs_) out.insert(out.end(), v.begin(), v.end());
    out.insert(out.end(), gap_.begin(), gap_.end());
    for (const auto& r : records_) {
        if (r.size() != record_length_) throw std::logic_error("record of the wrong length");
        out.insert(out.end(), r.begin(), r.end());
    }
    for (const auto& e : evlrs_) out.insert(out.end(), e.begin(), e.end());
    return out;
}

void LasFileBuilder::write(const std::string& path) const { write_bytes(path, bytes()); }

std::uint16_t get_u16(const std::vector<std::uint8_t>& b, std::size_t at) {
    return static_cast<std::uint16_t>(b.at(at) | (b.at(at + 1) << 8));
}

std::uint32_t get_u32(const std::vector<std::uint8_t>& b, std::size_t at) {
    return get_u16(b, at) | (static_cast<std::uint32_t>(get_u16(b, at + 2)) << 16);
}

std::uint64_t get_u64(const std::vector<std::uint8_t>& b, std::size_t at) {
    return get_u32(b, at) | (static_cast<std::uint64_t>(get_u32(b, at + 4)) << 32);
}

std::int32_t get_i32(const std::vector<std::uint8_t>& b, std::size_t at) {
    return static_cast<std::int32_t>(get_u32(b, at));
}

double get_f64(const std::vector<std::uint8_t>& b, std::size_t at) {
    const std::uint64_t bits = get_u64(b, at);
    double v;
    std::memcpy(&v, &bits, 8);
    return v;
}

void put_u16(std::vector<std::uint8_t>& b, std::size_t at, std::uint16_t v) {
    b.at(at) = static_cast<std::uint8_t>(v);
    b.at(at + 1) = static_cast<std::uint8_t>(v >> 8);
}

void put_u32(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) {
    put_u16(b, at, static_cast<std::uint16_t>(v));
    put_u16(b, at + 2, static_cast<std::uint16_t>(v >> 16));
}

void put_u64(std::vector<std::uint8_t>& b, std::size_t at, std::uint64_t v) {
    put_u32(b, at, static_cast<std::uint32_t>(v));
    put_u32(b, at + 4, static_cast<std::uint32_t>(v >> 32));
}

void put_f64(std::vector<std::uint8_t>& b, std::size_t at, double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, 8);
    put_u64(b, at, bits);
}

void write_bytes(const std::string& path, const std::vector<std::uint8_t>& bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
    if (!out) throw std::runtime_error("cannot write fixture " + path);
}

std::vector<std::uint8_t> read_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (!in) throw std::runtime_error("cannot read " + path);
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(in.tellg()));
    in.seekg(0);
    in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    return bytes;
}

TempDir::TempDir() {
    std::string pattern =
        (std::filesystem::temp_directory_path() / "lidar_refine_test_XXXXXX").string();
    if (!::mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
}

TempDir::~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
}

std::vector<std::string> TempDir::entries() const {
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(path_)) {
        names.push_back(entry.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
}

}  // namespace test
}  // namespace lidar_refine
