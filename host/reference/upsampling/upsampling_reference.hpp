#pragma once
// The serial up-sampling passes (algorithm.md section 3): the paper's one-at-a-time algorithm with
// immediate insertion, visiting points in index order, double precision. The yardstick a
// parallel batched version is measured against, so it shares no per-point code with it.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "core/validation.hpp"
#include "lidar_refine/point_cloud.hpp"
#include "neighbours/neighbours.hpp"
#include "reference/reference_backend.hpp"
#include "reference/upsampling/bilateral_projector.hpp"
#include "reference/upsampling/gap_detector.hpp"
#include "reference/upsampling/insertion_state.hpp"

namespace lidar_refine::reference {

/// Where an insertion lands, given its base point (on the segment from the visited point towards
/// the end point): sets the inserted position and normal, or returns false to try the next end
/// point.
using SurfacePlacement = std::function<bool(const Eigen::Vector3d& base, Eigen::Vector3d& point,
                                            Eigen::Vector3d& normal)>;

/// algorithm.md 3.1 for one point: while its largest untried gap in N_radius (any label, tangent
/// plane of its normal) exceeds theta_c, insert a point from the nearest acceptable end point.
class SurfaceGapFiller {
  public:
    /// Without `placement` the base point is moved onto the surface by the bilateral projector
    /// (3.1); feature enhancing places its points on its own local surface model instead.
    SurfaceGapFiller(InsertionState& state, const GapFillRule& params,
                     SurfacePlacement placement = {});
    /// Fills the gaps of point `p`; adds to `counts`.
    void fill(std::size_t p, PassCounts& counts);

  private:
    bool try_end_points(const Eigen::Vector3d& centre, const Eigen::Vector3d& normal,
                        const AngularGap& gap, const TangentFrame& frame);
    // Whether `point` lies too near an existing point to insert (GapFillRule::min_separation,
    // a cylinder along `normal` when separation_height is set).
    bool crowded(const Eigen::Vector3d& point, const Eigen::Vector3d& normal) const;

    InsertionState& state_;
    GapFillRule params_;
    SurfacePlacement placement_;
    BilateralProjector projector_;
    AngularGaps gaps_;
    std::vector<Neighbour> found_, inner_, shell_, nearby_;
};

/// algorithm.md 3.2 for one boundary point: each side of its direction (+d, then -d) with no
/// same-block boundary neighbour within `radius` along d gets one point from the nearest end
/// point on that side (docs/decisions.md, "Boundary gap filling").
class LineGapFiller {
  public:
    /// Inserted points become members of the boundary neighbourhoods.
    LineGapFiller(InsertionState& state, const GapFillRule& params);
    /// Fills the gaps of boundary point `b`; adds to `counts`.
    void fill(std::size_t b, PassCounts& counts);

  private:
    double along(const Eigen::Vector3d& offset, const Eigen::Vector3d& direction, int sign) const;
    bool side_covered(std::size_t b, const Eigen::Vector3d& centre,
                      const Eigen::Vector3d& direction, int sign) const;
    bool try_end_points(std::size_t b, const Eigen::Vector3d& centre, int sign);

    InsertionState& state_;
    GapFillRule params_;
    double cos_half_angle_;
    BilateralProjector projector_;
    std::vector<Neighbour> found_;
};

}  // namespace lidar_refine::reference
