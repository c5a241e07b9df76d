#pragma once
// LAS files built byte by byte for the LAS tests, with their own copy of the layouts (an
// independent statement of the specification, so a shared mistake cannot hide), and a
// temporary folder that cleans up after itself.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace lidar_refine {
namespace test {

/// Bytes of a record of point format 0-10 before any extra bytes.
std::size_t las_format_size(int format);

/// A random record of `format` that a careful writer could have produced: return number in
/// 1..number of returns, scan angle in range, GPS time in [0, 1e6) s, everything else random.
/// X/Y/Z are uniform in [-coordinate_range, coordinate_range].
std::vector<std::uint8_t> random_las_record(int format, std::size_t record_length,
                                            std::mt19937& rng, std::int32_t coordinate_range);

/// A 192-byte extra-bytes descriptor.
std::vector<std::uint8_t> extra_bytes_descriptor(const std::string& name, std::uint8_t data_type,
                                                 std::uint8_t options,
                                                 const std::string& description, double scale = 1.0,
                                                 double offset = 0.0);

/// Assembles a LAS file whose header counts, by-return counts and bounds agree with its
/// records, the way a correct writer lays it out (VLRs, gap, points, EVLRs).
class LasFileBuilder {
  public:
    /// `record_length` 0 means the format's own size.
    LasFileBuilder(int minor, int format, std::size_t record_length = 0);

    void set_scale(const Eigen::Vector3d& scale) { scale_ = scale; }
    void set_offset(const Eigen::Vector3d& offset) { offset_ = offset; }
    /// Bytes past the standard header (header size grows by their count).
    void set_header_padding(std::vector<std::uint8_t> bytes) { padding_ = std::move(bytes); }
    /// Bytes between the last VLR and the point data.
    void set_gap(std::vector<std::uint8_t> bytes) { gap_ = std::move(bytes); }
    void add_vlr(const std::string& user_id, std::uint16_t record_id,
                 std::vector<std::uint8_t> payload, const std::string& description = "vlr");
    void add_evlr(const std::string& user_id, std::uint16_t record_id,
                  std::vector<std::uint8_t> payload, const std::string& description = "evlr");
    void add_record(std::vector<std::uint8_t> record) { records_.push_back(std::move(record)); }
    void add_random_records(std::size_t count, std::uint32_t seed,
                            std::int32_t coordinate_range = 100000000);

    int minor() const { return minor_; }
    int format() const { return format_; }
    std::size_t record_length() const { return record_length_; }
    std::size_t header_size() const;
    std::vector<std::uint8_t>& record(std::size_t i) { return records_[i]; }
    std::size_t record_count() const { return records_.size(); }
    const Eigen::Vector3d& scale() const { return scale_; }
    const Eigen::Vector3d& offset() const { return offset_; }

    /// The whole file.
    std::vector<std::uint8_t> bytes() const;
    /// Writes bytes() to `path`.
    void write(const std::string& path) const;

  private:
    std::vector<std::uint8_t> header(std::uint64_t point_data_offset,
                                     std::uint64_t first_evlr) const;

    int minor_;
    int format_;
    std::size_t record_length_;
    Eigen::Vector3d scale_{0.01, 0.01, 0.001};
    Eigen::Vector3d offset_{500000.0, 4000000.0, 0.0};
    std::vector<std::uint8_t> padding_;
    std::vector<std::uint8_t> gap_;
    std::vector<std::vector<std::uint8_t>> vlrs_;
    std::vector<std::vector<std::uint8_t>> evlrs_;
    std::vector<std::vector<std::uint8_t>> records_;
};

// Little-endian field access into a file image.
std::uint16_t get_u16(const std::vector<std::uint8_t>& bytes, std::size_t at);
std::uint32_t get_u32(const std::vector<std::uint8_t>& bytes, std::size_t at);
std::uint64_t get_u64(const std::vector<std::uint8_t>& bytes, std::size_t at);
std::int32_t get_i32(const std::vector<std::uint8_t>& bytes, std::size_t at);
double get_f64(const std::vector<std::uint8_t>& bytes, std::size_t at);
void put_u16(std::vector<std::uint8_t>& bytes, std::size_t at, std::uint16_t value);
void put_u32(std::vector<std::uint8_t>& bytes, std::size_t at, std::uint32_t value);
void put_u64(std::vector<std::uint8_t>& bytes, std::size_t at, std::uint64_t value);
void put_f64(std::vector<std::uint8_t>& bytes, std::size_t at, double value);

void write_bytes(const std::string& path, const std::vector<std::uint8_t>& bytes);
std::vector<std::uint8_t> read_bytes(const std::string& path);

/// A fresh folder under the system temporary directory, removed with its content.
class TempDir {
  public:
    TempDir();
    ~TempDir();
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;

    std::string file(const std::string& name) const { return path_ + "/" + name; }
    const std::string& path() const { return path_; }
    /// Names of the entries in the folder, sorted.
    std::vector<std::string> entries() const;

  private:
    std::string path_;
};

}  // namespace test
}  // namespace lidar_refine
