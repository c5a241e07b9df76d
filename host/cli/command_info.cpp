// `lidar-refine info INPUT`: what a user checks before refining a file.
#include <cstdio>
#include <limits>

#include "cli/arguments.hpp"
#include "cli/class_selection.hpp"
#include "cli/commands.hpp"
#include "lidar_refine/error.hpp"
#include "lidar_refine/io.hpp"
#include "lidar_refine/opencl.hpp"
#include "lidar_refine/refine.hpp"

namespace lidar_refine::cli {
namespace {

const char* asprs_class_name(std::size_t code) {
    static const char* const kNames[] = {"created, never classified",
                                         "unclassified",
                                         "ground",
                                         "low vegetation",
                                         "medium vegetation",
                                         "high vegetation",
                                         "building",
                                         "low point (noise)",
                                         "model key-point / reserved",
                                         "water",
                                         "rail",
                                         "road surface",
                                         "overlap / reserved",
                                         "wire guard",
                                         "wire conductor",
                                         "transmission tower",
                                         "wire connector",
                                         "bridge deck",
                                         "high noise"};
    return code < sizeof(kNames) / sizeof(kNames[0]) ? kNames[code] : "user defined";
}

void print_spacing(const char* label, const PointCloud& cloud) {
    const SpacingEstimate estimate = estimate_spacing(cloud, SpacingParams{});
    if (estimate.spacing <= 0.0) {
        std::printf("%-18s undefined (fewer than two distinct points)\n", label);
        return;
    }
    std::printf("%-18s %.4g m (%.4g points/m^2 over %.6g m^2 occupied), %zu duplicates\n", label,
                estimate.spacing, 1.0 / (estimate.spacing * estimate.spacing), estimate.area,
                estimate.duplicates);
}

// Why refine would refuse these points (non-finite or absurd coordinates), or "".
std::string refusal(const PointCloud& cloud, const std::string& path) {
    try {
        validate_point_cloud(cloud, path);
        require_plausible_extent(cloud, path);
    } catch (const InputError& e) {
        return e.what();
    }
    return {};
}

}  // namespace

int run_info(const std::vector<std::string>& args) {
    if (has_help_flag(args)) {
        std::printf(
            "usage: lidar-refine info INPUT\n\nPrints format and version, point format, point "
            "count, bounds, estimated spacing and density, classes present with counts, and "
            "whether a CRS is present.\n");
        return 0;
    }
    const auto positional = parse_arguments(args, {}, "info");
    if (positional.size() != 1) {
        throw UsageError("info: expected INPUT, got " + std::to_string(positional.size()) +
                         " arguments");
    }
    const PointCloud cloud = read_point_cloud(positional[0]);
    const FileSummary summary = summarise_source(cloud);
    std::printf("file               %s\n", positional[0].c_str());
    std::printf("format             %s\n", summary.format.c_str());
    std::printf("points             %zu\n", cloud.size());
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector3d hi = -lo;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        lo = lo.cwiseMin(cloud.world(i));
        hi = hi.cwiseMax(cloud.world(i));
    }
    if (!cloud.empty()) {
        std::printf("bounds x           %.3f .. %.3f (%.3f m)\n", lo.x(), hi.x(), hi.x() - lo.x());
        std::printf("bounds y           %.3f .. %.3f (%.3f m)\n", lo.y(), hi.y(), hi.y() - lo.y());
        std::printf("bounds z           %.3f .. %.3f (%.3f m)\n", lo.z(), hi.z(), hi.z() - lo.z());
    }
    // The file is described as it is; points refine would refuse get no spacing, but the reason.
    const std::string problem = refusal(cloud, positional[0]);
    if (problem.empty()) {
        print_spacing("spacing (all)", cloud);
    } else {
        std::printf("spacing (all)      undefined\nproblem            %s\n", problem.c_str());
    }
    const auto counts = count_classes(cloud);
    if (!cloud.classification.empty()) {
        if (problem.empty() && counts[kBuildingClass] > 0 &&
            counts[kBuildingClass] < cloud.size()) {
            print_spacing("spacing (class 6)",
                          select_points(cloud, select_points_by_class(cloud, {}, false)));
        }
        std::printf("classes\n");
        for (std::size_t c = 0; c < counts.size(); ++c) {
            if (counts[c] > 0) {
                std::printf("  %3zu %-28s %zu\n", c, asprs_class_name(c), counts[c]);
            }
        }
    } else {
        std::printf("classes            none\n");
    }
    std::printf("normals            %s\n", cloud.has_normals() ? "present" : "absent");
    std::printf("crs                %s\n",
                summary.crs_kind.empty() ? "none" : (summary.crs_kind + " record present").c_str());
    return 0;
}

int run_devices(const std::vector<std::string>& args) {
    if (!parse_arguments(args, {}, "devices").empty()) {
        throw UsageError("devices: takes no arguments");
    }
    const auto devices = list_opencl_devices();
    if (devices.empty()) {
        std::printf(
            "no OpenCL device found (install an OpenCL driver, e.g. pocl-opencl-icd for "
            "the CPU)\n");
        return 0;
    }
    for (const auto& device : devices) std::printf("%s\n", device.describe().c_str());
    return 0;
}

}  // namespace lidar_refine::cli
