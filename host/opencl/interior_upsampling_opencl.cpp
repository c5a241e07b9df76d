// algorithm.md 3.1 on the device (kernels/interior_upsampling.cl) in colour passes
// (host/opencl/colour_passes.hpp): the interior points and the ones the pass inserts are visited.
#include <algorithm>
#include <cmath>

#include "core/parallel.hpp"
#include "opencl/colour_passes.hpp"
#include "opencl/opencl_backend.hpp"

namespace lidar_refine::opencl {

PassCounts OpenClBackend::upsample_interior(PointCloud& cloud, const GapFillRule& rule) {
    ColourPassStage stage;
    stage.kernel = "interior_upsampling";
    // Everything a visit reads or writes lies within this of the visited point in x-y: its
    // neighbours (radius_max), the projector's around a base point at most radius away
    // (radius + the projector's reach, which also bounds the projected point's offset) and the
    // separation test around the inserted point (+ min_separation, or the half-diagonal of its
    // cylinder). 1% over, for rounding.
    const double separation_reach = rule.separation_height > 0.0
                                        ? std::hypot(rule.min_separation, rule.separation_height)
                                        : rule.min_separation;
    stage.width =
        1.01 * std::max(rule.radius_max, rule.radius + rule.projector_reach() + separation_reach);
    stage.nearest_reach = rule.radius_max;
    stage.label = rule.label;
    stage.progress = rule.progress;
    stage.cap = rule.cap;
    stage.visit.assign(cloud.size(), 0);
    parallel_for_each_point(cloud.size(), [&](std::size_t i) {
        const PointLabel label = cloud.labels[i];
        const bool eligible = label == PointLabel::kInterior || label == rule.label;
        stage.visit[i] = eligible && is_unit_vector(cloud.normals[i]) ? 1 : 0;
    });
    const double sigma_f = rule.projector_reach() / 2.0;
    stage.arguments = [&](KernelArgs& args) {
        args.value(static_cast<float>(rule.radius))
            .value(static_cast<float>(rule.radius_max))
            .value(static_cast<float>(rule.theta_c))
            .value(static_cast<float>(rule.theta_min))
            .value(static_cast<float>(rule.min_separation))
            .value(static_cast<float>(rule.separation_height))
            .value(static_cast<float>(rule.projector_reach()))
            .value(static_cast<float>(1.0 / (sigma_f * sigma_f)))
            .value(static_cast<float>(1.0 / (1.0 - std::cos(rule.sigma_g))))
            .value(static_cast<std::int32_t>(rule.cap));
    };
    return run_colour_passes(session_, cloud, nullptr, stage);
}

}  // namespace lidar_refine::opencl
