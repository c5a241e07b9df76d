#pragma once
/// @file io.hpp
/// Reading and writing point clouds; the format is chosen by file extension:
/// `.las` (LAS 1.0-1.4, point formats 0-10, uncompressed), `.ply` (ascii or binary little
/// endian), `.xyz` / `.txt` (whitespace-separated `x y z [nx ny nz]`).
/// Every writer writes a temporary file beside the target and renames it at the end, so an
/// output is complete or absent.

#include <string>

#include "lidar_refine/point_cloud.hpp"

namespace lidar_refine {

enum class FileFormat { kLas, kPly, kXyz };

/// The format for `path`'s extension (case-insensitive). Throws IoError for `.laz` (compressed
/// LAS is not supported: decompress it first) and for unknown extensions.
FileFormat format_from_path(const std::string& path);

/// Options for writers.
struct WriteOptions {
    bool write_normals = true;  ///< write normals when the cloud has them
    bool write_labels = true;   ///< write per-point labels when the cloud has them
    bool ply_binary = true;     ///< PLY: binary little endian (true) or ascii (false)
    /// LAS: write an input of LAS 1.0-1.2 as LAS 1.4 with the same point format, so normals and
    /// labels fit as extra bytes (LAS 1.3 input with waveform data keeps its version).
    bool las_upgrade_to_1_4 = false;
};

/// Reads any supported format. Throws IoError naming the file and the problem.
PointCloud read_point_cloud(const std::string& path);

/// Writes any supported format (atomically). Throws IoError naming the file and the problem.
void write_point_cloud(const std::string& path, const PointCloud& cloud,
                       const WriteOptions& options = {});

PointCloud read_las(const std::string& path);
void write_las(const std::string& path, const PointCloud& cloud, const WriteOptions& options);
PointCloud read_ply(const std::string& path);
void write_ply(const std::string& path, const PointCloud& cloud, const WriteOptions& options);
PointCloud read_xyz(const std::string& path);
void write_xyz(const std::string& path, const PointCloud& cloud, const WriteOptions& options);

/// Writes `contents` to `path` through a temporary beside it that is renamed at the end, so the
/// file is complete or absent (reports, manifests). Throws IoError naming the file.
void write_file_atomically(const std::string& path, const std::string& contents);

/// Checks that `path` can be written, before the work that produces it: it is not a folder, and
/// its temporary can be created beside it (and is removed again). Throws IoError naming the
/// file.
void check_output_writable(const std::string& path);

/// Deletes the temporaries of every output being written now. Async-signal-safe: a program's
/// SIGINT / SIGTERM / SIGHUP handler calls it so that an interrupted write leaves no
/// `<target>.tmp-<pid>` behind (the command line does). Outputs already renamed into place stay.
void remove_pending_temporaries() noexcept;

/// check_output_writable for a point cloud: also that the extension names a format this
/// library writes. Throws IoError naming the file.
void check_point_cloud_output(const std::string& path);

/// What `lidar-refine info` reports about a file beyond the points themselves.
struct FileSummary {
    std::string format;    ///< e.g. "LAS 1.4, point format 6, 38-byte records"
    std::string crs_kind;  ///< "WKT", "GeoTIFF", or empty when the file carries no CRS
};

/// Summary of the source file behind `cloud` (from its SourceFormat).
FileSummary summarise_source(const PointCloud& cloud);

}  // namespace lidar_refine
