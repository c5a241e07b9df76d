#include "support/upsampling_fixtures.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "lidar_refine/backend.hpp"
#include "neighbours/neighbours.hpp"

namespace lidar_refine::testing {

RefineReport refine_with(PointCloud& cloud, double s, const RefineSteps& steps,
                         const std::function<void(RefineParams&)>& tune, Backend* backend) {
    RefineParams params;
    params.spacing.spacing = s;
    if (tune) tune(params);
    if (backend != nullptr) return refine_point_cloud(cloud, params, *backend, steps);
    return refine_point_cloud(cloud, params, *make_reference_backend(), steps);
}

std::vector<double> nearest_neighbour_distances(const std::vector<Eigen::Vector3d>& points) {
    const PointIndex index(points, SearchSpace::k3d);
    std::vector<double> out;
    out.reserve(points.size());
    std::vector<Neighbour> found;
    for (std::size_t i = 0; i < points.size(); ++i) {
        index.knn_search(points[i], 2, found);
        double d = 0.0;
        for (const Neighbour& nb : found) {
            if (nb.index != i) {
                d = std::sqrt(nb.distance_sq);
                break;
            }
        }
        out.push_back(d);
    }
    return out;
}

double quantile(std::vector<double> values, double q) {
    if (values.empty()) return 0.0;
    std::sort(values.begin(), values.end());
    const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(values.size())));
    return values[std::min(values.size() - 1, rank == 0 ? 0 : rank - 1)];
}

double coefficient_of_variation(const std::vector<double>& values) {
    if (values.empty()) return 0.0;
    const double mean =
        std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
    double squares = 0.0;
    for (const double v : values) squares += (v - mean) * (v - mean);
    return std::sqrt(squares / static_cast<double>(values.size())) / mean;
}

double largest_gap_to(const std::vector<Eigen::Vector3d>& samples,
                      const std::vector<Eigen::Vector3d>& cloud) {
    const PointIndex index(cloud, SearchSpace::k3d);
    std::vector<Neighbour> found;
    double worst = 0.0;
    for (const auto& p : samples) {
        index.knn_search(p, 1, found);
        worst = std::max(worst, std::sqrt(found.front().distance_sq));
    }
    return worst;
}

std::vector<Eigen::Vector3d> positions_between(const PointCloud& cloud, std::size_t from,
                                               std::size_t to) {
    return {cloud.positions.begin() + static_cast<std::ptrdiff_t>(from),
            cloud.positions.begin() + static_cast<std::ptrdiff_t>(to)};
}

std::size_t count_world(const PointCloud& cloud, std::size_t from, std::size_t to,
                        const std::function<bool(const Eigen::Vector3d&)>& keep) {
    std::size_t n = 0;
    for (std::size_t i = from; i < to; ++i) n += keep(cloud.world(i)) ? 1 : 0;
    return n;
}

PointCloud labelled_grid(int nx, int ny, double spacing,
                         const std::function<bool(double, double)>& keep,
                         const std::function<bool(double, double)>& boundary,
                         std::vector<Eigen::Vector3d>& directions) {
    PointCloud cloud;
    directions.clear();
    for (int j = 0; j < ny; ++j) {
        for (int i = 0; i < nx; ++i) {
            const double x = i * spacing, y = j * spacing;
            if (keep && !keep(x, y)) continue;
            const bool on_boundary = boundary(x, y);
            cloud.positions.emplace_back(x, y, 0.0);
            cloud.normals.push_back(Eigen::Vector3d::UnitZ());
            cloud.labels.push_back(on_boundary ? PointLabel::kBoundary : PointLabel::kInterior);
            cloud.roof_blocks.push_back(0);
            directions.push_back(on_boundary ? Eigen::Vector3d(Eigen::Vector3d::UnitX())
                                             : Eigen::Vector3d(Eigen::Vector3d::Zero()));
        }
    }
    cloud.original_count = cloud.size();
    return cloud;
}

}  // namespace lidar_refine::testing
