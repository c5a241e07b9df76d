#pragma once
// The interface every backend implements (the public Backend is its opaque handle): one
// virtual call per pass over all points, and the up-sampling passes.
//
// Every smoothing call reads input arrays and writes separate output arrays (Jacobi,
// algorithm.md D6), so the result does not depend on the order points are visited.
// Neighbourhoods arrive as CSR lists built once by the host (host/pipeline/), indices into the same
// point arrays, each row sorted by (distance, index). A backend never calls back into the host per
// point, so the OpenCL backend implements each call as one float32 kernel over the same arrays.
//
// Parameters arrive resolved (RefineParams::resolve) and validated by host/pipeline: every
// length in metres and > 0. Output vectors are resized by the backend to the point count.
//
// Implementations: ReferenceBackend (host/reference/reference_backend.hpp; each member is
// defined in its stage's <stage>_reference.cpp) and OpenClBackend (host/opencl/
// opencl_backend.hpp; <stage>_opencl.cpp).

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "lidar_refine/backend.hpp"
#include "lidar_refine/params.hpp"
#include "lidar_refine/point_cloud.hpp"
#include "lidar_refine/stages.hpp"
#include "neighbours/neighbours.hpp"
#include "neighbours/shared_lists.hpp"
#include "pipeline/progress_meter.hpp"

namespace lidar_refine {

/// The rule of one gap-filling pass (algorithm.md 3.1-3.3), resolved: metres and radians.
struct GapFillRule {
    double radius = 0.0;      ///< gamma (gamma_e when enhancing): the gap detector's radius
    double radius_max = 0.0;  ///< end points are searched in (radius, radius_max]
    /// The bilateral projector's neighbourhood around a base point, metres (D9: sigma_f is half
    /// of it); 0 = radius_max. Surface passes only.
    double projector_radius = 0.0;
    double theta_c = 0.0;    ///< a gap is open when larger than this
    double theta_min = 0.0;  ///< an end point keeps this angle from both gap edges (3.1)
    double sigma_g = 0.0;    ///< the projector's influence angle
    int cap = 32;            ///< insertions per visited point at most (D10)
    /// A point nearer than this (metres) to any point is not inserted; 0 = no check. Surface
    /// passes only: the line passes keep half their radius.
    double min_separation = 0.0;
    /// > 0: min_separation is measured across the visited point's normal, and a point counts
    /// only within this (metres) along it: a cylinder, so that inserted points cannot stack
    /// into layers inside a noisy slab (docs/decisions.md, "End-point reach"). 0: a sphere.
    double separation_height = 0.0;
    PointLabel label = PointLabel::kInsertedInterior;  ///< label of the inserted points
    /// The pass's progress as it goes (progress_meter.hpp); empty = none. Never changes what is
    /// inserted.
    PassProgress progress;

    /// The projector's radius in effect: projector_radius, or radius_max when that is 0.
    double projector_reach() const {
        return projector_radius > 0.0 ? projector_radius : radius_max;
    }
};

/// What one gap-filling pass did.
struct PassCounts {
    std::size_t visited = 0;              ///< points whose neighbourhood was examined
    std::size_t inserted = 0;             ///< points appended
    std::size_t capped = 0;               ///< visited points that reached the cap
    std::size_t skipped_gaps = 0;         ///< open gaps left open: no acceptable end point
    std::vector<UpsamplingRound> rounds;  ///< the engine's sweeps (empty: serial)

    PassCounts& operator+=(const PassCounts& other);
};

/// Feature enhancing's faces: their points lie within this fraction of gamma_e (RMS) of their
/// fitted plane; rougher neighbourhoods (vegetation, clutter) are not faces (docs/decisions.md,
/// "Feature enhancing"). Both backends' detectors read it.
inline constexpr double kFeatureFlatnessFraction = 0.2;

/// What feature enhancing did.
struct FeatureCounts {
    std::size_t interior_features = 0;  ///< points found near a normal discontinuity
    std::size_t boundary_features = 0;  ///< boundary points found near a feature
    PassCounts interior;                ///< filling around the interior feature points
    PassCounts boundary;                ///< filling along the boundary feature points
    double detection_seconds = 0.0;     ///< finding both sets
    double interior_seconds = 0.0;      ///< filling around the interior feature points
    double boundary_seconds = 0.0;      ///< filling along the boundary feature points
};

class ComputeBackend : public Backend {
  public:
    /// How the smoothing step searches the shared neighbour rows for this backend. The rows are
    /// identical either way; the reference keeps its own k-d tree lists as the oracle.
    virtual RowSearch row_search() const { return RowSearch::kTree; }

    /// The caller's promise for the passes until release_inputs(): the arrays at these addresses
    /// (point fields or neighbour lists) stay alive and unchanged, so a backend may keep them on
    /// its device instead of uploading them for every pass (HeldInputs says it for a scope).
    /// Holds nest: release_inputs() ends the latest, and what an earlier one still holds may
    /// stay on the device for the next scope's passes. Default: keeps nothing.
    virtual void hold_inputs(const std::vector<const void*>& inputs) { (void)inputs; }
    virtual void release_inputs() {}
    /// algorithm.md D3 + docs/decisions.md: two passes. (1) PCA of each point with its `neighbours`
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

    /// estimate_normals() on lists the caller has no further use for (left empty), freed as
    /// soon as the backend allows (see detect_boundary_consuming).
    virtual void estimate_normals_consuming(const std::vector<Eigen::Vector3d>& positions,
                                            NeighbourLists&& neighbours,
                                            std::vector<Eigen::Vector3d>& normals_out) {
        estimate_normals(positions, neighbours, normals_out);
        neighbours = NeighbourLists{};
    }

    /// algorithm.md section 1 + D5: boundary test of each point. `neighbours` row i holds
    /// candidates (excluding i) sorted by distance: N_r(p) plus, when min_neighbours > 0, the 2 *
    /// min_neighbours nearest within max_radius (the host applies that cap). The backend drops |z_i
    /// - z_p| > h and points coinciding with p in the tangent plane (squared projected distance <=
    /// 1e-18 r^2), then keeps those within r or the min_neighbours nearest, whichever are more.
    virtual void detect_boundary(const std::vector<Eigen::Vector3d>& positions,
                                 const std::vector<Eigen::Vector3d>& normals,
                                 const NeighbourLists& neighbours, const BoundaryParams& params,
                                 BoundaryDetection& out) = 0;

    /// detect_boundary() on lists the caller has no further use for (`neighbours` is left
    /// empty): a backend that copies them to a device frees the host copy once copied, and the
    /// device copy after the pass, so that the step's largest lists (about 44 ids a point) are
    /// neither held twice nor kept for the stages after.
    virtual void detect_boundary_consuming(const std::vector<Eigen::Vector3d>& positions,
                                           const std::vector<Eigen::Vector3d>& normals,
                                           NeighbourLists&& neighbours,
                                           const BoundaryParams& params, BoundaryDetection& out) {
        detect_boundary(positions, normals, neighbours, params, out);
        neighbours = NeighbourLists{};
    }

    /// algorithm.md 2.1: one Jacobi pass of bilateral normal smoothing over `neighbours` (N_r(p),
    /// including p). Output normals are unit length.
    virtual void smooth_normals(const std::vector<Eigen::Vector3d>& positions,
                                const std::vector<Eigen::Vector3d>& normals_in,
                                const NeighbourLists& neighbours,
                                const NormalSmoothingParams& params,
                                std::vector<Eigen::Vector3d>& normals_out) = 0;

    /// `iterations` passes of smooth_normals, each reading the normals the last one wrote, from
    /// `normals` into `normals`: that loop's normals exactly. A device backend keeps the normals
    /// on its device between the passes.
    virtual void smooth_normals_repeatedly(const std::vector<Eigen::Vector3d>& positions,
                                           std::vector<Eigen::Vector3d>& normals,
                                           const NeighbourLists& neighbours,
                                           const NormalSmoothingParams& params, int iterations) {
        std::vector<Eigen::Vector3d> next;
        for (int it = 0; it < iterations; ++it) {
            smooth_normals(positions, normals, neighbours, params, next);
            normals.swap(next);
        }
    }

    /// algorithm.md 2.2: one Jacobi pass of position smoothing; each point moves along its own
    /// normal.
    virtual void smooth_positions(const std::vector<Eigen::Vector3d>& positions_in,
                                  const std::vector<Eigen::Vector3d>& normals,
                                  const NeighbourLists& neighbours,
                                  const PositionSmoothingParams& params,
                                  std::vector<Eigen::Vector3d>& positions_out) = 0;

    /// algorithm.md 2.3: boundary direction of each point whose row in `neighbours` is non-empty
    /// (b itself and N^Bs_k(b)): unit principal axis, sign chosen so that its first non-zero
    /// component of (x, y, z) is positive. Rows that are empty (interior points) give (0,0,0).
    virtual void estimate_boundary_directions(const std::vector<Eigen::Vector3d>& positions,
                                              const NeighbourLists& neighbours,
                                              std::vector<Eigen::Vector3d>& directions_out) = 0;

    /// algorithm.md 2.4: one Jacobi pass of boundary direction smoothing. `xy_neighbours` is
    /// N^B_r(b) (x-y distance, any block, including b), `block_neighbours` is N^Bs_r(b); empty rows
    /// mark interior points, whose output direction is copied from the input.
    virtual void smooth_boundary_directions(const std::vector<Eigen::Vector3d>& positions,
                                            const std::vector<Eigen::Vector3d>& directions_in,
                                            const NeighbourLists& xy_neighbours,
                                            const NeighbourLists& block_neighbours,
                                            const BoundaryDirectionSmoothingParams& params,
                                            std::vector<Eigen::Vector3d>& directions_out) = 0;

    /// algorithm.md 2.5: one Jacobi pass of boundary position smoothing; b moves along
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

    /// algorithm.md 2.6 + D8: interior follow-up. `before` / `after` are the positions around one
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

    // Up-sampling (algorithm.md section 3). Unlike the passes above these grow the cloud: each
    // appends the points it inserts (append_inserted_point) and reports its counts. The cloud
    // arrives validated, with normals and labels (and roof blocks for the boundary passes);
    // `directions` has an entry per point that had one when the pass began (shorter than the
    // cloud is allowed: later points have none) and leaves with one per point.

    /// algorithm.md 3.1: interior gap filling over the interior points in index order.
    virtual PassCounts upsample_interior(PointCloud& cloud, const GapFillRule& rule) = 0;

    /// algorithm.md 3.2: boundary gap filling along the boundary lines.
    virtual PassCounts upsample_boundary(PointCloud& cloud,
                                         std::vector<Eigen::Vector3d>& directions,
                                         const GapFillRule& rule) = 0;

    /// algorithm.md 3.3: feature detection within `detect_radius` (gamma) with influence angle
    /// `sigma_g` (radians), then filling around interior and boundary feature points. The whole
    /// pass reports its progress through `interior.progress`.
    virtual FeatureCounts enhance_features(PointCloud& cloud,
                                           std::vector<Eigen::Vector3d>& directions,
                                           double detect_radius, double sigma_g,
                                           const GapFillRule& interior,
                                           const GapFillRule& boundary) = 0;

  protected:
    ComputeBackend() = default;
};

/// Holds `inputs` (hold_inputs) for the lifetime of the object: the iteration loops of the
/// smoothing stages declare so what each pass reads unchanged.
class HeldInputs {
  public:
    HeldInputs(ComputeBackend& backend, const std::vector<const void*>& inputs)
        : backend_(backend) {
        backend_.hold_inputs(inputs);
    }
    ~HeldInputs() { backend_.release_inputs(); }
    HeldInputs(const HeldInputs&) = delete;
    HeldInputs& operator=(const HeldInputs&) = delete;

  private:
    ComputeBackend& backend_;
};

/// The passes of a backend made by this library's factories (every Backend is a
/// ComputeBackend: Backend's constructor is private to it).
inline ComputeBackend& passes_of(Backend& backend) { return static_cast<ComputeBackend&>(backend); }

}  // namespace lidar_refine
