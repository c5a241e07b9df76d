#pragma once
// Private to host/io and the tiles: LAS point records read and written a block at a time, for
// work on files larger than memory (`tile`, `merge`). read_las and write_las hold a whole cloud;
// these hold one block and the parts of the file around the points.

#include <Eigen/Core>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "io/atomic_file.hpp"
#include "io/las_bytes.hpp"
#include "io/las_format.hpp"

namespace lidar_refine {
namespace las {

/// A read-only regular file with positioned bulk reads. Throws IoError naming the file.
class InputFile {
  public:
    explicit InputFile(const std::string& path);
    ~InputFile();
    InputFile(const InputFile&) = delete;
    InputFile& operator=(const InputFile&) = delete;

    std::uint64_t size() const { return size_; }
    void read(std::uint64_t offset, std::size_t count, std::uint8_t* out);
    std::vector<std::uint8_t> read(std::uint64_t offset, std::size_t count);

  private:
    std::string path_;
    std::FILE* file_ = nullptr;
    std::uint64_t size_ = 0;
};

/// Everything of the LAS file but its point records: header, VLRs, EVLRs (or, before LAS 1.4,
/// the bytes after the points) and the extra-bytes fields, checked as read_las checks them.
std::shared_ptr<LasSourceFormat> read_source_format(InputFile& file, const std::string& path);

/// The ASPRS class of a record of `point_format`.
std::uint8_t record_class(int point_format, const std::uint8_t* record);

/// A LAS file's point records in blocks, in file order.
class LasRecordReader {
  public:
    explicit LasRecordReader(const std::string& path);

    const std::string& path() const { return path_; }
    const LasSourceFormat& format() const { return *source_; }
    std::shared_ptr<const LasSourceFormat> shared_format() const { return source_; }
    std::uint64_t point_count() const { return source_->header.point_count; }
    std::size_t record_length() const { return source_->header.record_length; }

    /// Reads the next records, at most `max_records`, into `out` (resized to what was read);
    /// returns how many: 0 at the end.
    std::size_t read(std::size_t max_records, std::vector<std::uint8_t>& out);

  private:
    std::string path_;
    InputFile file_;
    std::shared_ptr<LasSourceFormat> source_;
    std::uint64_t next_ = 0;
};

/// A LAS file written from raw records in the layout of `format` (its header, VLRs and EVLRs
/// copied; counts, by-return counts and bounds recomputed), through a temporary renamed into
/// place by commit(): complete or absent. A format with waveform data inside the file cannot be
/// written this way (the records' waveform offsets would point nowhere): IoError.
class LasRecordWriter {
  public:
    LasRecordWriter(const std::string& path, std::shared_ptr<const LasSourceFormat> format);

    /// Appends `count` records of the format's record length.
    void write(const std::uint8_t* records, std::size_t count);
    std::uint64_t count() const { return totals_.count; }
    /// Writes the EVLRs and the final header, and renames the file into place.
    void commit();

  private:
    std::string path_;
    std::shared_ptr<const LasSourceFormat> format_;
    AtomicFile file_;
    LasTotals totals_;
    std::uint64_t point_data_offset_ = 0;
};

/// The world coordinates of a record under `header`'s scale and offset.
inline Eigen::Vector3d record_position(const LasHeader& header, const std::uint8_t* record) {
    Eigen::Vector3d p;
    for (int a = 0; a < 3; ++a) {
        p[a] = load_i32(record + 4 * a) * header.scale[a] + header.offset[a];
    }
    return p;
}

}  // namespace las
}  // namespace lidar_refine
