#pragma once
/// @file point_cloud.hpp
/// The point cloud model every stage reads and writes.
///
/// Positions live in a local frame (docs/algorithm.md D1): `origin` (metres, in the file's
/// coordinate system) was subtracted on load and is added back on write, so UTM-size coordinates
/// never reach float32. Points [0, original_count) are the file's points in input order; inserted
/// points follow.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace lidar_refine {

/// Per-point label (written as the PLY property `label` and a LAS 1.4 extra-bytes field). The
/// values are a file format: host/core/point_cloud.cpp checks them against the kernels'
/// LR_LABEL_* constants (kernels/shared_types.h).
enum class PointLabel : std::uint8_t {
    kInterior = 0,
    kBoundary = 1,
    kInsertedInterior = 2,
    kInsertedBoundary = 3,
    kInsertedFeature = 4,
};

/// Whether a label marks a boundary point (original or inserted).
inline bool is_boundary(PointLabel label) {
    return label == PointLabel::kBoundary || label == PointLabel::kInsertedBoundary;
}

/// Format-specific description of the source file (LAS header and VLRs, PLY property layout),
/// kept so that a writer of the same format can reproduce every attribute. Defined by host/io.
class SourceFormat {
  public:
    virtual ~SourceFormat() = default;
    /// Short human-readable description, e.g. "LAS 1.4, point format 6".
    virtual std::string description() const = 0;
    /// Kind of coordinate reference system record the file carries: "WKT", "GeoTIFF" or "".
    virtual std::string crs_kind() const { return {}; }
};

/// The raw per-point records of the source file, one per original point, so that attributes
/// (intensity, GPS time, colour, extra bytes, PLY properties, ...) round-trip bit-exact.
struct SourceRecords {
    std::shared_ptr<const SourceFormat> format;
    std::size_t record_size = 0;      ///< bytes per record
    std::vector<std::uint8_t> bytes;  ///< record_size * count()

    std::size_t count() const { return record_size == 0 ? 0 : bytes.size() / record_size; }
    const std::uint8_t* record(std::size_t i) const { return bytes.data() + i * record_size; }
};

/// A point cloud in a local frame with optional normals, labels, roof blocks and attributes.
struct PointCloud {
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< local frame origin, metres
    std::vector<Eigen::Vector3d> positions;            ///< local frame, metres
    std::vector<Eigen::Vector3d> normals;              ///< unit length; empty when unknown
    std::vector<PointLabel> labels;                    ///< empty until boundary detection
    std::vector<std::int32_t> roof_blocks;             ///< roof-block ids; empty until computed
    std::vector<std::uint8_t> classification;          ///< ASPRS class per point; empty if none
    /// Per point: the record in `records` whose attributes it carries (itself for an original
    /// point, the nearest original point for an inserted one). Empty when `records` is null.
    std::vector<std::uint32_t> source_index;
    std::shared_ptr<const SourceRecords> records;
    std::size_t original_count = 0;  ///< points [0, original_count) come from the file

    std::size_t size() const { return positions.size(); }
    bool empty() const { return positions.empty(); }
    bool has_normals() const { return !normals.empty(); }
    bool has_labels() const { return !labels.empty(); }
    bool is_inserted(std::size_t i) const { return i >= original_count; }
    /// Position in the file's coordinate system, metres.
    Eigen::Vector3d world(std::size_t i) const { return origin + positions[i]; }
};

/// docs/algorithm.md D1: the centre of the x-y-z bounding box, rounded to whole metres.
Eigen::Vector3d choose_local_origin(const std::vector<Eigen::Vector3d>& world_positions);

/// Builds a cloud of original points from world coordinates, shifting them to a local frame.
PointCloud make_point_cloud(std::vector<Eigen::Vector3d> world_positions);

/// Checks that the per-point arrays agree in size and that every position and normal is
/// finite. Throws InputError naming the first offending point.
void validate_point_cloud(const PointCloud& cloud, const std::string& context);

/// Checks that the points span at most 10,000 km along each axis: finite but absurd coordinates
/// (a LAS scale of 1e300, values near 1e308) would overflow the spacing and every distance.
/// Throws InputError naming the span, prefixed by `context` (the file's path where there is
/// one). refine_point_cloud checks it; the command line checks it naming the input file.
void require_plausible_extent(const PointCloud& cloud, const std::string& context);

/// Appends an inserted point: position (local frame), unit normal, label, and the index of the
/// original point whose attributes it copies (the nearest one).
void append_inserted_point(PointCloud& cloud, const Eigen::Vector3d& position,
                           const Eigen::Vector3d& normal, PointLabel label,
                           std::size_t nearest_original);

/// The sub-cloud of the original points `indices` (in that order), sharing the attribute
/// records; its source_index refers to the records of `full`.
PointCloud select_points(const PointCloud& full, const std::vector<std::uint32_t>& indices);

/// Puts a refined sub-cloud back: `full` with the positions, normals and labels of the points
/// `indices` replaced by those of `refined`'s original points, followed by `refined`'s inserted
/// points. Points not selected keep their input values and get the label kInterior.
PointCloud merge_refined(const PointCloud& full, const std::vector<std::uint32_t>& indices,
                         const PointCloud& refined);

}  // namespace lidar_refine
