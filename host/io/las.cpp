// LAS 1.0-1.4 reader and writer (uncompressed, point formats 0-10), written from the ASPRS
// LAS 1.4 R15 specification; Debian ships no LAS library, so the layouts are our own.
//
// Every point's raw record is kept, so a write reproduces each attribute bit-exact and only
// replaces X/Y/Z; header counts, by-return counts and bounds are recomputed. The point block
// is read and written in bulk: disk speed, not per-point calls, bounds the time.

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>

#include "io/atomic_file.hpp"
#include "io/las_bytes.hpp"
#include "io/las_format.hpp"
#include "io/las_stream.hpp"
#include "lidar_refine/error.hpp"
#include "lidar_refine/io.hpp"
#include "lidar_refine/log.hpp"

namespace lidar_refine {
namespace {

using namespace las;

std::string where(const std::string& path) { return "las: '" + path + "': "; }

// NormalX/Y/Z and label are the fields lidar-refine writes; reading them back lets a second
// run start from the first run's normals and labels. Fields of those names that hold something
// else are left to the records and reported.
void read_normals(const LasSourceFormat& source, const SourceRecords& records,
                  const std::string& path, PointCloud& cloud) {
    const ExtraBytesField* fields[3] = {find_field(source.extra_fields, "NormalX"),
                                        find_field(source.extra_fields, "NormalY"),
                                        find_field(source.extra_fields, "NormalZ")};
    for (const auto* f : fields) {
        if (!f || !f->is_scalar()) return;
    }
    std::vector<Eigen::Vector3d> normals(records.count());
    for (std::size_t i = 0; i < normals.size(); ++i) {
        const std::uint8_t* rec = records.record(i);
        for (int a = 0; a < 3; ++a) normals[i][a] = decode_field(*fields[a], rec);
        if (!normals[i].allFinite()) {
            log_warning(where(path) + "NormalX/Y/Z of point " + std::to_string(i) +
                        " are not finite; the file's normals are ignored");
            return;
        }
    }
    cloud.normals = std::move(normals);
}

void read_labels(const LasSourceFormat& source, const SourceRecords& records,
                 const std::string& path, PointCloud& cloud) {
    const ExtraBytesField* field = find_field(source.extra_fields, "label");
    if (!field || field->data_type < 1 || field->data_type > 8) return;  // integer types only
    std::vector<PointLabel> labels(records.count());
    for (std::size_t i = 0; i < labels.size(); ++i) {
        const double v = decode_field(*field, records.record(i));
        if (!(v >= static_cast<int>(PointLabel::kInterior) &&
              v <= static_cast<int>(PointLabel::kInsertedFeature) && v == std::floor(v))) {
            log_warning(where(path) + "field 'label' of point " + std::to_string(i) + " is " +
                        format_number(v) + ", not a lidar-refine label; labels are ignored");
            return;
        }
        labels[i] = static_cast<PointLabel>(static_cast<int>(v));
    }
    cloud.labels = std::move(labels);
}

PointCloud make_cloud(const LasSourceFormat& source, std::shared_ptr<SourceRecords> records,
                      const std::string& path) {
    const LasHeader& h = source.header;
    const std::size_t n = records->count();
    std::vector<Eigen::Vector3d> world(n);
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint8_t* rec = records->record(i);
        world[i] = record_position(h, rec);
    }
    PointCloud cloud = make_point_cloud(std::move(world));
    cloud.classification.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint8_t* rec = records->record(i);
        cloud.classification[i] = record_class(h.point_format, rec);
    }
    read_normals(source, *records, path, cloud);
    read_labels(source, *records, path, cloud);
    cloud.source_index.resize(n);
    for (std::size_t i = 0; i < n; ++i) cloud.source_index[i] = static_cast<std::uint32_t>(i);
    cloud.records = std::move(records);
    return cloud;
}

}  // namespace

PointCloud read_las(const std::string& path) {
    InputFile file(path);
    std::shared_ptr<LasSourceFormat> source = read_source_format(file, path);
    const LasHeader& h = source->header;
    auto records = std::make_shared<SourceRecords>();
    records->record_size = h.record_length;
    records->bytes =
        file.read(h.point_data_offset, static_cast<std::size_t>(h.point_count * h.record_length));
    records->format = source;
    return make_cloud(*source, std::move(records), path);
}

namespace {

// Where each part of the output lands; the waveform start follows the data it points at.
LasPlacement place_output(const LasOutputLayout& layout, std::size_t points) {
    LasPlacement placement;
    placement.vlr_count = static_cast<std::uint32_t>(layout.vlrs.size());
    placement.record_length = static_cast<std::uint16_t>(layout.record_length);
    placement.point_data_offset = layout.header.size() + layout.gap.size();
    for (const auto& vlr : layout.vlrs) placement.point_data_offset += vlr.size();
    const std::uint64_t points_end = placement.point_data_offset + points * layout.record_length;
    placement.evlr_count = static_cast<std::uint32_t>(layout.evlrs.size());
    placement.first_evlr = layout.evlrs.empty() ? 0 : points_end;
    placement.waveform_start = layout.source_waveform_start;
    if (layout.waveform_evlr >= 0) {
        placement.waveform_start = points_end;
        for (int k = 0; k < layout.waveform_evlr; ++k) {
            placement.waveform_start += layout.evlrs[k].size();
        }
    } else if (layout.version_minor == 3 && layout.source_waveform_start != 0 &&
               layout.source_waveform_start >= layout.source_points_end) {
        // LAS 1.3 keeps waveform data after the points, carried in `trailing`.
        placement.waveform_start =
            points_end + (layout.source_waveform_start - layout.source_points_end);
    }
    return placement;
}

void put(std::ofstream& out, const std::vector<std::uint8_t>& bytes) {
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
}

}  // namespace

void write_las(const std::string& path, const PointCloud& cloud, const WriteOptions& options) {
    validate_point_cloud(cloud, "las: '" + path + "'");
    LasOutputLayout layout = plan_output(cloud, options, path);
    const LasPlacement placement = place_output(layout, cloud.size());

    AtomicFile file(path);
    std::ofstream& out = file.stream();
    put(out, layout.header);  // rewritten below once the totals are known
    for (const auto& vlr : layout.vlrs) {
        put(out, vlr.header);
        put(out, vlr.payload);
    }
    put(out, layout.gap);
    constexpr std::size_t kChunk = 65536;
    std::vector<std::uint8_t> block(std::min(cloud.size(), kChunk) * layout.record_length);
    LasTotals totals;
    for (std::size_t begin = 0; begin < cloud.size(); begin += kChunk) {
        const std::size_t end = std::min(cloud.size(), begin + kChunk);
        build_records(layout, cloud, begin, end, block.data(), totals, path);
        out.write(reinterpret_cast<const char*>(block.data()),
                  static_cast<std::streamsize>((end - begin) * layout.record_length));
    }
    for (const auto& evlr : layout.evlrs) {
        put(out, evlr.header);
        put(out, evlr.payload);
    }
    put(out, layout.trailing);
    finish_header(layout.header, layout.version_minor, layout.point_format, layout.scale,
                  layout.offset, totals, placement, path);
    out.seekp(0);
    put(out, layout.header);
    file.commit();
}

}  // namespace lidar_refine
