// evaluate_scene and metrics_to_json: the paper's Table 1 and 2 errors plus coverage and
// spacing uniformity, computed in world coordinates against the analytic truth.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/parallel.hpp"
#include "lidar_refine/error.hpp"
#include "neighbours/neighbours.hpp"
#include "synth/synth.hpp"

namespace lidar_refine {
namespace {

constexpr std::uint8_t kClassGround = 2;
constexpr std::uint8_t kClassBuilding = 6;
constexpr double kOutsideTolerance = 1e-9;   // metres
constexpr double kMaxCoverageSamples = 4e6;  // keeps coverage of large tiles affordable

struct MeanStd {
    double mean = 0.0;
    double stddev = 0.0;
};

// Population mean and standard deviation, two passes for accuracy.
MeanStd mean_std(const std::vector<double>& values) {
    MeanStd out;
    if (values.empty()) return out;
    double sum = 0.0;
    for (const double v : values) sum += v;
    out.mean = sum / static_cast<double>(values.size());
    double squares = 0.0;
    for (const double v : values) squares += (v - out.mean) * (v - out.mean);
    out.stddev = std::sqrt(squares / static_cast<double>(values.size()));
    return out;
}

// f(i) for every i in [0, n), in parallel; the result does not depend on the thread count.
template <class F>
std::vector<double> map_parallel(std::size_t n, F&& f) {
    std::vector<double> out(n);
    parallel_for_each_point(n, [&](std::size_t i) { out[i] = f(i); });
    return out;
}

// The points the roof rules apply to: class 6 where the cloud has any, else every point.
std::vector<std::size_t> roof_points(const PointCloud& cloud) {
    const auto& classes = cloud.classification;
    const bool any_building =
        std::find(classes.begin(), classes.end(), kClassBuilding) != classes.end();
    std::vector<std::size_t> out;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (!any_building || classes[i] == kClassBuilding) out.push_back(i);
    }
    return out;
}

double uncovered_fraction(const SceneTruth& truth, const PointCloud& cloud, const PointIndex& index,
                          double spacing) {
    // Step spacing / 4, coarsened on tiles so large that the samples would not fit.
    double step = 0.25 * spacing;
    const double coarse_count = static_cast<double>(truth.sample_surface(spacing).size());
    if (coarse_count * 16.0 > kMaxCoverageSamples) {
        step = spacing * std::sqrt(coarse_count / kMaxCoverageSamples);
    }
    const auto samples = truth.sample_surface(step);
    if (samples.empty()) return 0.0;
    if (index.size() == 0) return 1.0;
    const auto far = map_parallel(samples.size(), [&](std::size_t i) {
        thread_local std::vector<Neighbour> nearest;
        index.knn_search(samples[i] - cloud.origin, 1, nearest);
        return nearest.front().distance_sq > spacing * spacing ? 1.0 : 0.0;
    });
    double count = 0.0;
    for (const double v : far) count += v;
    return count / static_cast<double>(samples.size());
}

double spacing_cv(const PointIndex& index) {
    if (index.size() < 2) return 0.0;
    const auto nearest_distance = map_parallel(index.size(), [&](std::size_t i) {
        thread_local std::vector<Neighbour> nearest;
        index.knn_search(index.point(i), 2, nearest);
        // The point itself is one of the two unless duplicates of lower index displace it.
        const Neighbour& other = nearest[0].index == i ? nearest[1] : nearest[0];
        return std::sqrt(other.distance_sq);
    });
    const MeanStd stats = mean_std(nearest_distance);
    return stats.mean > 0.0 ? stats.stddev / stats.mean : 0.0;
}

void append_field(std::string& out, const char* key, double value) {
    char buffer[64];
    if (std::isfinite(value)) {
        std::snprintf(buffer, sizeof buffer, "%.10g", value);
    } else {
        std::snprintf(buffer, sizeof buffer, "null");  // JSON has no NaN or infinity
    }
    out += std::string(out.size() > 1 ? ", " : "") + "\"" + key + "\": " + buffer;
}

void append_field(std::string& out, const char* key, std::size_t value) {
    out += std::string(out.size() > 1 ? ", " : "") + "\"" + key + "\": " + std::to_string(value);
}

}  // namespace

SceneMetrics evaluate_scene(const SceneTruth& truth, const PointCloud& cloud, double spacing) {
    if (!std::isfinite(spacing) || spacing <= 0.0) {
        char buffer[64];
        std::snprintf(buffer, sizeof buffer, "%g", spacing);
        throw InvalidParameter(std::string("eval: spacing ") + buffer +
                               " must be a positive number of metres");
    }
    validate_point_cloud(cloud, "eval");
    SceneMetrics m;
    m.point_count = cloud.size();
    const std::vector<std::size_t> roof = roof_points(cloud);

    std::vector<std::size_t> interior;
    std::vector<std::size_t> boundary;
    for (const std::size_t i : roof) {
        (cloud.has_labels() && is_boundary(cloud.labels[i]) ? boundary : interior).push_back(i);
    }
    m.interior_count = interior.size();
    m.boundary_count = boundary.size();
    const MeanStd surface = mean_std(map_parallel(interior.size(), [&](std::size_t k) {
        return truth.distance_to_surface(cloud.world(interior[k]));
    }));
    m.interior_mean = surface.mean;
    m.interior_stddev = surface.stddev;
    const MeanStd outline = mean_std(map_parallel(boundary.size(), [&](std::size_t k) {
        return truth.distance_to_outline(cloud.world(boundary[k]));
    }));
    m.boundary_mean = outline.mean;
    m.boundary_stddev = outline.stddev;

    const auto outside = map_parallel(roof.size(), [&](std::size_t k) {
        const Eigen::Vector3d w = cloud.world(roof[k]);
        return !truth.inside_footprint(w) && truth.distance_to_outline(w) > kOutsideTolerance ? 1.0
                                                                                              : 0.0;
    });
    double outside_count = 0.0;
    for (const double v : outside) outside_count += v;
    m.outside_fraction = roof.empty() ? 0.0 : outside_count / static_cast<double>(roof.size());

    std::vector<Eigen::Vector3d> roof_positions;
    roof_positions.reserve(roof.size());
    for (const std::size_t i : roof) roof_positions.push_back(cloud.positions[i]);
    const PointIndex index(roof_positions, SearchSpace::k3d);
    m.uncovered_fraction = uncovered_fraction(truth, cloud, index, spacing);
    m.spacing_cv = spacing_cv(index);

    std::vector<std::size_t> ground;
    for (std::size_t i = 0; i < cloud.classification.size(); ++i) {
        if (cloud.classification[i] == kClassGround) ground.push_back(i);
    }
    m.ground_count = ground.size();
    const MeanStd ground_error = mean_std(map_parallel(ground.size(), [&](std::size_t k) {
        return truth.distance_to_ground(cloud.world(ground[k]));
    }));
    m.ground_mean = ground_error.mean;
    m.ground_stddev = ground_error.stddev;
    return m;
}

std::string metrics_to_json(const SceneMetrics& m) {
    std::string out = "{";
    append_field(out, "point_count", m.point_count);
    append_field(out, "interior_count", m.interior_count);
    append_field(out, "boundary_count", m.boundary_count);
    append_field(out, "interior_mean", m.interior_mean);
    append_field(out, "interior_stddev", m.interior_stddev);
    append_field(out, "boundary_mean", m.boundary_mean);
    append_field(out, "boundary_stddev", m.boundary_stddev);
    append_field(out, "uncovered_fraction", m.uncovered_fraction);
    append_field(out, "spacing_cv", m.spacing_cv);
    append_field(out, "outside_fraction", m.outside_fraction);
    append_field(out, "ground_count", m.ground_count);
    append_field(out, "ground_mean", m.ground_mean);
    append_field(out, "ground_stddev", m.ground_stddev);
    return out + "}";
}

OutlineError near_outline_error(const SceneTruth& truth, const std::vector<Eigen::Vector3d>& world,
                                double reach) {
    const std::vector<double> distances = map_parallel(
        world.size(), [&](std::size_t k) { return truth.distance_to_outline(world[k]); });
    OutlineError error;
    double sum = 0.0;
    for (const double d : distances) {
        if (d > reach) continue;
        ++error.count;
        sum += d;
    }
    if (error.count > 0) error.mean = sum / static_cast<double>(error.count);
    return error;
}

double outline_coverage(const SceneTruth& truth, const PointCloud& cloud, double spacing) {
    std::vector<Eigen::Vector3d> labelled;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (i < cloud.labels.size() && is_boundary(cloud.labels[i])) {
            labelled.push_back(cloud.positions[i]);
        }
    }
    const PointIndex all(cloud.positions, SearchSpace::kXy);
    const PointIndex marked(labelled, SearchSpace::kXy);
    std::size_t covered = 0, found = 0;
    std::vector<Neighbour> near;
    for (const Eigen::Vector3d& sample : truth.sample_outline(0.1 * spacing)) {
        const Eigen::Vector3d local = sample - cloud.origin;
        all.radius_search(local, spacing, near);
        if (near.empty()) continue;
        ++covered;
        marked.radius_search(local, spacing, near);
        found += near.empty() ? 0 : 1;
    }
    return covered == 0 ? 0.0 : static_cast<double>(found) / static_cast<double>(covered);
}

}  // namespace lidar_refine
