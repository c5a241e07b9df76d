#include "render/point_colours.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>

#include "io/las_format.hpp"
#include "lidar_refine/error.hpp"
#include "neighbours/neighbours.hpp"
#include "render/colour_maps.hpp"

namespace lidar_refine::render {
namespace {

// LAS point records of every format (0-10) hold the intensity as uint16 at byte 12.
constexpr std::size_t kLasIntensityAt = 12;

double percentile(std::vector<double>& values, double fraction) {
    const auto at =
        static_cast<std::size_t>(std::lround(fraction * static_cast<double>(values.size() - 1)));
    std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(at),
                     values.end());
    return values[at];
}

}  // namespace

bool colour_mode_from_name(const std::string& name, ColourMode& mode) {
    static const std::pair<const char*, ColourMode> kModes[] = {
        {"height", ColourMode::kHeight},
        {"normal", ColourMode::kNormal},
        {"label", ColourMode::kLabel},
        {"classification", ColourMode::kClassification},
        {"intensity", ColourMode::kIntensity}};
    for (const auto& [text, value] : kModes) {
        if (name == text) {
            mode = value;
            return true;
        }
    }
    return false;
}

double ValueRange::fraction(double value) const {
    if (!(high > low)) return 0.5;
    return std::clamp((value - low) / (high - low), 0.0, 1.0);
}

ValueRange robust_range(std::vector<double> values) {
    if (values.empty()) return {};
    const double low = percentile(values, 0.01);
    const double high = percentile(values, 0.99);
    return {low, high};
}

std::vector<double> point_heights(const PointCloud& cloud) {
    std::vector<double> heights(cloud.size());
    for (std::size_t i = 0; i < cloud.size(); ++i) heights[i] = cloud.world(i).z();
    return heights;
}

std::vector<double> point_intensities(const PointCloud& cloud, const std::string& path) {
    const auto* las = cloud.records
                          ? dynamic_cast<const las::LasSourceFormat*>(cloud.records->format.get())
                          : nullptr;
    if (las == nullptr || cloud.source_index.size() != cloud.size() ||
        cloud.records->record_size < kLasIntensityAt + 2) {
        throw InputError("render: " + path +
                         " has no intensity (--colour intensity reads LAS files)");
    }
    std::vector<double> intensities(cloud.size());
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const std::uint8_t* record = cloud.records->record(cloud.source_index[i]);
        intensities[i] = record[kLasIntensityAt] | (record[kLasIntensityAt + 1] << 8);
    }
    return intensities;
}

std::vector<double> nearest_distances(const PointCloud& cloud, const PointCloud& reference) {
    // Both clouds in the reference's frame: their origins may differ.
    const Eigen::Vector3d shift = cloud.origin - reference.origin;
    const PointIndex index(reference.positions, SearchSpace::k3d);
    std::vector<double> distances(cloud.size());
    std::vector<Neighbour> nearest;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        index.knn_search(cloud.positions[i] + shift, 1, nearest);
        distances[i] = nearest.empty() ? 0.0 : std::sqrt(nearest.front().distance_sq);
    }
    return distances;
}

std::vector<Rgb> colour_points(const PointCloud& cloud, const ColourContext& context) {
    std::vector<Rgb> colours(cloud.size());
    switch (context.mode) {
        case ColourMode::kHeight:
            for (std::size_t i = 0; i < cloud.size(); ++i) {
                colours[i] = height_ramp(context.heights.fraction(cloud.world(i).z()));
            }
            break;
        case ColourMode::kNormal:
            if (!cloud.has_normals()) {
                throw InputError("render: " + context.path + " has no normals");
            }
            for (std::size_t i = 0; i < cloud.size(); ++i) {
                colours[i] = normal_colour(cloud.normals[i]);
            }
            break;
        case ColourMode::kLabel:
            for (std::size_t i = 0; i < cloud.size(); ++i) {
                colours[i] =
                    label_colour(cloud.has_labels() ? cloud.labels[i] : PointLabel::kInterior);
            }
            break;
        case ColourMode::kClassification:
            for (std::size_t i = 0; i < cloud.size(); ++i) {
                const bool known = cloud.classification.size() == cloud.size();
                colours[i] = classification_colour(known ? cloud.classification[i] : 1);
            }
            break;
        case ColourMode::kIntensity: {
            const auto intensities = point_intensities(cloud, context.path);
            for (std::size_t i = 0; i < cloud.size(); ++i) {
                colours[i] = grey_ramp(context.intensities.fraction(intensities[i]));
            }
            break;
        }
    }
    return colours;
}

std::vector<Rgb> colour_distances(const std::vector<double>& distances, double scale) {
    std::vector<Rgb> colours(distances.size());
    for (std::size_t i = 0; i < distances.size(); ++i) {
        colours[i] = distance_ramp(scale > 0.0 ? distances[i] / scale : 0.0);
    }
    return colours;
}

}  // namespace lidar_refine::render
