// Scene catalogue and make_scene: roofs are laid out in scene coordinates, holes cut, each
// roof sampled, then subsampling, noise and the offset are applied in that order.
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

#include "core/constants.hpp"
#include "lidar_refine/error.hpp"
#include "synth/roof_shapes.hpp"
#include "synth/sampling.hpp"
#include "synth/scene_truth.hpp"
#include "synth/synth.hpp"
#include "synth/tile.hpp"

namespace lidar_refine {
namespace {

using synth::Roof;

constexpr double kDefaultDensity = 4.0;  // points per m^2: spacing 0.5 m
constexpr double kMaxDensity = 1e4;
constexpr int kMaxHoles = 1000;
constexpr double kMaxPoints = 5e7;  // cap of target_points
constexpr double kPitchDegrees = 30.0;
constexpr std::uint8_t kClassBuilding = 6;

std::string format_number(double v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%g", v);
    return buffer;
}

// What a scene is made of: its roofs, whether the noise default is the paper's 1% of the
// bounding-box diagonal ("noise 1%" in the descriptions), and whether its density varies.
struct SceneRecipe {
    const char* name;
    const char* description;
    std::function<std::vector<Roof>()> roofs;  // empty for the tile
    bool paper_noise = false;
    bool graded = false;
};

std::vector<Roof> two_blocks() {
    // The wedge's eave (x = 16, z = 10) lies right above the flat block's edge (x = 16, z = 6).
    return {synth::make_flat_roof(synth::rectangle({0.0, 0.0}, {16.0, 12.0}), 6.0),
            synth::make_gable_roof({16.0, 0.0}, {28.0, 12.0}, 10.0, kPitchDegrees, false)};
}

std::vector<Roof> square_hole() {
    Roof roof = synth::make_flat_roof(synth::rectangle({0.0, 0.0}, {20.0, 20.0}), 10.0);
    roof.holes.push_back(synth::Circle{{10.0, 10.0}, 5.0});
    return {roof};
}

// A flat roof over a 72-gon of radius 9 m: a curved outline (5 degrees per vertex).
std::vector<Roof> round_roof() {
    constexpr int kVertices = 72;
    std::vector<Eigen::Vector2d> outline;
    for (int k = 0; k < kVertices; ++k) {
        const double t = 2.0 * kPi * k / kVertices;
        outline.emplace_back(9.0 * std::cos(t), 9.0 * std::sin(t));
    }
    return {synth::make_flat_roof(std::move(outline), 12.0)};
}

std::vector<Roof> nonuniform_plane() {
    Roof roof = synth::make_flat_roof(synth::rectangle({0.0, 0.0}, {30.0, 20.0}), 10.0);
    roof.holes.push_back(synth::Circle{{15.0, 10.0}, 4.0});
    return {roof};
}

const std::vector<SceneRecipe>& recipes() {
    static const std::vector<SceneRecipe> table = {
        {"two-blocks",
         "flat block (z 6 m), wedge with its eave (z 10 m) above the block's edge; noise 1%; "
         "Fig. 3",
         two_blocks, true, false},
        {"square-hole", "flat 20 x 20 m roof, central circular hole of radius 5 m; Fig. 9, Table 1",
         square_hole, false, false},
        {"wedge",
         "62 x 62 m wedge (30 deg), 125 x 125 = 15,625 samples; noise 1%; Fig. 10, Table 2",
         [] {
             return std::vector<Roof>{
                 synth::make_gable_roof({0.0, 0.0}, {62.0, 62.0}, 10.0, kPitchDegrees, false)};
         },
         true, false},
        {"nonuniform-plane",
         "flat 30 x 20 m region, hole of radius 4 m, density 4x higher east than west; Fig. 8",
         nonuniform_plane, false, true},
        {"gable", "20 x 12 m gable roof, 30 deg, ridge along x at 13.46 m, eaves at 10 m",
         [] {
             return std::vector<Roof>{
                 synth::make_gable_roof({0.0, 0.0}, {20.0, 12.0}, 10.0, kPitchDegrees, true)};
         },
         false, false},
        {"plane", "flat 20 x 20 m roof at z 10 m",
         [] {
             return std::vector<Roof>{
                 synth::make_flat_roof(synth::rectangle({0.0, 0.0}, {20.0, 20.0}), 10.0)};
         },
         false, false},
        {"hip", "24 x 14 m hip roof, 30 deg, eaves at 10 m",
         [] {
             return std::vector<Roof>{
                 synth::make_hip_roof({0.0, 0.0}, {24.0, 14.0}, 10.0, kPitchDegrees)};
         },
         false, false},
        {"l-shape",
         "flat L-shaped roof at 8 m (24 x 18 m less a 10 x 8 m corner) beside a flat block at 11 m "
         "(a 3 m step)",
         [] {
             return std::vector<Roof>{
                 synth::make_l_roof({0.0, 0.0}, {24.0, 18.0}, {10.0, 8.0}, 8.0),
                 synth::make_flat_roof(synth::rectangle({24.0, 0.0}, {32.0, 10.0}), 11.0)};
         },
         false, false},
        {"round", "flat roof at 12 m over a circle of radius 9 m (a 72-gon): a curved outline",
         round_roof, false, false},
        {"tile", "ground + buildings (flat, gable, hip, L, two-level); ~100,000 points by default",
         nullptr, false, false},
    };
    return table;
}

const SceneRecipe& find_recipe(const std::string& name) {
    for (const auto& recipe : recipes()) {
        if (name == recipe.name) return recipe;
    }
    std::string valid;
    for (const auto& recipe : recipes()) {
        valid += std::string(valid.empty() ? "" : ", ") + recipe.name;
    }
    throw InvalidParameter("synth: unknown scene '" + name + "' (valid: " + valid + ")");
}

// Samples each roof with its own pattern through its bounding-box corners, so that straight
// outline edges carry samples.
void sample_roofs(const std::vector<Roof>& roofs, double spacing,
                  const synth::SamplePattern& pattern, bool graded, synth::Rng& rng,
                  std::vector<Eigen::Vector3d>& points) {
    for (const auto& roof : roofs) {
        const auto samples =
            graded ? synth::sample_rectangle_graded(roof.lo(), roof.hi(), spacing, pattern, rng)
                   : synth::sample_rectangle(roof.lo(), roof.hi(), spacing, pattern, rng);
        for (const auto& p : samples) {
            if (synth::roof_contains(roof, p)) {
                points.emplace_back(p.x(), p.y(), synth::roof_height(roof, p));
            }
        }
    }
}

double bbox_diagonal(const std::vector<Roof>& roofs) {
    const auto box = synth::RoofSceneTruth(roofs).bounding_box();
    return (box.second - box.first).norm();
}

}  // namespace

SceneOptions aerial_scan_options(std::uint64_t seed, double scan_degrees) {
    SceneOptions options;
    options.density = 25.0;
    options.sampling = Sampling::kScanlines;
    options.scanline_degrees = scan_degrees;
    options.noise_sigma = 0.25 / std::sqrt(options.density);
    options.holes = 2;
    options.seed = seed;
    return options;
}

void SceneOptions::validate() const {
    if (!std::isfinite(density) || density < 0.0 || density > kMaxDensity) {
        throw InvalidParameter("synth: density " + format_number(density) +
                               " is out of range (0 for the scene default, or (0, 10000] "
                               "points per m^2)");
    }
    if (sampling != Sampling::kGrid && sampling != Sampling::kJitter &&
        sampling != Sampling::kRandom && sampling != Sampling::kScanlines) {
        throw InvalidParameter("synth: sampling " + std::to_string(static_cast<int>(sampling)) +
                               " is not a mode");
    }
    if (!(scanline_degrees > 0.0 && scanline_degrees < 90.0)) {
        throw InvalidParameter("synth: scanline_degrees " + format_number(scanline_degrees) +
                               " is out of range (0, 90)");
    }
    if (!std::isfinite(noise_sigma)) {
        throw InvalidParameter("synth: noise_sigma " + format_number(noise_sigma) +
                               " is not finite (metres; < 0 for the scene default)");
    }
    if (!(keep_fraction > 0.0 && keep_fraction <= 1.0)) {
        throw InvalidParameter("synth: keep_fraction " + format_number(keep_fraction) +
                               " is out of range (0, 1]");
    }
    if (holes < 0 || holes > kMaxHoles) {
        throw InvalidParameter("synth: holes " + std::to_string(holes) +
                               " is out of range [0, 1000]");
    }
    if (static_cast<double>(target_points) > kMaxPoints) {
        throw InvalidParameter("synth: target_points " + std::to_string(target_points) +
                               " exceeds 50000000");
    }
    if (!offset.allFinite()) {
        throw InvalidParameter("synth: offset (" + format_number(offset.x()) + ", " +
                               format_number(offset.y()) + ", " + format_number(offset.z()) +
                               ") is not finite");
    }
}

std::vector<std::pair<std::string, std::string>> scene_catalogue() {
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto& recipe : recipes()) out.emplace_back(recipe.name, recipe.description);
    return out;
}

SyntheticScene make_scene(const std::string& name, const SceneOptions& options) {
    options.validate();
    const SceneRecipe& recipe = find_recipe(name);
    const double density = options.density > 0.0 ? options.density : kDefaultDensity;
    const double spacing = 1.0 / std::sqrt(density);

    std::vector<Roof> roofs;
    std::optional<synth::Ground> ground;
    std::vector<Eigen::Vector3d> points;
    std::vector<std::uint8_t> classes;
    synth::Rng holes_rng(options.seed, synth::kStreamHoles);
    synth::Rng sampling_rng(options.seed, synth::kStreamSampling);
    const synth::SamplePattern pattern{options.sampling, options.scanline_degrees};
    if (recipe.roofs) {
        roofs = recipe.roofs();
        synth::cut_random_holes(roofs, options.holes, spacing, holes_rng, name);
        sample_roofs(roofs, spacing, pattern, recipe.graded, sampling_rng, points);
        classes.assign(points.size(), kClassBuilding);
    } else {
        synth::Rng layout_rng(options.seed, synth::kStreamLayout);
        const std::size_t target =
            options.target_points > 0 ? options.target_points : synth::kDefaultTilePoints;
        synth::TileLayout layout = synth::make_tile_layout(density, target, layout_rng);
        synth::cut_random_holes(layout.roofs, options.holes, spacing, holes_rng, name);
        synth::sample_tile(layout, spacing, pattern, sampling_rng, points, classes);
        roofs = std::move(layout.roofs);
        ground = layout.ground;
    }

    synth::Rng keep_rng(options.seed, synth::kStreamKeep);
    const auto kept = synth::keep_subset(points.size(), options.keep_fraction, keep_rng);
    if (kept.size() < points.size()) {
        for (std::size_t k = 0; k < kept.size(); ++k) {
            points[k] = points[kept[k]];
            classes[k] = classes[kept[k]];
        }
        points.resize(kept.size());
        classes.resize(kept.size());
    }

    double sigma = options.noise_sigma;
    if (sigma < 0.0) sigma = recipe.paper_noise ? 0.01 * bbox_diagonal(roofs) : 0.0;
    synth::Rng noise_rng(options.seed, synth::kStreamNoise);
    synth::add_noise(points, sigma, noise_rng);

    for (auto& p : points) p += options.offset;
    for (auto& roof : roofs) synth::translate_roof(roof, options.offset);
    if (ground) {
        ground->lo += options.offset.head<2>();
        ground->hi += options.offset.head<2>();
        ground->z += options.offset.z();
    }

    SyntheticScene scene;
    scene.name = name;
    scene.cloud = make_point_cloud(std::move(points));
    scene.cloud.classification = std::move(classes);
    scene.truth = std::make_shared<synth::RoofSceneTruth>(std::move(roofs), ground);
    scene.nominal_spacing = spacing;
    return scene;
}

}  // namespace lidar_refine
