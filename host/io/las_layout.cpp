// What write_las writes: the output layout (source header and VLRs carried, the tool's
// extra-bytes fields added or overwritten) and the records built from it.

#include <cmath>
#include <cstring>

#include "io/las_bytes.hpp"
#include "io/las_format.hpp"
#include "lidar_refine/error.hpp"
#include "lidar_refine/log.hpp"

namespace lidar_refine {
namespace las {
namespace {

constexpr const char* kNormalNames[3] = {"NormalX", "NormalY", "NormalZ"};
constexpr const char* kNormalDescriptions[3] = {
    "lidar-refine unit normal x", "lidar-refine unit normal y", "lidar-refine unit normal z"};
constexpr const char* kLabelName = "label";
// The descriptor holds 32 characters; the README spells the labels out in full.
constexpr const char* kLabelDescription = "0int 1bnd 2i-int 3i-bnd 4i-feat";
constexpr std::uint8_t kFloat32Type = 9;
constexpr std::uint8_t kUint8Type = 1;
constexpr int kFreshPointFormat = 6;
constexpr double kFreshScale = 0.001;
constexpr std::size_t kMaxRecordLength = 65535;

std::string where(const std::string& path) { return "las: '" + path + "': "; }

// A field the tool wrote before (re-refining its own output) is overwritten in place.
struct ExistingFields {
    std::vector<ExtraBytesField> normals;
    std::optional<ExtraBytesField> label;
    bool normal_name_taken = false;
    bool label_name_taken = false;
};

ExistingFields find_existing(const std::vector<ExtraBytesField>& fields) {
    ExistingFields existing;
    for (const char* name : kNormalNames) {
        const ExtraBytesField* f = find_field(fields, name);
        if (f) existing.normal_name_taken = true;
        if (f && f->is_scalar()) existing.normals.push_back(*f);
    }
    if (existing.normals.size() != 3) existing.normals.clear();
    if (const ExtraBytesField* f = find_field(fields, kLabelName)) {
        existing.label_name_taken = true;
        if (f->is_scalar()) existing.label = *f;
    }
    return existing;
}

ExtraBytesField appended_field(const std::string& name, std::uint8_t type, std::size_t size,
                               std::size_t& record_length) {
    ExtraBytesField field;
    field.name = name;
    field.data_type = type;
    field.offset = record_length;
    field.size = size;
    record_length += size;
    return field;
}

// Adds the tool's fields after every byte of the input's records and describes them in the
// extra-bytes record (created if absent). Undescribed source bytes get type-0 descriptors so
// the new fields' offsets stay right for any reader.
void add_fields(LasOutputLayout& layout, const std::vector<ExtraBytesField>& source_fields,
                bool add_normals, bool add_label, const std::string& path) {
    std::vector<std::uint8_t> descriptors;
    if (add_normals) {
        for (int a = 0; a < 3; ++a) {
            layout.normal_fields.push_back(
                appended_field(kNormalNames[a], kFloat32Type, 4, layout.record_length));
            const auto d = make_descriptor(kNormalNames[a], kFloat32Type, kNormalDescriptions[a]);
            descriptors.insert(descriptors.end(), d.begin(), d.end());
        }
    }
    if (add_label) {
        layout.label_field = appended_field(kLabelName, kUint8Type, 1, layout.record_length);
        const auto d = make_descriptor(kLabelName, kUint8Type, kLabelDescription);
        descriptors.insert(descriptors.end(), d.begin(), d.end());
    }
    if (layout.record_length > kMaxRecordLength) {
        throw IoError(where(path) + "adding normals and labels makes records " +
                      std::to_string(layout.record_length) + " bytes (LAS allows 65535)");
    }
    std::size_t described = point_format_size(layout.point_format);
    for (const auto& f : source_fields) described += f.size;
    const auto filler = make_undocumented_descriptors(layout.source_record_length - described);
    descriptors.insert(descriptors.begin(), filler.begin(), filler.end());

    LasVariableRecord* record = nullptr;
    const int in_vlrs = find_extra_bytes_record(layout.vlrs);
    const int in_evlrs = find_extra_bytes_record(layout.evlrs);
    if (in_vlrs >= 0) record = &layout.vlrs[in_vlrs];
    if (!record && in_evlrs >= 0) record = &layout.evlrs[in_evlrs];
    if (!record) {
        layout.vlrs.push_back(make_extra_bytes_vlr({}));
        record = &layout.vlrs.back();
    }
    record->payload.insert(record->payload.end(), descriptors.begin(), descriptors.end());
    if (!record->is_extended() && record->payload.size() > kMaxRecordLength) {
        throw IoError(where(path) + "the extra-bytes VLR would exceed 65535 bytes");
    }
    record->update_length();
}

// Turns a LAS 1.0-1.3 header into a LAS 1.4 one: the 1.4-only fields (waveform start, EVLRs,
// 64-bit counts) are inserted after the standard block and filled in by finish_header; bytes the
// source kept past its standard header stay past the new one.
void upgrade_to_1_4(LasOutputLayout& layout, int source_minor) {
    const std::size_t old_size = standard_header_size(source_minor);
    const std::size_t new_size = standard_header_size(4);
    std::vector<std::uint8_t> header(layout.header.begin(), layout.header.begin() + old_size);
    header.resize(new_size, 0);
    header.insert(header.end(), layout.header.begin() + old_size, layout.header.end());
    header[kVersionMinorAt] = 4;
    store_u16(&header[kHeaderSizeAt], static_cast<std::uint16_t>(header.size()));
    layout.header = std::move(header);
    layout.version_minor = 4;
}

LasOutputLayout layout_from_source(const LasSourceFormat& source, const PointCloud& cloud,
                                   bool want_normals, bool want_labels, bool upgrade,
                                   const std::string& path) {
    LasOutputLayout layout;
    const LasHeader& h = source.header;
    layout.header = source.header_bytes;
    layout.version_minor = h.version_minor;
    layout.point_format = h.point_format;
    layout.scale = h.scale;
    layout.offset = h.offset;
    layout.records = cloud.records.get();
    layout.source_record_length = h.record_length;
    layout.record_length = h.record_length;
    layout.vlrs = source.vlrs;
    layout.gap = source.gap;
    layout.evlrs = source.evlrs;
    layout.trailing = source.trailing;
    layout.waveform_evlr = source.waveform_evlr;
    layout.source_waveform_start = h.waveform_start;
    layout.source_points_end = h.point_data_offset + h.point_count * h.record_length;
    const bool waveform = h.waveform_start != 0 || !source.trailing.empty();
    if (upgrade && h.version_minor < 4) {
        if (waveform) {
            log_warning(where(path) + "LAS 1." + std::to_string(h.version_minor) +
                        " input with waveform data keeps its version");
        } else {
            upgrade_to_1_4(layout, h.version_minor);
        }
    }

    const ExistingFields existing = find_existing(source.extra_fields);
    if (want_normals) layout.normal_fields = existing.normals;
    if (want_labels) layout.label_field = existing.label;
    bool add_normals = want_normals && existing.normals.empty();
    bool add_label = want_labels && !existing.label;
    if ((add_normals && existing.normal_name_taken) || (add_label && existing.label_name_taken)) {
        log_warning(where(path) + "the input has NormalX/Y/Z or label fields lidar-refine " +
                    "cannot write into; those fields are left unchanged");
        add_normals = add_normals && !existing.normal_name_taken;
        add_label = add_label && !existing.label_name_taken;
    }
    if ((add_normals || add_label) && layout.version_minor < 4) {
        log_warning(where(path) + "normals and labels are not written: extra-bytes fields " +
                    "need LAS 1.4 and the input is LAS 1." + std::to_string(h.version_minor) +
                    " (--las-1.4 upgrades the output)");
        return layout;
    }
    if (add_normals || add_label)
        add_fields(layout, source.extra_fields, add_normals, add_label, path);
    return layout;
}

LasOutputLayout fresh_layout(const PointCloud& cloud, bool want_normals, bool want_labels,
                             const std::string& path) {
    LasOutputLayout layout;
    layout.point_format = kFreshPointFormat;
    layout.scale = Eigen::Vector3d::Constant(kFreshScale);
    layout.offset = cloud.origin;
    layout.header = make_fresh_header(layout.point_format, layout.scale, layout.offset);
    layout.source_record_length = point_format_size(layout.point_format);
    layout.record_length = layout.source_record_length;
    if (want_normals || want_labels) add_fields(layout, {}, want_normals, want_labels, path);
    return layout;
}

std::int32_t quantise(const PointCloud& cloud, const LasOutputLayout& layout, std::size_t i,
                      int axis, const std::string& path) {
    const double world = cloud.origin[axis] + cloud.positions[i][axis];
    const double q = (world - layout.offset[axis]) / layout.scale[axis];
    if (!(q > -2147483648.5 && q < 2147483647.5)) {
        static const char* const kAxis[3] = {"x", "y", "z"};
        throw IoError(where(path) + "point " + std::to_string(i) + ": " + kAxis[axis] + " = " +
                      format_number(world) + " does not fit a 32-bit integer with scale " +
                      format_number(layout.scale[axis]) + " and offset " +
                      format_number(layout.offset[axis]));
    }
    return static_cast<std::int32_t>(std::llround(q));
}

}  // namespace

LasOutputLayout plan_output(const PointCloud& cloud, const WriteOptions& options,
                            const std::string& path) {
    const bool want_normals = options.write_normals && cloud.has_normals();
    const bool want_labels = options.write_labels && cloud.has_labels();
    const LasSourceFormat* source = nullptr;
    if (cloud.records) source = dynamic_cast<const LasSourceFormat*>(cloud.records->format.get());
    if (source) {
        return layout_from_source(*source, cloud, want_normals, want_labels,
                                  options.las_upgrade_to_1_4, path);
    }
    return fresh_layout(cloud, want_normals, want_labels, path);
}

void build_records(const LasOutputLayout& layout, const PointCloud& cloud, std::size_t begin,
                   std::size_t end, std::uint8_t* out, LasTotals& totals, const std::string& path) {
    const bool extended = is_extended_format(layout.point_format);
    const std::size_t length = layout.record_length;
    const std::size_t copied = layout.source_record_length;
    for (std::size_t i = begin; i < end; ++i) {
        std::uint8_t* rec = out + (i - begin) * length;
        if (layout.records) {
            std::memcpy(rec, layout.records->record(cloud.source_index[i]), copied);
            std::memset(rec + copied, 0, length - copied);
        } else {
            std::memset(rec, 0, length);
            rec[14] = 0x11;  // return 1 of 1
            rec[16] = cloud.classification.empty() ? 1 : cloud.classification[i];
        }
        for (int a = 0; a < 3; ++a) {
            const std::int32_t q = quantise(cloud, layout, i, a, path);
            store_i32(rec + 4 * a, q);
            if (totals.count == 0 || q < totals.min[a]) totals.min[a] = q;
            if (totals.count == 0 || q > totals.max[a]) totals.max[a] = q;
        }
        if (cloud.is_inserted(i)) rec[15] |= extended ? 0x01 : 0x20;  // synthetic flag
        if (!layout.normal_fields.empty()) {
            for (int a = 0; a < 3; ++a)
                encode_field(layout.normal_fields[a], cloud.normals[i][a], rec);
        }
        if (layout.label_field) {
            encode_field(*layout.label_field, static_cast<double>(cloud.labels[i]), rec);
        }
        const int return_number = rec[14] & (extended ? 0x0F : 0x07);
        if (return_number >= 1) ++totals.by_return[return_number - 1];
        ++totals.count;
    }
}

}  // namespace las
}  // namespace lidar_refine
