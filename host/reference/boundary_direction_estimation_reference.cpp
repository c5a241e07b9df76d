// algorithm.md 2.3 + D7: boundary directions as the principal axis of b and its same-block boundary
// neighbours, the serial reference.

#include <Eigen/Eigenvalues>

#include "core/parallel.hpp"
#include "reference/reference_backend.hpp"

namespace lidar_refine::reference {
namespace {

// Directions are sign-free; fix the sign so equal inputs give equal outputs on any backend.
Eigen::Vector3d canonical_sign(const Eigen::Vector3d& d) {
    for (int axis = 0; axis < 3; ++axis) {
        if (d(axis) != 0.0) return d(axis) < 0.0 ? Eigen::Vector3d(-d) : d;
    }
    return d;
}

Eigen::Vector3d direction_of(const std::vector<Eigen::Vector3d>& positions,
                             const NeighbourLists& neighbours, std::size_t i) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const std::int32_t* j = neighbours.begin(i); j != neighbours.end(i); ++j) {
        mean += positions[static_cast<std::size_t>(*j)];
    }
    const double count = static_cast<double>(neighbours.count(i));
    mean /= count;
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
    for (const std::int32_t* j = neighbours.begin(i); j != neighbours.end(i); ++j) {
        const Eigen::Vector3d d = positions[static_cast<std::size_t>(*j)] - mean;
        covariance += d * d.transpose();
    }
    covariance /= count;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
    // A lone boundary point (or coincident ones) has no line: fall back to the x-axis.
    if (!(solver.eigenvalues()(2) > 1e-30)) return Eigen::Vector3d::UnitX();
    return canonical_sign(solver.eigenvectors().col(2).normalized());
}

}  // namespace

void ReferenceBackend::estimate_boundary_directions(const std::vector<Eigen::Vector3d>& positions,
                                                    const NeighbourLists& neighbours,
                                                    std::vector<Eigen::Vector3d>& directions_out) {
    directions_out.resize(positions.size());
    parallel_for_each_point(positions.size(), [&](std::size_t i) {
        directions_out[i] = neighbours.count(i) == 0 ? Eigen::Vector3d::Zero()
                                                     : direction_of(positions, neighbours, i);
    });
}

}  // namespace lidar_refine::reference
