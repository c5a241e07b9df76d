#pragma once
// Normals for the picture: the cloud's own, or estimated with the library's stages when the
// file has none (LAS files rarely carry them).

#include <string>

#include "lidar_refine/point_cloud.hpp"

namespace lidar_refine::render {

/// What estimate_missing_normals did.
enum class NormalSource { kFromFile, kEstimated, kNone };

/// Leaves `cloud`'s normals as they are when it has them; otherwise estimates them as `refine`
/// does: estimate_normals with the default parameters resolved at `spacing` (point_spacing of
/// the cloud), on the serial reference backend. A cloud with no spacing (fewer than two
/// distinct positions) gets no normals (kNone).
NormalSource estimate_missing_normals(PointCloud& cloud, double spacing);

/// The cloud's point spacing (estimate_spacing, metres); 0 when it has none.
double point_spacing(const PointCloud& cloud);

}  // namespace lidar_refine::render
