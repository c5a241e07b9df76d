// algorithm.md 3.2 on the device (kernels/boundary_upsampling.cl) in colour passes
// (host/opencl/colour_passes.hpp): the boundary points and the ones the pass inserts are visited;
// an inserted point takes the visited point's direction and roof block.
#include <cmath>

#include "core/parallel.hpp"
#include "opencl/colour_passes.hpp"
#include "opencl/opencl_backend.hpp"

namespace lidar_refine::opencl {

PassCounts OpenClBackend::upsample_boundary(PointCloud& cloud,
                                            std::vector<Eigen::Vector3d>& directions,
                                            const GapFillRule& rule) {
    directions.resize(cloud.size(), Eigen::Vector3d::Zero());
    ColourPassStage stage;
    stage.kernel = "boundary_upsampling";
    // A visit reads end points within radius_max, base points at most radius_max / 2 away, the
    // line projector's points within radius_max of those, and the separation test (radius / 2)
    // around the moved point, at most 1.5 radius_max away.
    stage.width = line_pass_width(rule.radius_max, 0.5 * rule.radius);
    stage.nearest_reach = rule.radius_max;
    stage.lines = true;
    stage.label = rule.label;
    stage.progress = rule.progress;
    stage.cap = 2;
    stage.visit.assign(cloud.size(), 0);
    parallel_for_each_point(cloud.size(), [&](std::size_t i) {
        const PointLabel label = cloud.labels[i];
        const bool eligible = label == PointLabel::kBoundary || label == rule.label;
        stage.visit[i] =
            eligible && is_unit_vector(directions[i]) && is_unit_vector(cloud.normals[i]) ? 1 : 0;
    });
    const double sigma_f = rule.radius_max / 2.0;
    stage.arguments = [&](KernelArgs& args) {
        args.value(static_cast<float>(rule.radius))
            .value(static_cast<float>(rule.radius_max))
            .value(static_cast<float>(std::cos(rule.theta_c / 2.0)))
            .value(static_cast<float>(1.0 / (sigma_f * sigma_f)))
            .value(static_cast<float>(1.0 / (1.0 - std::cos(rule.sigma_g))))
            .value(static_cast<std::int32_t>(rule.cap));
    };
    return run_colour_passes(session_, cloud, &directions, stage);
}

}  // namespace lidar_refine::opencl
