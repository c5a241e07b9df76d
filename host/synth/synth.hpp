#pragma once
/// @file synth.hpp
/// Synthetic building scenes with analytic ground truth, and the metrics that score a cloud
/// against that truth (`lidar-refine synth` and `lidar-refine eval`).

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "lidar_refine/point_cloud.hpp"

namespace lidar_refine {

/// How sample positions are laid out in x-y (s = nominal spacing = 1 / sqrt(density)).
enum class Sampling {
    /// square lattice through the corners of each roof's bounding box (of the whole tile for
    /// the tile), its step adjusted to fit, so that straight edges carry samples
    kGrid,
    /// that lattice, each sample moved uniformly within its cell
    kJitter,
    /// uniform random, as many samples as the lattice has
    kRandom,
    /// aerial pattern: lines SceneOptions::scanline_degrees (default 7) off the x axis, sqrt(3)
    /// s apart, samples s / sqrt(3)
    /// apart along each line (random phase per line); density stays 1 / s^2
    kScanlines,
};

/// Options shared by `synth` and `eval` (eval regenerates the truth from the same options).
/// A scene is built as: roofs laid out, `holes` cut, sampled, `keep_fraction` subsampled,
/// noise added, then shifted by `offset`. Each step draws from its own random stream
/// (std::mt19937_64 with hand-written distributions), so the same options give the same cloud
/// on every standard library, and changing one option does not reshuffle the others.
struct SceneOptions {
    /// Points per m^2 of x-y footprint; 0 = the default 4 (spacing 0.5 m). Range (0, 1e4].
    double density = 0.0;
    Sampling sampling = Sampling::kGrid;
    /// Angle of the scan lines off the x axis, degrees in (0, 90); kScanlines only.
    double scanline_degrees = 7.0;
    /// Std-dev of isotropic 3D Gaussian noise, metres. < 0 = the scene's default: 1% of the
    /// truth's bounding-box diagonal for "wedge" and "two-blocks" (as in the paper), else 0.
    double noise_sigma = 0.0;
    std::uint64_t seed = 1;
    double keep_fraction = 1.0;  ///< exactly round(keep * n) points kept at random, in (0, 1]
    /// Random circular holes (radius s to 3 s, at least s clear of the outline and of each
    /// other) cut into the roofs, in [0, 1000]; the truth knows them.
    int holes = 0;
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< added to every world coordinate
    /// The tile grows its area to give about this many points (at most 5e7; 0 = 100,000);
    /// other scenes ignore it.
    std::size_t target_points = 0;
    /// Throws InvalidParameter naming the field when a value is out of range.
    void validate() const;
};

/// The analytic truth of a scene, in world coordinates (offset applied). Roofs are planar
/// faces over x-y polygons minus circular holes; the outline is every roof's outer polygon and
/// hole circles (a ridge is not an outline; edges shared by two blocks are).
class SceneTruth {
  public:
    virtual ~SceneTruth() = default;
    /// Distance from a world point to the nearest true roof surface (closed faces, borders
    /// included), metres.
    virtual double distance_to_surface(const Eigen::Vector3d& world) const = 0;
    /// x-y distance from a world point to the nearest true outline (outer and inner), metres.
    virtual double distance_to_outline(const Eigen::Vector3d& world) const = 0;
    /// Whether the x-y position lies inside the true footprint (roofs, not holes).
    virtual bool inside_footprint(const Eigen::Vector3d& world) const = 0;
    /// True unit surface normal at the surface point nearest `world`.
    virtual Eigen::Vector3d surface_normal(const Eigen::Vector3d& world) const = 0;
    /// Dense samples of the true surface (world), for coverage; `step` metres apart or finer.
    virtual std::vector<Eigen::Vector3d> sample_surface(double step) const = 0;
    /// Dense samples of the true outline (world), `step` metres apart or finer.
    virtual std::vector<Eigen::Vector3d> sample_outline(double step) const = 0;
    /// x-y distance from a world point to the nearest true feature line, metres: a crease
    /// (ridge, hip or valley: the edge between two faces of one roof) or a step (an outline
    /// edge shared by two roofs); infinity for scenes without either.
    virtual double distance_to_feature(const Eigen::Vector3d& world) const {
        (void)world;
        return std::numeric_limits<double>::infinity();
    }
    /// Distance from a world point to the true ground (scenes with ground: the tile), metres;
    /// infinity for scenes without ground.
    virtual double distance_to_ground(const Eigen::Vector3d& world) const {
        (void)world;
        return std::numeric_limits<double>::infinity();
    }
};

/// A generated scene: the cloud (local frame, D1) and its truth.
struct SyntheticScene {
    std::string name;
    PointCloud cloud;
    std::shared_ptr<const SceneTruth> truth;
    double nominal_spacing = 0.0;  ///< metres, the spacing the sampler aimed for
};

/// The aerial setting the quality measurements use (docs/results.md, "Boundary error near the
/// true outline"): scan lines `scan_degrees` off x at 25 points/m^2 (s = 0.2 m), Gaussian noise
/// 0.25 s, two occlusion holes, the given seed.
SceneOptions aerial_scan_options(std::uint64_t seed, double scan_degrees = 7.0);

/// Names accepted by make_scene, with a one-line description each (sizes and defaults):
/// two-blocks, square-hole, wedge, nonuniform-plane, gable, plane, hip, l-shape, round, tile.
std::vector<std::pair<std::string, std::string>> scene_catalogue();

/// Generates a scene by name; throws InvalidParameter for an unknown name (listing the valid
/// ones), bad options, or holes that do not fit. Deterministic for a given (name, options).
/// The cloud has positions in a local frame (algorithm.md D1) and classification (6 roof, 2
/// ground); normals, labels and roof blocks are left empty for the algorithm to compute.
SyntheticScene make_scene(const std::string& name, const SceneOptions& options);

/// Scores of a cloud against a scene's truth (the paper's Table 1 and 2 errors, plus coverage
/// and spacing uniformity). Standard deviations are population ones.
struct SceneMetrics {
    std::size_t point_count = 0;
    std::size_t interior_count = 0;
    std::size_t boundary_count = 0;
    double interior_mean = 0.0;    ///< mean distance of interior points to the surface, metres
    double interior_stddev = 0.0;  ///< standard deviation of that distance
    double boundary_mean = 0.0;    ///< mean x-y distance of boundary-labelled points to outline
    double boundary_stddev = 0.0;
    /// Fraction of true surface samples (spacing / 4 apart) with no point within `spacing` (3D).
    double uncovered_fraction = 0.0;
    /// Std-dev / mean of each point's distance to its nearest other point (duplicates: 0).
    double spacing_cv = 0.0;
    /// Fraction of points outside the true footprint by more than 1e-9 m in x-y.
    double outside_fraction = 0.0;
    std::size_t ground_count = 0;  ///< points of class 2 (ground), scored against the ground
    double ground_mean = 0.0;      ///< mean distance of ground points to the true ground
    double ground_stddev = 0.0;
};

/// Evaluates `cloud` against `truth` in world coordinates (cloud.origin + positions);
/// `spacing` (metres, > 0) is the coverage threshold. The roof rules (interior, boundary,
/// outside, coverage, spacing) apply to the points of class 6 when the cloud has any (the tile:
/// roofs only), else to every point; interior points are those not labelled boundary (all of
/// them when unlabelled), boundary points those labelled kBoundary or kInsertedBoundary. Points
/// of class 2 are scored against the ground. Coverage samples are coarsened beyond spacing / 4
/// only where more than 4 million would be needed (tiles of millions of points). Uses all
/// cores; the result does not depend on the thread count. Throws InvalidParameter for a bad
/// spacing and InputError for a malformed cloud.
SceneMetrics evaluate_scene(const SceneTruth& truth, const PointCloud& cloud, double spacing);

/// The near-outline boundary error: of `world` positions (metres, the scene's frame), those
/// within `reach` metres (x-y) of the true outline, and their mean x-y distance to it.
struct OutlineError {
    std::size_t count = 0;  ///< positions within reach
    double mean = 0.0;      ///< their mean x-y distance to the outline, metres; 0 when none
};
OutlineError near_outline_error(const SceneTruth& truth, const std::vector<Eigen::Vector3d>& world,
                                double reach);

/// The share of the true outline that boundary detection found: of the outline samples (every
/// 0.1 `spacing`) with any point of `cloud` within `spacing` in x-y, the fraction with a point
/// labelled boundary (kBoundary or kInsertedBoundary) within `spacing` in x-y. 0 when no sample
/// is near the cloud.
double outline_coverage(const SceneTruth& truth, const PointCloud& cloud, double spacing);

/// The metrics as one JSON object on one line: every field in declaration order, counts as
/// integers, other numbers with 10 significant digits, null for a non-finite value.
std::string metrics_to_json(const SceneMetrics& metrics);

}  // namespace lidar_refine
