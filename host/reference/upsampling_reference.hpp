#pragma once
// The serial up-sampling passes (SPEC section 3): the paper's one-at-a-time algorithm with
// immediate insertion, visiting points in index order, double precision. The yardstick a
// parallel batched version is measured against, so it shares no per-point code with it.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "lidar_refine/neighbours.hpp"
#include "lidar_refine/point_cloud.hpp"
#include "reference/bilateral_projector.hpp"
#include "reference/gap_detector.hpp"
#include "reference/insertion_state.hpp"

namespace lidar_refine::reference {

/// One gap-filling rule, resolved: lengths in metres (> 0), angles in radians.
struct GapFillParams {
    double radius = 0.0;      ///< gamma (gamma_e when enhancing): the gap detector's radius
    double radius_max = 0.0;  ///< end points are searched in (radius, radius_max]
    double theta_c = 0.0;     ///< a gap is open when larger than this
    double theta_min = 0.0;   ///< an end point keeps this angle from both gap edges (3.1)
    double sigma_g = 0.0;     ///< the projector's influence angle
    int cap = 32;             ///< insertions per visited point at most (D10)
    /// A point nearer than this (metres) to any point is not inserted; 0 = no check. Surface
    /// passes only: the line passes keep half their radius.
    double min_separation = 0.0;
    PointLabel label = PointLabel::kInsertedInterior;  ///< label of the inserted points
};

/// What a pass did.
struct PassCounts {
    std::size_t visited = 0;       ///< points whose neighbourhood was examined
    std::size_t inserted = 0;      ///< points appended
    std::size_t capped = 0;        ///< visited points that reached the cap
    std::size_t skipped_gaps = 0;  ///< open gaps left open: no acceptable end point

    PassCounts& operator+=(const PassCounts& other);
};

/// Whether a normal or direction is usable: finite and of unit length within 1e-6.
bool is_unit(const Eigen::Vector3d& v);

/// SPEC 3.1 for one point: while its largest untried gap in N_radius (any label, tangent plane
/// of its normal) exceeds theta_c, insert a point from the nearest acceptable end point.
class SurfaceGapFiller {
  public:
    SurfaceGapFiller(InsertionState& state, const GapFillParams& params);
    /// Fills the gaps of point `p`; adds to `counts`.
    void fill(std::size_t p, PassCounts& counts);

  private:
    bool try_end_points(const Eigen::Vector3d& centre, const Eigen::Vector3d& normal,
                        const AngularGap& gap, const TangentFrame& frame);

    InsertionState& state_;
    GapFillParams params_;
    BilateralProjector projector_;
    AngularGaps gaps_;
    std::vector<Neighbour> found_, inner_, shell_, nearby_;
};

/// SPEC 3.2 for one boundary point: each side of its direction (+d, then -d) with no
/// same-block boundary neighbour within `radius` along d gets one point from the nearest end
/// point on that side (docs/decisions.md, "Boundary gap filling").
class LineGapFiller {
  public:
    /// Inserted points become members of the boundary neighbourhoods.
    LineGapFiller(InsertionState& state, const GapFillParams& params);
    /// Fills the gaps of boundary point `b`; adds to `counts`.
    void fill(std::size_t b, PassCounts& counts);

  private:
    double along(const Eigen::Vector3d& offset, const Eigen::Vector3d& direction, int sign) const;
    bool side_covered(std::size_t b, const Eigen::Vector3d& centre,
                      const Eigen::Vector3d& direction, int sign) const;
    bool try_end_points(std::size_t b, const Eigen::Vector3d& centre, int sign);

    InsertionState& state_;
    GapFillParams params_;
    double cos_half_angle_;
    BilateralProjector projector_;
    std::vector<Neighbour> found_;
};

/// SPEC 3.1: one pass over the original interior points [0, original_count) in index order.
PassCounts upsample_interior(InsertionState& state, const GapFillParams& params);

/// SPEC 3.2: one pass over the original boundary points in index order.
PassCounts upsample_boundary(InsertionState& state, const GapFillParams& params);

/// SPEC 3.3's result.
struct FeatureCounts {
    std::size_t interior_features = 0;  ///< points found near a normal discontinuity
    std::size_t boundary_features = 0;  ///< boundary points found near a feature
    PassCounts interior;                ///< filling around the interior feature points
    PassCounts boundary;                ///< filling along the boundary feature points
    double detection_seconds = 0.0;     ///< finding both sets
    double interior_seconds = 0.0;      ///< filling around the interior feature points
    double boundary_seconds = 0.0;      ///< filling along the boundary feature points
};

/// SPEC 3.3: finds the feature sets with the detector radius `detect_radius` (gamma) and
/// influence angle `sigma_g` (radians), then fills around them with `interior` and along the
/// boundary with `boundary` (both at radius gamma_e); an inserted point joins its feature set
/// when it passes the same test.
FeatureCounts enhance_features(InsertionState& state, double detect_radius, double sigma_g,
                               const GapFillParams& interior, const GapFillParams& boundary);

}  // namespace lidar_refine::reference
