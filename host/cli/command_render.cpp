// `lidar-refine render INPUT OUTPUT.png [options]`: a shaded picture of a point cloud (top or
// oblique view, coloured by height, normal, label, class or intensity), or of two clouds side by
// side under one camera, the second optionally coloured by its distance to the first.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "cli/arguments.hpp"
#include "cli/commands.hpp"
#include "lidar_refine/error.hpp"
#include "lidar_refine/io.hpp"
#include "render/local_spacing.hpp"
#include "render/picture.hpp"
#include "render/png_writer.hpp"
#include "render/point_colours.hpp"
#include "render/surface_normals.hpp"

namespace lidar_refine::cli {
namespace {

using render::ColourMode;

constexpr int kMinWidth = 64;
constexpr int kMaxWidth = 8192;
constexpr double kMaxPointSize = 64.0;

struct RenderCommandOptions {
    std::string view = "oblique";
    double azimuth_deg = std::numeric_limits<double>::quiet_NaN();  // NaN: not given
    double elevation_deg = std::numeric_limits<double>::quiet_NaN();
    std::string colour = "height";
    std::string compare_path;
    bool diff = false;
    double diff_max = 0.0;
    int width = 1024;
    double point_size = 0.0;
    std::string background = "white";
    bool no_shading = false;
};

std::vector<OptionSpec> render_option_table(RenderCommandOptions& o) {
    return {
        {"--view",
         {"top|oblique"},
         "top: straight down, north up; oblique (default)",
         store_string(o.view)},
        {"--azimuth",
         {"DEG"},
         "oblique view: compass heading the camera looks toward, degrees clockwise from north "
         "(default 30)",
         store_double(o.azimuth_deg, "--azimuth")},
        {"--elevation",
         {"DEG"},
         "oblique view: camera angle above the horizon, degrees in (0, 90] (default 35)",
         store_double(o.elevation_deg, "--elevation")},
        {"--colour",
         {"MODE"},
         "height (default), normal ((n + 1) / 2 as RGB; normals estimated when the file has "
         "none), label (refine's point labels; none: grey), classification (LAS classes; "
         "none: grey) or intensity (LAS files only)",
         store_string(o.colour)},
        {"--compare",
         {"OTHER"},
         "draw OTHER beside INPUT, same camera (bounds of both), e.g. before/after refine",
         store_string(o.compare_path)},
        {"--diff",
         {},
         "with --compare: colour OTHER by its distance to the nearest INPUT point",
         store_true(o.diff)},
        {"--diff-max",
         {"METRES"},
         "top of the --diff colour scale; 0 (default): the 95th percentile of the distances",
         store_double(o.diff_max, "--diff-max")},
        {"--width",
         {"PIXELS"},
         "width of the whole picture, 64 to 8192 (default 1024); height from the aspect",
         store_int(o.width, "--width")},
        {"--point-size",
         {"PIXELS"},
         "disc diameter, [0, 64]; 0 (default): 1.8 local point spacings (see above)",
         store_double(o.point_size, "--point-size")},
        {"--background",
         {"white|dark"},
         "background colour (default white)",
         store_string(o.background)},
        {"--no-shading",
         {},
         "flat colours: no light term (and no normal estimation for it)",
         store_true(o.no_shading)},
    };
}

const char* kHelpText =
    "usage: lidar-refine render INPUT OUTPUT.png [options]\n\n"
    "Draws INPUT as a shaded picture: every point a disc 1.8 local spacings across (the\n"
    "distance to its 8th neighbour times sqrt(pi / 8), kept within 0.5 to 2 times the\n"
    "cloud's estimate_spacing), the nearest disc winning each pixel, lit from the north-west\n"
    "(Lambert) so that roofs read as 3D. Normals for the light and for --colour normal are\n"
    "the file's own; when it has none they are estimated as refine does (estimate_spacing,\n"
    "estimate_normals). A cloud with fewer than two distinct positions is drawn unshaded,\n"
    "and --colour normal is then an error. The same input gives the same PNG bytes (libpng,\n"
    "fixed settings).\n\n"
    "options:\n";

bool ends_with_png(const std::string& path) {
    if (path.size() < 4) return false;
    std::string tail = path.substr(path.size() - 4);
    std::transform(tail.begin(), tail.end(), tail.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return tail == ".png";
}

// Checks the values before any file is touched; returns the view's angles.
render::ViewAngles check_view(const RenderCommandOptions& o) {
    const bool angles_given = !std::isnan(o.azimuth_deg) || !std::isnan(o.elevation_deg);
    if (o.view == "top") {
        if (angles_given) {
            throw UsageError("render: --azimuth and --elevation apply to --view oblique only");
        }
        return render::top_view();
    }
    if (o.view != "oblique") {
        throw UsageError("render: --view '" + o.view + "' is not one of top, oblique");
    }
    render::ViewAngles angles;
    if (!std::isnan(o.azimuth_deg)) angles.azimuth_deg = o.azimuth_deg;
    if (!std::isnan(o.elevation_deg)) angles.elevation_deg = o.elevation_deg;
    if (!std::isfinite(angles.azimuth_deg)) throw UsageError("render: --azimuth must be finite");
    if (!(angles.elevation_deg > 0.0 && angles.elevation_deg <= 90.0)) {
        throw UsageError("render: --elevation " + std::to_string(angles.elevation_deg) +
                         " is outside (0, 90] degrees");
    }
    return angles;
}

void check_values(const RenderCommandOptions& o) {
    if (o.width < kMinWidth || o.width > kMaxWidth) {
        throw UsageError("render: --width " + std::to_string(o.width) + " is outside [64, 8192]");
    }
    if (!(o.point_size >= 0.0 && o.point_size <= kMaxPointSize)) {
        throw UsageError("render: --point-size must be in [0, 64] pixels");
    }
    if (o.background != "white" && o.background != "dark") {
        throw UsageError("render: --background '" + o.background + "' is not one of white, dark");
    }
    if (o.diff && o.compare_path.empty()) throw UsageError("render: --diff needs --compare OTHER");
    if (!(o.diff_max >= 0.0) || !std::isfinite(o.diff_max)) {
        throw UsageError("render: --diff-max must be 0 or a positive number of metres");
    }
}

// A cloud ready to draw: read, checked, its spacing known and normals estimated when needed.
struct LoadedCloud {
    std::string path;
    PointCloud cloud;
    double spacing = 0.0;
    render::NormalSource normals = render::NormalSource::kNone;
};

LoadedCloud load_cloud(const std::string& path, bool need_normals, bool colour_by_normal) {
    LoadedCloud loaded;
    loaded.path = path;
    loaded.cloud = read_point_cloud(path);
    validate_point_cloud(loaded.cloud, path);
    if (loaded.cloud.empty()) throw InputError("render: " + path + " has no points");
    require_plausible_extent(loaded.cloud, path);
    loaded.spacing = render::point_spacing(loaded.cloud);
    if (need_normals) {
        loaded.normals = render::estimate_missing_normals(loaded.cloud, loaded.spacing);
    } else if (loaded.cloud.has_normals()) {
        loaded.normals = render::NormalSource::kFromFile;
    }
    if (colour_by_normal && loaded.normals == render::NormalSource::kNone) {
        throw InputError("render: " + path +
                         " has no normals, and fewer than two distinct positions to estimate "
                         "them from");
    }
    return loaded;
}

const char* describe(render::NormalSource source) {
    switch (source) {
        case render::NormalSource::kFromFile:
            return "normals from the file";
        case render::NormalSource::kEstimated:
            return "normals estimated";
        case render::NormalSource::kNone:
            break;
    }
    return "no normals";
}

// The value ranges of the continuous modes, over every cloud coloured by `mode` (the first
// `count` of `clouds`) so that both panels agree.
render::ColourContext colour_context(ColourMode mode, const std::vector<LoadedCloud>& clouds,
                                     std::size_t count) {
    render::ColourContext context;
    context.mode = mode;
    std::vector<double> values;
    for (std::size_t k = 0; k < count; ++k) {
        const LoadedCloud& loaded = clouds[k];
        const auto v = mode == ColourMode::kIntensity
                           ? render::point_intensities(loaded.cloud, loaded.path)
                           : render::point_heights(loaded.cloud);
        values.insert(values.end(), v.begin(), v.end());
    }
    if (mode == ColourMode::kIntensity) {
        context.intensities = render::robust_range(std::move(values));
    } else {
        context.heights = render::robust_range(std::move(values));
    }
    return context;
}

// --diff: the second cloud's colours by distance to the first; prints the scale.
std::vector<render::Rgb> diff_colours(const LoadedCloud& before, const LoadedCloud& after,
                                      double diff_max) {
    const auto distances = render::nearest_distances(after.cloud, before.cloud);
    std::vector<double> sorted = distances;
    std::sort(sorted.begin(), sorted.end());
    auto at = [&](double f) {
        return sorted[static_cast<std::size_t>(
            std::lround(f * static_cast<double>(sorted.size() - 1)))];
    };
    const double scale = diff_max > 0.0 ? diff_max : at(0.95);
    std::printf(
        "diff: distance of %s points to the nearest %s point: median %.4g m, 95th percentile "
        "%.4g m, max %.4g m\n"
        "diff: colour bar under the right panel: blue 0 m, pale yellow %.4g m, dark red %.4g m "
        "or more\n",
        after.path.c_str(), before.path.c_str(), at(0.5), at(0.95), sorted.back(), 0.5 * scale,
        scale);
    return render::colour_distances(distances, scale);
}

}  // namespace

int run_render(const std::vector<std::string>& args) {
    RenderCommandOptions options;
    const auto table = render_option_table(options);
    if (has_help_flag(args)) {
        std::printf("%s%s", kHelpText, format_option_help(table).c_str());
        return 0;
    }
    const auto positional = parse_arguments(args, table, "render");
    if (positional.size() != 2) {
        throw UsageError("render: expected INPUT OUTPUT.png, got " +
                         std::to_string(positional.size()) + " arguments");
    }
    render::PictureOptions picture_options;
    picture_options.view = check_view(options);
    check_values(options);
    ColourMode mode = ColourMode::kHeight;
    if (!render::colour_mode_from_name(options.colour, mode)) {
        throw UsageError("render: --colour '" + options.colour +
                         "' is not one of height, normal, label, classification, intensity");
    }
    const std::string& output = positional[1];
    if (!ends_with_png(output))
        throw UsageError("render: OUTPUT '" + output + "' must end in .png");
    check_output_writable(output);

    const bool by_normal = mode == ColourMode::kNormal;
    const bool need_normals = by_normal || !options.no_shading;
    std::vector<LoadedCloud> clouds;
    clouds.push_back(load_cloud(positional[0], need_normals, by_normal));
    if (!options.compare_path.empty()) {
        // Under --diff the second cloud's colour is the distance, so only the light needs
        // its normals.
        clouds.push_back(load_cloud(options.compare_path, need_normals && !options.diff,
                                    by_normal && !options.diff));
    }
    const render::ColourContext shared =
        colour_context(mode, clouds, options.diff ? 1 : clouds.size());
    std::vector<render::Panel> panels;
    for (std::size_t k = 0; k < clouds.size(); ++k) {
        render::ColourContext context = shared;
        context.path = clouds[k].path;
        render::Panel panel;
        panel.cloud = &clouds[k].cloud;
        panel.spacing = clouds[k].spacing;
        if (options.point_size <= 0.0) {
            panel.local_spacing = render::local_spacings(clouds[k].cloud, clouds[k].spacing);
        }
        panel.colours = (options.diff && k == 1)
                            ? diff_colours(clouds[0], clouds[1], options.diff_max)
                            : render::colour_points(clouds[k].cloud, context);
        panels.push_back(std::move(panel));
    }

    picture_options.width = options.width;
    picture_options.point_size_px = options.point_size;
    picture_options.shading = !options.no_shading;
    picture_options.background =
        options.background == "dark" ? render::Rgb{24, 24, 28} : render::Rgb{255, 255, 255};
    picture_options.distance_legend = options.diff;
    const render::Picture picture = render::draw_picture(panels, picture_options);
    render::write_png(output, picture.image);

    for (std::size_t k = 0; k < clouds.size(); ++k) {
        std::printf("render: %s: %zu points, spacing %.3g m, %s, discs %.1f px at that spacing\n",
                    clouds[k].path.c_str(), clouds[k].cloud.size(), clouds[k].spacing,
                    describe(clouds[k].normals), picture.disc_diameter_px[k]);
    }
    std::printf("render: wrote %s (%d x %d pixels, %.3g pixels per metre)\n", output.c_str(),
                picture.image.width(), picture.image.height(), picture.pixels_per_metre);
    return 0;
}

}  // namespace lidar_refine::cli
