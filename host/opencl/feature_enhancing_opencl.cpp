// algorithm.md 3.3 on the device in colour passes (host/opencl/colour_passes.hpp): the features
// are found first (kernels/feature_detection.cl, every point before anything is inserted), then
// the surface features are filled with their chains (kernels/surface_enhancing.cl), then the
// line features (kernels/line_enhancing.cl), each a colour-pass run of its own, as the
// reference fills the surface queue before the line queue.
#include <algorithm>
#include <cmath>

#include "core/timing.hpp"
#include "opencl/colour_passes.hpp"
#include "opencl/opencl_backend.hpp"

namespace lidar_refine::opencl {
FeatureCounts OpenClBackend::enhance_features(PointCloud& cloud,
                                              std::vector<Eigen::Vector3d>& directions,
                                              double detect_radius, double sigma_g,
                                              const GapFillRule& interior,
                                              const GapFillRule& boundary) {
    const auto start = Clock::now();
    const std::size_t before = cloud.size();
    directions.resize(before, Eigen::Vector3d::Zero());
    const double flatness = kFeatureFlatnessFraction * interior.radius;
    const auto cos_sigma_g = static_cast<float>(std::cos(sigma_g));
    const double sigma_f = interior.radius_max / 2.0;
    const auto inv_sigma_f_sq = static_cast<float>(1.0 / (sigma_f * sigma_f));
    FeatureCounts counts;

    ColourPassStage surface;
    surface.kernel = "surface_enhancing";
    surface.detect_kernel = "feature_detection";
    // A visit fits its model within radius_max, inserts at most 2 radius + radius_max away (the
    // base point, then its projection on a plane through points within radius_max) and tests
    // what it inserted within radius_max of it. 1% over, for rounding.
    surface.width = 1.01 * (2.0 * interior.radius + 2.0 * interior.radius_max);
    surface.nearest_reach = interior.radius_max;
    surface.lines = true;
    surface.roots = true;
    surface.label = interior.label;
    surface.cap = interior.cap;
    surface.room_per_feature = 2;
    surface.progress = interior.progress;
    surface.visit.assign(before, 0);
    surface.detect_arguments = [&](KernelArgs& args) {
        args.value(static_cast<float>(detect_radius))
            .value(static_cast<float>(interior.radius_max))
            .value(static_cast<float>(flatness))
            .value(cos_sigma_g)
            .value(static_cast<float>(interior.theta_c));
    };
    surface.arguments = [&](KernelArgs& args) {
        args.value(static_cast<float>(detect_radius))
            .value(static_cast<float>(interior.radius_max))
            .value(static_cast<float>(flatness))
            .value(cos_sigma_g)
            .value(static_cast<float>(interior.theta_c))
            .value(static_cast<float>(interior.radius))
            .value(static_cast<float>(interior.theta_min))
            .value(static_cast<float>(interior.min_separation))
            .value(inv_sigma_f_sq)
            .value(static_cast<float>(1.0 / (1.0 - std::cos(interior.sigma_g))))
            .value(static_cast<std::int32_t>(interior.cap));
    };
    std::vector<cl_uchar> flags;
    surface.flags_out = &flags;
    surface.detection_seconds_out = &counts.detection_seconds;
    counts.interior = run_colour_passes(session_, cloud, &directions, surface);
    const auto line_start = Clock::now();
    counts.interior_seconds = seconds_between(start, line_start) - counts.detection_seconds;

    ColourPassStage line;
    line.kernel = "line_enhancing";
    // As boundary up-sampling's, and the line test of what it inserted within the detector's
    // radius.
    line.width =
        line_pass_width(boundary.radius_max, std::max(0.5 * boundary.radius, detect_radius));
    line.nearest_reach = boundary.radius_max;
    line.lines = true;
    line.roots = true;
    line.label = boundary.label;
    line.cap = 2;
    line.visit.assign(cloud.size(), 0);
    for (std::size_t i = 0; i < before; ++i) {
        if ((flags[i] & kSlotSurfaceFeature) != 0) ++counts.interior_features;
        if ((flags[i] & kSlotLineFeature) != 0) {
            ++counts.boundary_features;
            line.visit[i] = kSlotVisit;
        }
    }
    line.arguments = [&](KernelArgs& args) {
        args.value(static_cast<float>(detect_radius))
            .value(cos_sigma_g)
            .value(static_cast<float>(boundary.theta_c))
            .value(static_cast<float>(boundary.radius))
            .value(static_cast<float>(boundary.radius_max))
            .value(static_cast<float>(std::cos(boundary.theta_c / 2.0)))
            .value(static_cast<float>(1.0 / (boundary.radius_max * boundary.radius_max / 4.0)))
            .value(static_cast<float>(1.0 / (1.0 - std::cos(boundary.sigma_g))))
            .value(static_cast<std::int32_t>(boundary.cap));
    };
    counts.boundary = run_colour_passes(session_, cloud, &directions, line);
    counts.boundary_seconds = seconds_since(line_start);
    return counts;
}

}  // namespace lidar_refine::opencl
