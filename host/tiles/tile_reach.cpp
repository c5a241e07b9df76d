#include "tiles/tile_reach.hpp"

#include <algorithm>

namespace lidar_refine::tiles {

double pipeline_reach(const RefineParams& p, const RefineSteps& steps) {
    double reach = 0.0;
    if (steps.smooth) {
        // Each Jacobi pass reads its neighbours' previous values: a change travels one radius
        // a pass, normals first (from their estimate), then positions over the smoothed normals.
        reach += p.normals.radius;
        reach += p.normal_smoothing.iterations * p.normal_smoothing.radius;
        reach += p.position_smoothing.iterations * p.position_smoothing.radius;
    }
    // Labels are detected over the (smoothed) positions within max_radius. The boundary passes
    // travel along the boundary, which near a tile's edge runs along it, not into the core: on
    // the scan-line city a halo of 15 r left every core point as the untiled run put it, one of
    // 10 r did not (docs/scaling.md, "Halo"), and this sum is 21 r.
    reach += std::max(p.boundary.max_radius,
                      p.boundary_push.fraction > 0.0 ? p.boundary_push.window : 0.0);
    // An insertion reads end points within gamma_max and lands within gamma_max of them.
    if (steps.upsample || (steps.enhance && p.enhance.enabled))
        reach += 2.0 * p.upsampling.gamma_max;
    return reach;
}

}  // namespace lidar_refine::tiles
