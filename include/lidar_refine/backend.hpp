#pragma once
/// @file backend.hpp
/// The compute backend: one virtual call per pass over all points.
///
/// Every call reads input arrays and writes separate output arrays (Jacobi, SPEC D6), so the
/// result does not depend on the order points are visited. Neighbourhoods arrive as CSR lists
/// built once by the host (host/refine.cpp), indices into the same point arrays, each row
/// sorted by (distance, index). A backend never calls back into the host per point, so an
/// OpenCL backend implements each call as one float32 kernel over the same arrays.
///
/// Parameters arrive resolved (RefineParams::resolve): every length in metres and > 0.
/// Output vectors are resized by the backend to the point count.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "lidar_refine/neighbours.hpp"
#include "lidar_refine/params.hpp"

namespace lidar_refine {

/// Per-point result of boundary detection, with the statistics the decision thresholds so an
/// equivalence test can exclude points within epsilon of a threshold.
struct BoundaryDetection {
    /// LR_FLAG_BOUNDARY (kernels/shared_types.h) or 0, per point.
    std::vector<std::uint8_t> flags;
    /// Largest angular gap between consecutive projected neighbours, radians in [0, 2 pi];
    /// 2 pi when fewer than 2 neighbours remain. Compared with theta_c.
    std::vector<double> largest_gap;
    /// Tangent-plane offset of the neighbourhood centroid from the point divided by the mean
    /// projected neighbour distance, in [0, 1]; 0 when no neighbour remains. Compared with
    /// BoundaryParams::centroid_offset.
    std::vector<double> centroid_offset;
    /// Neighbours kept after the height filter (D5 needs 3), count.
    std::vector<std::int32_t> kept_count;
};

/// Abstract compute backend. Implementations: make_reference_backend() (serial oracle, double)
/// and the OpenCL backend (float32 kernels).
class Backend {
  public:
    virtual ~Backend() = default;

    /// Short name for reports, e.g. "reference".
    virtual std::string name() const = 0;

    /// SPEC D3 + docs/decisions.md: two passes. (1) PCA of each point with its `neighbours`
    /// (row i excludes i): centroid c_i, normal m_i = eigenvector of the smallest eigenvalue
    /// (oriented n_z >= 0, n_z = 0 resolved by x then y positive), residual e_i = that
    /// eigenvalue (covariance divided by the count). Degenerate: largest eigenvalue <= 1e-30 m^2
    /// gives (0, 0, 1); middle <= 1e-12 * largest (a line along d) gives normalise(z - d_z d),
    /// or normalise(x - d_x d) when |z - d_z d| < 1e-9 (vertical line). (2) normal_i = m_q of the q
    /// in {i} + row i minimising e_q + <p_i - c_q, m_q>^2 (first minimum wins: i, then row order),
    /// so a point beside a ridge takes the plane of its own side. Differs from the paper (normals
    /// given).
    virtual void estimate_normals(const std::vector<Eigen::Vector3d>& positions,
                                  const NeighbourLists& neighbours,
                                  std::vector<Eigen::Vector3d>& normals_out) = 0;

    /// SPEC section 1 + D5: boundary test of each point. `neighbours` row i holds candidates
    /// (excluding i) sorted by distance: N_r(p) plus, when min_neighbours > 0, the
    /// 2 * min_neighbours nearest within max_radius (the host applies that cap). The backend
    /// drops |z_i - z_p| > h and points coinciding with p in the tangent plane (squared
    /// projected distance <= 1e-18 r^2), then keeps those within r or the min_neighbours
    /// nearest, whichever are more.
    virtual void detect_boundary(const std::vector<Eigen::Vector3d>& positions,
                                 const std::vector<Eigen::Vector3d>& normals,
                                 const NeighbourLists& neighbours, const BoundaryParams& params,
                                 BoundaryDetection& out) = 0;

    /// SPEC 2.1: one Jacobi pass of bilateral normal smoothing over `neighbours` (N_r(p),
    /// including p). Output normals are unit length.
    virtual void smooth_normals(const std::vector<Eigen::Vector3d>& positions,
                                const std::vector<Eigen::Vector3d>& normals_in,
                                const NeighbourLists& neighbours,
                                const NormalSmoothingParams& params,
                                std::vector<Eigen::Vector3d>& normals_out) = 0;

    /// SPEC 2.2: one Jacobi pass of position smoothing; each point moves along its own normal.
    virtual void smooth_positions(const std::vector<Eigen::Vector3d>& positions_in,
                                  const std::vector<Eigen::Vector3d>& normals,
                                  const NeighbourLists& neighbours,
                                  const PositionSmoothingParams& params,
                                  std::vector<Eigen::Vector3d>& positions_out) = 0;

    /// SPEC 2.3: boundary direction of each point whose row in `neighbours` is non-empty
    /// (b itself and N^Bs_k(b)): unit principal axis, sign chosen so that its first non-zero
    /// component of (x, y, z) is positive. Rows that are empty (interior points) give (0,0,0).
    virtual void estimate_boundary_directions(const std::vector<Eigen::Vector3d>& positions,
                                              const NeighbourLists& neighbours,
                                              std::vector<Eigen::Vector3d>& directions_out) = 0;

    /// SPEC 2.4: one Jacobi pass of boundary direction smoothing. `xy_neighbours` is N^B_r(b)
    /// (x-y distance, any block, including b), `block_neighbours` is N^Bs_r(b); empty rows mark
    /// interior points, whose output direction is copied from the input.
    virtual void smooth_boundary_directions(const std::vector<Eigen::Vector3d>& positions,
                                            const std::vector<Eigen::Vector3d>& directions_in,
                                            const NeighbourLists& xy_neighbours,
                                            const NeighbourLists& block_neighbours,
                                            const BoundaryDirectionSmoothingParams& params,
                                            std::vector<Eigen::Vector3d>& directions_out) = 0;

    /// SPEC 2.5: one Jacobi pass of boundary position smoothing; b moves along
    /// normalise(n_b x d_b) only. The prediction from b_i projects b onto the line through b_i
    /// along the bisector of d_b and d_i (x-y part in 2D with f on x-y distance and
    /// g(1 - |<t_b, t_i>|) of the normalised x-y directions; z part in 3D with f on |dz| and
    /// g(1 - |<d_b, d_i>|)). Differs from the paper (line along d_i): see docs/decisions.md.
    /// Lists as in smooth_boundary_directions; points with empty rows keep their position.
    virtual void smooth_boundary_positions(const std::vector<Eigen::Vector3d>& positions_in,
                                           const std::vector<Eigen::Vector3d>& normals,
                                           const std::vector<Eigen::Vector3d>& directions,
                                           const NeighbourLists& xy_neighbours,
                                           const NeighbourLists& block_neighbours,
                                           const BoundaryPositionSmoothingParams& params,
                                           std::vector<Eigen::Vector3d>& positions_out) = 0;

    /// SPEC 2.6 + D8: interior follow-up. `before` / `after` are the positions around one
    /// boundary position pass (interior points equal in both). Row q of `boundary_neighbours`
    /// lists the boundary points near interior point q (empty for boundary points), sorted by
    /// distance; q takes v_b = after[b] - before[b] of the nearest b with
    /// |q - b| < |v_b| and <v_b, q - b> > 0. Writes after[q] (+ v_b) into positions_out.
    /// `followed_out` is 1 for each point that moved, else 0.
    virtual void follow_interior(const std::vector<Eigen::Vector3d>& before,
                                 const std::vector<Eigen::Vector3d>& after,
                                 const NeighbourLists& boundary_neighbours,
                                 std::vector<Eigen::Vector3d>& positions_out,
                                 std::vector<std::uint8_t>& followed_out) = 0;
};

/// The serial reference backend: double precision, written from the paper's equations; per-point
/// loops run on host threads (deterministic, Jacobi).
std::unique_ptr<Backend> make_reference_backend();

}  // namespace lidar_refine
