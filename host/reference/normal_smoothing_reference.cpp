// algorithm.md 2.1: bilateral normal smoothing (paper Eq. 4 with X_i = n_i), the serial reference.

#include "core/parallel.hpp"
#include "reference/bilateral.hpp"
#include "reference/reference_backend.hpp"

namespace lidar_refine::reference {

void ReferenceBackend::smooth_normals(const std::vector<Eigen::Vector3d>& positions,
                                      const std::vector<Eigen::Vector3d>& normals_in,
                                      const NeighbourLists& neighbours,
                                      const NormalSmoothingParams& params,
                                      std::vector<Eigen::Vector3d>& normals_out) {
    const InfluenceWeight g(degrees_to_radians(params.sigma_g_deg));
    normals_out.resize(positions.size());
    parallel_for_each_point(positions.size(), [&](std::size_t i) {
        const Eigen::Vector3d& n_p = normals_in[i];
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        for (const std::int32_t* j = neighbours.begin(i); j != neighbours.end(i); ++j) {
            const auto k = static_cast<std::size_t>(*j);
            // Normals are sign-free here: a neighbour pointing away counts flipped.
            const double cosine = n_p.dot(normals_in[k]);
            const Eigen::Vector3d n_i =
                cosine < 0.0 ? Eigen::Vector3d(-normals_in[k]) : normals_in[k];
            const double w = spatial_weight((positions[k] - positions[i]).norm(), params.sigma_f) *
                             g(1.0 - std::abs(cosine));
            sum += w * n_i;
        }
        // The sum includes p itself (D6) with weight 1, so it is never zero for a unit n_p
        // unless neighbours cancel it exactly; keep n_p then.
        const Eigen::Vector3d n = normalised_or_zero(sum);
        normals_out[i] = n.squaredNorm() > 0.0 ? n : n_p;
    });
}

}  // namespace lidar_refine::reference
