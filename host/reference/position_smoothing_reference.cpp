// algorithm.md 2.2: bilateral position smoothing along the normal, the serial reference.

#include "core/parallel.hpp"
#include "reference/bilateral.hpp"
#include "reference/reference_backend.hpp"

namespace lidar_refine::reference {

void ReferenceBackend::smooth_positions(const std::vector<Eigen::Vector3d>& positions_in,
                                        const std::vector<Eigen::Vector3d>& normals,
                                        const NeighbourLists& neighbours,
                                        const PositionSmoothingParams& params,
                                        std::vector<Eigen::Vector3d>& positions_out) {
    const InfluenceWeight g(degrees_to_radians(params.sigma_g_deg));
    positions_out.resize(positions_in.size());
    parallel_for_each_point(positions_in.size(), [&](std::size_t i) {
        const Eigen::Vector3d& p = positions_in[i];
        const Eigen::Vector3d& n_p = normals[i];
        // Prediction from p_i: the projection of p onto the plane through p_i with normal
        // n_i, X_i = p + <p_i - p, n_i> n_i; only its offset along n_p is used.
        double weighted_offset = 0.0;
        double weight_sum = 0.0;
        for (const std::int32_t* j = neighbours.begin(i); j != neighbours.end(i); ++j) {
            const auto k = static_cast<std::size_t>(*j);
            const Eigen::Vector3d d = positions_in[k] - p;
            const Eigen::Vector3d& n_i = normals[k];
            const double w =
                spatial_weight(d.norm(), params.sigma_f) * g(1.0 - std::abs(n_p.dot(n_i)));
            const Eigen::Vector3d prediction_offset = d.dot(n_i) * n_i;
            weighted_offset += w * prediction_offset.dot(n_p);
            weight_sum += w;
        }
        positions_out[i] =
            weight_sum > 0.0 ? Eigen::Vector3d(p + (weighted_offset / weight_sum) * n_p) : p;
    });
}

}  // namespace lidar_refine::reference
