// algorithm.md 2.6 + D8: interior points in the way of a moved boundary point move with it (gather
// form: each interior point takes the move of its nearest pushing boundary point), the serial
// reference.

#include "core/parallel.hpp"
#include "reference/reference_backend.hpp"

namespace lidar_refine::reference {

void ReferenceBackend::follow_interior(const std::vector<Eigen::Vector3d>& before,
                                       const std::vector<Eigen::Vector3d>& after,
                                       const NeighbourLists& boundary_neighbours,
                                       std::vector<Eigen::Vector3d>& positions_out,
                                       std::vector<std::uint8_t>& followed_out) {
    positions_out.resize(before.size());
    followed_out.assign(before.size(), 0);
    parallel_for_each_point(before.size(), [&](std::size_t q) {
        positions_out[q] = after[q];
        // Rows are sorted by (distance, index): the first pushing point is the nearest.
        for (const std::int32_t* j = boundary_neighbours.begin(q); j != boundary_neighbours.end(q);
             ++j) {
            const auto b = static_cast<std::size_t>(*j);
            const Eigen::Vector3d v = after[b] - before[b];
            const Eigen::Vector3d offset = before[q] - before[b];
            if (offset.squaredNorm() < v.squaredNorm() && v.dot(offset) > 0.0) {
                positions_out[q] = after[q] + v;
                followed_out[q] = 1;
                break;
            }
        }
    });
}

}  // namespace lidar_refine::reference
