#include "render/picture.hpp"

#include <algorithm>
#include <cstddef>

#include "render/colour_maps.hpp"
#include "render/splat_renderer.hpp"

namespace lidar_refine::render {
namespace {

constexpr int kPanelGap = 8;
constexpr int kLegendHeight = 12;
constexpr int kLegendSpace = kLegendHeight + 8;
// A disc of unknown spacing (a single point) and the largest disc, pixels.
constexpr double kFallbackDiameter = 4.0;
constexpr double kMaxDiameter = 64.0;

double disc_diameter(double spacing, const PictureOptions& options, double scale) {
    if (options.point_size_px > 0.0) return options.point_size_px;
    if (!(spacing > 0.0)) return kFallbackDiameter;
    return std::clamp(kSpacingsPerDisc * spacing * scale, 1.0, kMaxDiameter);
}

SplatStyle splat_style(const Panel& panel, const PictureOptions& options, double scale) {
    SplatStyle style;
    style.radius_px = 0.5 * disc_diameter(panel.spacing, options, scale);
    style.shading = options.shading;
    if (options.point_size_px <= 0.0 && panel.local_spacing.size() == panel.cloud->size()) {
        style.point_radius_px.reserve(panel.local_spacing.size());
        for (double s : panel.local_spacing) {
            style.point_radius_px.push_back(0.5 * disc_diameter(s, options, scale));
        }
    }
    return style;
}

Rgb frame_colour(Rgb background) {
    const int brightness = background.r + background.g + background.b;
    return brightness > 3 * 128 ? Rgb{60, 60, 60} : Rgb{200, 200, 200};
}

}  // namespace

WorldBox bounds_of(const std::vector<const PointCloud*>& clouds) {
    WorldBox box;
    bool first = true;
    for (const PointCloud* cloud : clouds) {
        for (std::size_t i = 0; i < cloud->size(); ++i) {
            const Eigen::Vector3d p = cloud->world(i);
            box.min = first ? p : Eigen::Vector3d(box.min.cwiseMin(p));
            box.max = first ? p : Eigen::Vector3d(box.max.cwiseMax(p));
            first = false;
        }
    }
    return box;
}

Picture draw_picture(const std::vector<Panel>& panels, const PictureOptions& options) {
    std::vector<const PointCloud*> clouds;
    for (const Panel& panel : panels) clouds.push_back(panel.cloud);
    const int count = static_cast<int>(panels.size());
    const int panel_width = std::max(16, (options.width - kPanelGap * (count - 1)) / count);
    const int margin = std::max(4, panel_width / 64);
    // Room for the discs of the outermost points, which reach past the points themselves.
    WorldBox box = bounds_of(clouds);
    double widest_spacing = 0.0;
    for (const Panel& panel : panels) widest_spacing = std::max(widest_spacing, panel.spacing);
    const double reach = 0.5 * kSpacingsPerDisc * kMaxLocalSpacing * widest_spacing;
    box.min.array() -= reach;
    box.max.array() += reach;
    const Camera camera(options.view, box, panel_width, std::min(kMaxPanelHeight, 4 * panel_width),
                        margin);

    const int legend = options.distance_legend ? kLegendSpace : 0;
    Picture picture;
    picture.image = Image(panel_width * count + kPanelGap * (count - 1),
                          camera.panel_height() + legend, options.background);
    picture.pixels_per_metre = camera.scale();
    for (int k = 0; k < count; ++k) {
        const Panel& panel = panels[static_cast<std::size_t>(k)];
        const SplatStyle style = splat_style(panel, options, camera.scale());
        splat_points(*panel.cloud, panel.colours, camera, style, k * (panel_width + kPanelGap),
                     picture.image);
        picture.disc_diameter_px.push_back(2.0 * style.radius_px);
    }
    if (options.distance_legend) {
        const int x = (count - 1) * (panel_width + kPanelGap) + margin;
        draw_colour_bar(picture.image, x, camera.panel_height() + 2, panel_width - 2 * margin,
                        kLegendHeight, distance_ramp, frame_colour(options.background));
    }
    return picture;
}

}  // namespace lidar_refine::render
