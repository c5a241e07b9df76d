#pragma once
// Per-point colours of `lidar-refine render` for each --colour mode, and the value ranges the
// continuous modes scale by (shared by both panels of a --compare, so colours mean the same).

#include <string>
#include <vector>

#include "lidar_refine/point_cloud.hpp"
#include "render/image.hpp"

namespace lidar_refine::render {

enum class ColourMode { kHeight, kNormal, kLabel, kClassification, kIntensity };

/// The mode named `name` ("height", "normal", "label", "classification", "intensity");
/// false for any other name.
bool colour_mode_from_name(const std::string& name, ColourMode& mode);

/// A value interval [low, high] a ramp spans; low == high when every value is the same.
struct ValueRange {
    double low = 0.0;
    double high = 0.0;
    /// `value`'s place in the range, in [0, 1]; 0.5 for a range of one value.
    double fraction(double value) const;
};

/// The 1st to 99th percentile of `values` (empty: [0, 0]): a few far outliers, such as a bird
/// over a roof, would otherwise squeeze every roof into one colour.
ValueRange robust_range(std::vector<double> values);

/// World heights (z, metres) of every point.
std::vector<double> point_heights(const PointCloud& cloud);

/// LAS intensity of every point (an inserted point has the intensity of the original point it
/// copies). Throws InputError naming `path` when the cloud is not from a LAS file.
std::vector<double> point_intensities(const PointCloud& cloud, const std::string& path);

/// Distance (metres, 3D) from every point of `cloud` to the nearest point of `reference`.
/// `reference` must not be empty.
std::vector<double> nearest_distances(const PointCloud& cloud, const PointCloud& reference);

/// What colour_points needs beyond the cloud.
struct ColourContext {
    ColourMode mode = ColourMode::kHeight;
    ValueRange heights;      ///< kHeight: world z, metres
    ValueRange intensities;  ///< kIntensity
    std::string path;        ///< the cloud's file, for messages
};

/// The colour of every point in `context.mode`. kNormal needs normals (InputError without
/// them); kLabel draws unlabelled points as original interior ones and kClassification draws
/// points without a class as unclassified; kIntensity throws as point_intensities.
std::vector<Rgb> colour_points(const PointCloud& cloud, const ColourContext& context);

/// Colours `distances` on distance_ramp from 0 to `scale` metres (beyond: the top colour).
std::vector<Rgb> colour_distances(const std::vector<double>& distances, double scale);

}  // namespace lidar_refine::render
