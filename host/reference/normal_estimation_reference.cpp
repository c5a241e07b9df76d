// algorithm.md D3: PCA normals, the serial reference.

#include <Eigen/Eigenvalues>
#include <algorithm>

#include "core/parallel.hpp"
#include "reference/reference_backend.hpp"

namespace lidar_refine::reference {
namespace {

// Orients n so that n_z >= 0; a horizontal n gets its first non-zero x-y component positive,
// so the result never depends on the eigen-solver's sign.
Eigen::Vector3d orient_up(Eigen::Vector3d n) {
    const bool flip =
        n.z() < 0.0 || (n.z() == 0.0 && (n.x() < 0.0 || (n.x() == 0.0 && n.y() < 0.0)));
    return flip ? Eigen::Vector3d(-n) : n;
}

// The unit vector perpendicular to direction d that is closest to +z (+x for a vertical d).
Eigen::Vector3d perpendicular_towards_up(const Eigen::Vector3d& d) {
    Eigen::Vector3d n = Eigen::Vector3d::UnitZ() - d.z() * d;
    if (n.norm() < 1e-9) n = Eigen::Vector3d::UnitX() - d.x() * d;
    return n.normalized();
}

// PCA of a point and its neighbours: centroid, unit normal (degenerate cases as documented in
// backend.hpp) and the mean squared residual to that plane (the smallest eigenvalue).
struct LocalPlane {
    Eigen::Vector3d centroid;
    Eigen::Vector3d normal;
    double residual;
};

LocalPlane fit_plane(const std::vector<Eigen::Vector3d>& positions,
                     const NeighbourLists& neighbours, std::size_t i) {
    // Centre first, then accumulate: coincident points give an exactly zero covariance.
    Eigen::Vector3d mean = positions[i];
    for (const std::int32_t* j = neighbours.begin(i); j != neighbours.end(i); ++j) {
        mean += positions[static_cast<std::size_t>(*j)];
    }
    const double count = static_cast<double>(neighbours.count(i) + 1);
    mean /= count;
    Eigen::Matrix3d covariance = (positions[i] - mean) * (positions[i] - mean).transpose();
    for (const std::int32_t* j = neighbours.begin(i); j != neighbours.end(i); ++j) {
        const Eigen::Vector3d d = positions[static_cast<std::size_t>(*j)] - mean;
        covariance += d * d.transpose();
    }
    covariance /= count;

    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
    const Eigen::Vector3d values = solver.eigenvalues();  // ascending
    LocalPlane plane{mean, Eigen::Vector3d::UnitZ(), std::max(0.0, values(0))};
    if (!(values(2) > 1e-30)) return plane;
    if (values(1) <= 1e-12 * values(2)) {
        plane.normal = perpendicular_towards_up(solver.eigenvectors().col(2).normalized());
        return plane;
    }
    plane.normal = orient_up(solver.eigenvectors().col(0).normalized());
    return plane;
}

// The plane of p itself or of a neighbour that fits p best: residual of that neighbourhood
// plus p's squared distance to it. A point near a ridge thus takes the plane of a neighbourhood
// lying on its own side, whose residual carries no bend.
std::size_t best_plane_for(const std::vector<Eigen::Vector3d>& positions,
                           const NeighbourLists& neighbours, const std::vector<LocalPlane>& planes,
                           std::size_t i) {
    auto score = [&](std::size_t q) {
        const double offset = (positions[i] - planes[q].centroid).dot(planes[q].normal);
        return planes[q].residual + offset * offset;
    };
    std::size_t best = i;
    double best_score = score(i);
    for (const std::int32_t* j = neighbours.begin(i); j != neighbours.end(i); ++j) {
        const auto q = static_cast<std::size_t>(*j);
        const double candidate = score(q);
        if (candidate < best_score) {
            best = q;
            best_score = candidate;
        }
    }
    return best;
}

}  // namespace

void ReferenceBackend::estimate_normals(const std::vector<Eigen::Vector3d>& positions,
                                        const NeighbourLists& neighbours,
                                        std::vector<Eigen::Vector3d>& normals_out) {
    std::vector<LocalPlane> planes(positions.size());
    parallel_for_each_point(
        positions.size(), [&](std::size_t i) { planes[i] = fit_plane(positions, neighbours, i); });
    normals_out.resize(positions.size());
    parallel_for_each_point(positions.size(), [&](std::size_t i) {
        normals_out[i] = planes[best_plane_for(positions, neighbours, planes, i)].normal;
    });
}

}  // namespace lidar_refine::reference
