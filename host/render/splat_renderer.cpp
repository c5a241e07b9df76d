#include "render/splat_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "render/colour_maps.hpp"

namespace lidar_refine::render {
namespace {

constexpr double kAmbient = 0.35;

// The panel's pixels a disc of `radius` around `centre` covers, clipped to the panel.
struct PixelSpan {
    int x0, x1, y0, y1;  // inclusive
};

PixelSpan disc_span(const ScreenPoint& centre, double radius, int width, int height) {
    return {std::max(0, static_cast<int>(std::floor(centre.x - radius))),
            std::min(width - 1, static_cast<int>(std::floor(centre.x + radius))),
            std::max(0, static_cast<int>(std::floor(centre.y - radius))),
            std::min(height - 1, static_cast<int>(std::floor(centre.y + radius)))};
}

}  // namespace

Eigen::Vector3d light_direction() { return Eigen::Vector3d(-0.5, 0.5, std::sqrt(0.5)); }

double lambert_shade(const Eigen::Vector3d& normal, const Eigen::Vector3d& forward) {
    const Eigen::Vector3d facing = normal.dot(forward) > 0.0 ? Eigen::Vector3d(-normal) : normal;
    return kAmbient + (1.0 - kAmbient) * std::max(0.0, facing.dot(light_direction()));
}

void splat_points(const PointCloud& cloud, const std::vector<Rgb>& colours, const Camera& camera,
                  const SplatStyle& style, int panel_x, Image& image) {
    const int width = std::min(camera.panel_width(), image.width() - panel_x);
    const int height = std::min(camera.panel_height(), image.height());
    if (width <= 0 || height <= 0) return;
    std::vector<float> depth(static_cast<std::size_t>(width) * static_cast<std::size_t>(height),
                             std::numeric_limits<float>::infinity());
    const bool shaded = style.shading && cloud.has_normals();
    const bool per_point = style.point_radius_px.size() == cloud.size();
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const double radius = per_point ? style.point_radius_px[i] : style.radius_px;
        const double radius_sq = radius * radius;
        const ScreenPoint p = camera.project(cloud.origin, cloud.positions[i]);
        if (!(p.x >= 0.0 && p.x < width && p.y >= 0.0 && p.y < height)) continue;
        const Rgb colour =
            shaded ? scale_brightness(colours[i], lambert_shade(cloud.normals[i], camera.forward()))
                   : colours[i];
        const float z = static_cast<float>(p.depth);
        const int home_x = static_cast<int>(p.x);
        const int home_y = static_cast<int>(p.y);
        const PixelSpan span = disc_span(p, radius, width, height);
        for (int y = span.y0; y <= span.y1; ++y) {
            const double dy = y + 0.5 - p.y;
            for (int x = span.x0; x <= span.x1; ++x) {
                const double dx = x + 0.5 - p.x;
                if (dx * dx + dy * dy > radius_sq && !(x == home_x && y == home_y)) continue;
                float& nearest = depth[static_cast<std::size_t>(y) * width + x];
                if (!(z < nearest)) continue;
                nearest = z;
                image.set(panel_x + x, y, colour);
            }
        }
    }
}

}  // namespace lidar_refine::render
