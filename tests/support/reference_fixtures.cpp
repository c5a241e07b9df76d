#include "support/reference_fixtures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

namespace lidar_refine::testing {

PointCloud grid_cloud(int nx, int ny, double spacing,
                      const std::function<double(double, double)>& z,
                      const std::function<bool(double, double)>& keep) {
    std::vector<Eigen::Vector3d> world;
    for (int j = 0; j < ny; ++j) {
        for (int i = 0; i < nx; ++i) {
            const double x = i * spacing, y = j * spacing;
            if (keep && !keep(x, y)) continue;
            world.emplace_back(x, y, z ? z(x, y) : 0.0);
        }
    }
    PointCloud cloud;
    cloud.positions = std::move(world);
    cloud.original_count = cloud.positions.size();
    return cloud;
}

void add_noise(PointCloud& cloud, double sigma, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0.0, sigma);
    for (auto& p : cloud.positions) {
        const double dx = noise(rng), dy = noise(rng), dz = noise(rng);
        p += Eigen::Vector3d(dx, dy, dz);
    }
}

std::vector<std::size_t> shuffle_points(PointCloud& cloud, std::uint64_t seed) {
    std::vector<std::size_t> perm(cloud.size());
    std::iota(perm.begin(), perm.end(), std::size_t{0});
    std::mt19937_64 rng(seed);
    std::shuffle(perm.begin(), perm.end(), rng);
    auto reorder = [&](auto& values) {
        if (values.empty()) return;
        auto copy = values;
        for (std::size_t i = 0; i < perm.size(); ++i) values[i] = copy[perm[i]];
    };
    reorder(cloud.positions);
    reorder(cloud.normals);
    reorder(cloud.labels);
    reorder(cloud.roof_blocks);
    reorder(cloud.classification);
    reorder(cloud.source_index);
    return perm;
}

double mean_angle_deg(const PointCloud& cloud,
                      const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& truth,
                      const std::vector<std::size_t>& indices) {
    std::vector<std::size_t> all = indices;
    if (all.empty()) {
        all.resize(cloud.size());
        std::iota(all.begin(), all.end(), std::size_t{0});
    }
    double sum = 0.0;
    for (const std::size_t i : all) {
        const double c = std::min(1.0, std::abs(cloud.normals[i].dot(truth(cloud.positions[i]))));
        sum += std::acos(c) * 180.0 / 3.14159265358979323846;
    }
    return all.empty() ? 0.0 : sum / static_cast<double>(all.size());
}

RefineParams resolved_defaults(double s) { return RefineParams{}.resolve(s); }

std::string describe_point(const Eigen::Vector3d& p) {
    char text[96];
    std::snprintf(text, sizeof text, "(%.3f, %.3f, %.3f)", p.x(), p.y(), p.z());
    return text;
}

std::vector<std::size_t> boundary_indices(const PointCloud& cloud) {
    std::vector<std::size_t> out;
    for (std::size_t i = 0; i < cloud.labels.size(); ++i) {
        if (is_boundary(cloud.labels[i])) out.push_back(i);
    }
    return out;
}

}  // namespace lidar_refine::testing
