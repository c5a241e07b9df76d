// algorithm.md 2.5: boundary position smoothing, the serial reference. The prediction from b_i is
// the projection of b onto a boundary line through b_i, split into an x-y part (lines of every
// block seen from above: walls connect blocks) and a z part (own block only).

#include <Eigen/Geometry>
#include <cmath>

#include "core/parallel.hpp"
#include "reference/bilateral.hpp"
#include "reference/reference_backend.hpp"

namespace lidar_refine::reference {
namespace {

// The direction halfway between two sign-free directions. Differs from the paper, which
// projects onto the line along d_i: on a boundary of radius R that line passes d^2 / 2R outside
// b, so every pass pushed a hole's rim outwards (measured: the square-hole rim error grew 13%
// over 8 passes); the line through b_i along the bisector of d_b and d_i is parallel to the
// chord of a circle through b and b_i, so b lies on it (docs/decisions.md).
template <typename Vector>
Vector bisector(const Vector& a, const Vector& b) {
    return normalised_or_zero(Vector(a.dot(b) < 0.0 ? Vector(a - b) : Vector(a + b)));
}

// x-y part: projection of xy(b) onto the 2D line through xy(b_i) along the bisector of xy(d_b)
// and xy(d_i).
Eigen::Vector2d predict_xy(const std::vector<Eigen::Vector3d>& positions,
                           const std::vector<Eigen::Vector3d>& directions,
                           const NeighbourLists& neighbours, double sigma_f,
                           const InfluenceWeight& g, std::size_t b) {
    const Eigen::Vector2d xy_b = positions[b].head<2>();
    const Eigen::Vector2d t_b = normalised_or_zero(Eigen::Vector2d(directions[b].head<2>()));
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    double weight_sum = 0.0;
    for (const std::int32_t* j = neighbours.begin(b); j != neighbours.end(b); ++j) {
        const auto i = static_cast<std::size_t>(*j);
        const Eigen::Vector2d xy_i = positions[i].head<2>();
        const Eigen::Vector2d t_i = normalised_or_zero(Eigen::Vector2d(directions[i].head<2>()));
        const Eigen::Vector2d line = bisector(t_b, t_i);
        // A vertical boundary line has no x-y direction: it predicts b where it is.
        const Eigen::Vector2d prediction =
            line.squaredNorm() > 0.0 ? Eigen::Vector2d(xy_i + (xy_b - xy_i).dot(line) * line)
                                     : xy_b;
        const double w =
            spatial_weight((xy_i - xy_b).norm(), sigma_f) * g(1.0 - std::abs(t_b.dot(t_i)));
        sum += w * prediction;
        weight_sum += w;
    }
    return weight_sum > 0.0 ? Eigen::Vector2d(sum / weight_sum) : xy_b;
}

// z part: z of the projection of b onto the 3D line through b_i along the bisector of d_b and
// d_i.
double predict_z(const std::vector<Eigen::Vector3d>& positions,
                 const std::vector<Eigen::Vector3d>& directions, const NeighbourLists& neighbours,
                 double sigma_f, const InfluenceWeight& g, std::size_t b) {
    const Eigen::Vector3d& p_b = positions[b];
    const Eigen::Vector3d& d_b = directions[b];
    double sum = 0.0;
    double weight_sum = 0.0;
    for (const std::int32_t* j = neighbours.begin(b); j != neighbours.end(b); ++j) {
        const auto i = static_cast<std::size_t>(*j);
        const Eigen::Vector3d& p_i = positions[i];
        const Eigen::Vector3d& d_i = directions[i];
        const Eigen::Vector3d line = bisector(d_b, d_i);
        const double prediction = p_i.z() + (p_b - p_i).dot(line) * line.z();
        const double w =
            spatial_weight(std::abs(p_i.z() - p_b.z()), sigma_f) * g(1.0 - std::abs(d_b.dot(d_i)));
        sum += w * prediction;
        weight_sum += w;
    }
    return weight_sum > 0.0 ? sum / weight_sum : p_b.z();
}

}  // namespace

void ReferenceBackend::smooth_boundary_positions(const std::vector<Eigen::Vector3d>& positions_in,
                                                 const std::vector<Eigen::Vector3d>& normals,
                                                 const std::vector<Eigen::Vector3d>& directions,
                                                 const NeighbourLists& xy_neighbours,
                                                 const NeighbourLists& block_neighbours,
                                                 const BoundaryPositionSmoothingParams& params,
                                                 std::vector<Eigen::Vector3d>& positions_out) {
    const InfluenceWeight g(degrees_to_radians(params.sigma_g_deg));
    positions_out.resize(positions_in.size());
    parallel_for_each_point(positions_in.size(), [&](std::size_t b) {
        const Eigen::Vector3d& p = positions_in[b];
        if (xy_neighbours.count(b) == 0) {
            positions_out[b] = p;
            return;
        }
        const Eigen::Vector2d xy =
            predict_xy(positions_in, directions, xy_neighbours, params.sigma_f, g, b);
        const double z =
            predict_z(positions_in, directions, block_neighbours, params.sigma_f, g, b);
        const Eigen::Vector3d target(xy.x(), xy.y(), z);
        // Move in the tangent plane, across the boundary line only: keeps the normal
        // smoothing's result and the spacing along the boundary.
        const Eigen::Vector3d u =
            normalised_or_zero(Eigen::Vector3d(normals[b].cross(directions[b])));
        positions_out[b] = p + (target - p).dot(u) * u;
    });
}

}  // namespace lidar_refine::reference
