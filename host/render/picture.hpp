#pragma once
// Lays out the picture of `lidar-refine render`: one panel per cloud, side by side, all seen
// by the same camera fitted to the bounds of every cloud, so a before/after pair lines up.

#include <vector>

#include "lidar_refine/point_cloud.hpp"
#include "render/camera.hpp"
#include "render/image.hpp"
#include "render/local_spacing.hpp"

namespace lidar_refine::render {

/// One cloud to draw and the colour of each of its points.
struct Panel {
    const PointCloud* cloud = nullptr;
    std::vector<Rgb> colours;
    /// Point spacing (metres, estimate_spacing) that sets the disc size; 0 when unknown.
    double spacing = 0.0;
    /// Per point, the local spacing (metres, local_spacings) that sets its own disc size in
    /// place of `spacing`; empty: `spacing` for every point.
    std::vector<double> local_spacing;
};

struct PictureOptions {
    ViewAngles view;
    /// Width of the whole picture, pixels; the panels share it.
    int width = 1024;
    /// Disc diameter, pixels; 0 = from each point's local spacing, or else the panel's spacing
    /// (kSpacingsPerDisc spacings across).
    double point_size_px = 0.0;
    bool shading = true;
    Rgb background{255, 255, 255};
    /// Draws the distance ramp as a bar under the last panel (for --diff).
    bool distance_legend = false;
};

/// A disc is this many point spacings across: a grid needs sqrt(2) to close, aerial scan
/// lines (sqrt(3) s apart) about 1.8.
inline constexpr double kSpacingsPerDisc = 1.8;

/// The tallest panel, pixels, whatever the aspect.
inline constexpr int kMaxPanelHeight = 8192;

/// What draw_picture drew.
struct Picture {
    Image image{1, 1, {}};
    double pixels_per_metre = 0.0;
    std::vector<double> disc_diameter_px;  ///< per panel, at the panel's spacing
};

/// The world bounding box of every point of every cloud. Clouds must not be empty.
WorldBox bounds_of(const std::vector<const PointCloud*>& clouds);

/// Draws `panels` left to right with a gap between them. Every cloud must be non-empty and
/// hold one colour per point.
Picture draw_picture(const std::vector<Panel>& panels, const PictureOptions& options);

}  // namespace lidar_refine::render
