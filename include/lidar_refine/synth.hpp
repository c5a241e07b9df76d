#pragma once
/// @file synth.hpp
/// Synthetic building scenes with analytic ground truth, and the metrics that score a cloud
/// against that truth (`lidar-refine synth` and `lidar-refine eval`).

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "lidar_refine/point_cloud.hpp"

namespace lidar_refine {

/// How sample positions are laid out in x-y.
enum class Sampling {
    kGrid,       ///< regular square grid
    kJitter,     ///< grid, each sample displaced uniformly within its cell
    kRandom,     ///< uniform random (Poisson)
    kScanlines,  ///< aerial pattern: along-track spacing 3x finer than across-track
};

/// Options shared by `synth` and `eval` (eval regenerates the truth from the same options).
struct SceneOptions {
    double density = 0.0;  ///< points per m^2 on the roofs; 0 = the scene's own default
    Sampling sampling = Sampling::kGrid;
    double noise_sigma = 0.0;  ///< std-dev of isotropic Gaussian noise, metres; < 0 = scene default
    std::uint64_t seed = 1;
    double keep_fraction = 1.0;         ///< random subsample kept, in (0, 1]
    int holes = 0;                      ///< extra random circular holes cut into the roofs
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< added to every world coordinate
    /// Scenes that scale (the tile) grow their area to give about this many points; 0 = default.
    std::size_t target_points = 0;
    /// Throws InvalidParameter naming the field when a value is out of range.
    void validate() const;
};

/// The analytic truth of a scene, in world coordinates (offset applied).
class SceneTruth {
public:
    virtual ~SceneTruth() = default;
    /// Distance from a world point to the nearest true roof surface, metres.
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
};

/// A generated scene: the cloud (local frame, D1) and its truth.
struct SyntheticScene {
    std::string name;
    PointCloud cloud;
    std::shared_ptr<const SceneTruth> truth;
    double nominal_spacing = 0.0;  ///< metres, the spacing the sampler aimed for
};

/// Names accepted by make_scene, with a one-line description each.
std::vector<std::pair<std::string, std::string>> scene_catalogue();

/// Generates a scene by name; throws InvalidParameter for an unknown name (listing the valid
/// ones) or bad options. Deterministic for a given (name, options).
SyntheticScene make_scene(const std::string& name, const SceneOptions& options);

/// Scores of a cloud against a scene's truth (SPEC / issue: the paper's Table 1 and 2 metrics).
struct SceneMetrics {
    std::size_t point_count = 0;
    std::size_t interior_count = 0;
    std::size_t boundary_count = 0;
    double interior_mean = 0.0;    ///< mean distance of interior points to the surface, metres
    double interior_stddev = 0.0;  ///< standard deviation of that distance
    double boundary_mean = 0.0;    ///< mean x-y distance of boundary-labelled points to outline
    double boundary_stddev = 0.0;
    double uncovered_fraction = 0.0;  ///< true surface farther than `spacing` from any point
    double spacing_cv = 0.0;          ///< coefficient of variation of nearest-neighbour spacing
    double outside_fraction = 0.0;    ///< points outside the true footprint
};

/// Evaluates `cloud` against `truth`; `spacing` (metres) is the coverage threshold. Points
/// without labels count as interior.
SceneMetrics evaluate_scene(const SceneTruth& truth, const PointCloud& cloud, double spacing);

/// The metrics as one JSON object.
std::string metrics_to_json(const SceneMetrics& metrics);

}  // namespace lidar_refine
