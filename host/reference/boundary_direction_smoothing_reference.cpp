// algorithm.md 2.4: boundary direction smoothing in an x-y part (all blocks) and a z part (own
// block), the serial reference.

#include <cmath>

#include "core/parallel.hpp"
#include "reference/bilateral.hpp"
#include "reference/reference_backend.hpp"

namespace lidar_refine::reference {
namespace {

// x-y part: predictions xy(d_i) aligned with xy(d_b), f on x-y distance, g on the difference of
// the normalised x-y directions.
Eigen::Vector2d smooth_xy(const std::vector<Eigen::Vector3d>& positions,
                          const std::vector<Eigen::Vector3d>& directions,
                          const NeighbourLists& neighbours, double sigma_f,
                          const InfluenceWeight& g, std::size_t b) {
    const Eigen::Vector2d xy_b = directions[b].head<2>();
    const Eigen::Vector2d t_b = normalised_or_zero(xy_b);
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    double weight_sum = 0.0;
    for (const std::int32_t* j = neighbours.begin(b); j != neighbours.end(b); ++j) {
        const auto i = static_cast<std::size_t>(*j);
        Eigen::Vector2d xy_i = directions[i].head<2>();
        if (xy_i.dot(xy_b) < 0.0) xy_i = -xy_i;
        const double distance = (positions[i] - positions[b]).head<2>().norm();
        const double w = spatial_weight(distance, sigma_f) *
                         g(1.0 - std::abs(t_b.dot(normalised_or_zero(xy_i))));
        sum += w * xy_i;
        weight_sum += w;
    }
    return weight_sum > 0.0 ? Eigen::Vector2d(sum / weight_sum) : xy_b;
}

// z part: predictions z(d_i) aligned with d_b in 3D, f on |z_b - z_i|, g on the 3D difference.
double smooth_z(const std::vector<Eigen::Vector3d>& positions,
                const std::vector<Eigen::Vector3d>& directions, const NeighbourLists& neighbours,
                double sigma_f, const InfluenceWeight& g, std::size_t b) {
    const Eigen::Vector3d& d_b = directions[b];
    double sum = 0.0;
    double weight_sum = 0.0;
    for (const std::int32_t* j = neighbours.begin(b); j != neighbours.end(b); ++j) {
        const auto i = static_cast<std::size_t>(*j);
        const double cosine = d_b.dot(directions[i]);
        const double z_i = cosine < 0.0 ? -directions[i].z() : directions[i].z();
        const double w = spatial_weight(std::abs(positions[i].z() - positions[b].z()), sigma_f) *
                         g(1.0 - std::abs(cosine));
        sum += w * z_i;
        weight_sum += w;
    }
    return weight_sum > 0.0 ? sum / weight_sum : d_b.z();
}

}  // namespace

void ReferenceBackend::smooth_boundary_directions(const std::vector<Eigen::Vector3d>& positions,
                                                  const std::vector<Eigen::Vector3d>& directions_in,
                                                  const NeighbourLists& xy_neighbours,
                                                  const NeighbourLists& block_neighbours,
                                                  const BoundaryDirectionSmoothingParams& params,
                                                  std::vector<Eigen::Vector3d>& directions_out) {
    const InfluenceWeight g(degrees_to_radians(params.sigma_g_deg));
    directions_out.resize(positions.size());
    parallel_for_each_point(positions.size(), [&](std::size_t b) {
        if (xy_neighbours.count(b) == 0) {
            directions_out[b] = directions_in[b];
            return;
        }
        const Eigen::Vector2d xy =
            smooth_xy(positions, directions_in, xy_neighbours, params.sigma_f, g, b);
        const double z = smooth_z(positions, directions_in, block_neighbours, params.sigma_f, g, b);
        const Eigen::Vector3d d = normalised_or_zero(Eigen::Vector3d(xy.x(), xy.y(), z));
        directions_out[b] = d.squaredNorm() > 0.0 ? d : directions_in[b];
    });
}

}  // namespace lidar_refine::reference
