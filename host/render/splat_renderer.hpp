#pragma once
// Draws a point cloud into one panel of a picture: every point a screen-aligned disc, nearest
// point wins per pixel (a depth buffer), lit by a fixed light so that surfaces read as 3D.

#include <Eigen/Core>
#include <vector>

#include "lidar_refine/point_cloud.hpp"
#include "render/camera.hpp"
#include "render/image.hpp"

namespace lidar_refine::render {

/// Toward the light (unit, world): from the north-west, 45 degrees up, as on a shaded relief
/// map, so that slopes facing north-west are bright and the rest darker.
Eigen::Vector3d light_direction();

/// Brightness of a surface with unit `normal` seen along `forward`: ambient 0.35 plus 0.65 of
/// the Lambert term. The normal is first turned toward the camera, since a PCA normal's sign
/// is arbitrary and a surface the camera sees faces it.
double lambert_shade(const Eigen::Vector3d& normal, const Eigen::Vector3d& forward);

struct SplatStyle {
    /// Disc radius, pixels; a disc always covers the pixel its point falls in.
    double radius_px = 1.0;
    /// Per point, the disc radius in pixels, in place of radius_px; empty: radius_px for all.
    std::vector<double> point_radius_px;
    /// Light the colours with lambert_shade (needs the cloud's normals; ignored without them).
    bool shading = true;
};

/// Draws `cloud` (colour i for point i) through `camera` into the panel of `image` whose left
/// edge is column `panel_x`, over what is there. Points are drawn in index order and a pixel
/// takes a point only when it is strictly nearer than the one there, so the picture does not
/// depend on anything but the input.
void splat_points(const PointCloud& cloud, const std::vector<Rgb>& colours, const Camera& camera,
                  const SplatStyle& style, int panel_x, Image& image);

}  // namespace lidar_refine::render
