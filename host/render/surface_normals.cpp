#include "render/surface_normals.hpp"

#include <memory>

#include "lidar_refine/backend.hpp"
#include "lidar_refine/params.hpp"
#include "lidar_refine/stages.hpp"

namespace lidar_refine::render {

double point_spacing(const PointCloud& cloud) {
    return estimate_spacing(cloud, SpacingParams{}).spacing;
}

NormalSource estimate_missing_normals(PointCloud& cloud, double spacing) {
    if (cloud.has_normals()) return NormalSource::kFromFile;
    if (!(spacing > 0.0)) return NormalSource::kNone;
    const RefineParams params = RefineParams{}.resolve(spacing);
    auto backend = make_reference_backend();
    estimate_normals(cloud, params.normals, *backend);
    return NormalSource::kEstimated;
}

}  // namespace lidar_refine::render
