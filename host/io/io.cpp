#include "lidar_refine/io.hpp"

#include <algorithm>
#include <cctype>

#include "lidar_refine/error.hpp"

namespace lidar_refine {
namespace {

std::string lower_extension(const std::string& path) {
    const auto slash = path.find_last_of('/');
    const auto dot = path.find_last_of('.');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return {};
    std::string ext = path.substr(dot);
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext;
}

}  // namespace

FileFormat format_from_path(const std::string& path) {
    const std::string ext = lower_extension(path);
    if (ext == ".las") return FileFormat::kLas;
    if (ext == ".ply") return FileFormat::kPly;
    if (ext == ".xyz" || ext == ".txt") return FileFormat::kXyz;
    if (ext == ".laz") {
        throw IoError("io: '" + path +
                      "' is compressed LAS (LAZ), which is not supported here; the Python "
                      "package reads and writes LAZ (pip install ./python, then python -m "
                      "lidar_refine refine IN.laz OUT.laz), or decompress it to .las first (for "
                      "example with laszip or pdal translate)");
    }
    throw IoError("io: '" + path + "' has an unknown extension '" + ext +
                  "' (supported: .las, .ply, .xyz, .txt)");
}

PointCloud read_point_cloud(const std::string& path) {
    switch (format_from_path(path)) {
        case FileFormat::kLas:
            return read_las(path);
        case FileFormat::kPly:
            return read_ply(path);
        case FileFormat::kXyz:
            return read_xyz(path);
    }
    throw IoError("io: unreachable format for '" + path + "'");
}

void write_point_cloud(const std::string& path, const PointCloud& cloud,
                       const WriteOptions& options) {
    switch (format_from_path(path)) {
        case FileFormat::kLas:
            write_las(path, cloud, options);
            return;
        case FileFormat::kPly:
            write_ply(path, cloud, options);
            return;
        case FileFormat::kXyz:
            write_xyz(path, cloud, options);
            return;
    }
}

void check_point_cloud_output(const std::string& path) {
    format_from_path(path);
    check_output_writable(path);
}

FileSummary summarise_source(const PointCloud& cloud) {
    FileSummary summary;
    if (cloud.records && cloud.records->format) {
        summary.format = cloud.records->format->description();
        summary.crs_kind = cloud.records->format->crs_kind();
    } else {
        summary.format = "points without attributes";
    }
    return summary;
}

}  // namespace lidar_refine
