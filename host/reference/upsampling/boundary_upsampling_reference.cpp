// algorithm.md 3.2: boundary gap filling in 1D along the boundary direction (paper section 5.2).
// The exact rule, and why, is in docs/decisions.md ("Boundary gap filling"): a side +d_b or -d_b is
// open when no same-block boundary point lies on it (within theta_c / 2 of the direction) at most
// gamma along d_b; the end point is the nearest (3D) same-block boundary point on that side farther
// than gamma along d_b and within gamma_max; the base point, on the segment b-q min(t_q / 2, gamma)
// from b along d_b, moves onto the bilaterally averaged boundary line, choosing between d_b and
// d_q.

#include <algorithm>
#include <cmath>
#include <limits>

#include "reference/upsampling/upsampling_reference.hpp"

namespace lidar_refine::reference {
namespace {

constexpr double kCoincidentFraction = 1e-9;
constexpr double kLineSeparation = 0.5;  // fraction of the radius

}  // namespace

LineGapFiller::LineGapFiller(InsertionState& state, const GapFillRule& params)
    : state_(state),
      params_(params),
      cos_half_angle_(std::cos(params.theta_c / 2.0)),
      projector_(state,
                 ProjectorParams{params.radius_max, params.radius_max / 2.0, params.sigma_g}) {}

void LineGapFiller::fill(std::size_t b, PassCounts& counts) {
    const Eigen::Vector3d centre = state_.positions()[b];
    const Eigen::Vector3d direction = state_.directions()[b];
    if (!is_unit_vector(direction) || !is_unit_vector(state_.normals()[b])) return;
    ++counts.visited;
    const std::int32_t block = state_.cloud().roof_blocks[b];
    int inserted = 0;
    for (const int sign : {+1, -1}) {
        if (inserted >= params_.cap) break;
        state_.boundary_neighbours(centre, params_.radius_max, block, found_);
        if (side_covered(b, centre, direction, sign)) continue;
        if (try_end_points(b, centre, sign)) {
            ++inserted;
            ++counts.inserted;
        } else {
            ++counts.skipped_gaps;
        }
    }
    if (inserted >= params_.cap) ++counts.capped;
}

// Distances along the line, not in 3D: a boundary that wobbles sideways keeps neighbours
// gamma apart along d_b covered, where their 3D distance is just over gamma.
double LineGapFiller::along(const Eigen::Vector3d& offset, const Eigen::Vector3d& direction,
                            int sign) const {
    return on_side(offset, direction, sign, cos_half_angle_) ? sign * offset.dot(direction) : -1.0;
}

bool LineGapFiller::side_covered(std::size_t b, const Eigen::Vector3d& centre,
                                 const Eigen::Vector3d& direction, int sign) const {
    const double reach = std::sqrt(inclusive_radius_sq(params_.radius));
    const double coincident = kCoincidentFraction * params_.radius;
    for (const Neighbour& nb : found_) {
        if (nb.index == b) continue;
        const double t = along(state_.positions()[nb.index] - centre, direction, sign);
        if (t > coincident && t <= reach) return true;
    }
    return false;
}

bool LineGapFiller::try_end_points(std::size_t b, const Eigen::Vector3d& centre, int sign) {
    const Eigen::Vector3d direction = state_.directions()[b];
    const Eigen::Vector3d normal = state_.normals()[b];
    const std::int32_t block = state_.cloud().roof_blocks[b];
    const double reach = std::sqrt(inclusive_radius_sq(params_.radius));
    // found_ still holds b's neighbourhood (by 3D distance); the projector has its own list.
    for (const Neighbour& q : found_) {
        const Eigen::Vector3d qp = state_.positions()[q.index];
        const double t = along(qp - centre, direction, sign);
        if (!(t > reach)) continue;
        // The paper's base point p + min(|q - p| / 2, gamma) (q - p) / |q - p|, measured along
        // the line: min(t / 2, gamma) from b along d_b, on the segment from b to q.
        const Eigen::Vector3d base = centre + std::min(0.5, params_.radius / t) * (qp - centre);
        const Eigen::Vector3d along_b = projector_.line_offset(base, direction, block);
        const Eigen::Vector3d direction_q = state_.directions()[q.index];
        const double move_q = is_unit_vector(direction_q)
                                  ? projector_.line_offset(base, direction_q, block).norm()
                                  : std::numeric_limits<double>::infinity();
        const double move_b = along_b.norm();
        if (std::isnan(move_b) || move_b > magnitude_or_infinity(move_q)) continue;
        const Eigen::Vector3d point = base + along_b;
        // Half the radius never blocks a gap wider than the radius between two line points,
        // but keeps the point off one inserted beside the line by the interior passes.
        if (state_.has_point_within(point, kLineSeparation * params_.radius)) continue;
        state_.insert(point, normal, direction, params_.label, block, true);
        return true;
    }
    return false;
}

PassCounts ReferenceBackend::upsample_boundary(PointCloud& cloud,
                                               std::vector<Eigen::Vector3d>& directions,
                                               const GapFillRule& params) {
    InsertionState state(cloud, directions, params.radius_max);
    PassCounts counts;
    LineGapFiller filler(state, params);
    // As in the interior pass, inserted boundary points are visited as they are appended.
    ProgressMeter meter(params.progress);
    for (std::size_t b = 0; b < state.size(); ++b) {
        const PointLabel label = state.cloud().labels[b];
        if (label == PointLabel::kBoundary || label == params.label) filler.fill(b, counts);
        meter.update(static_cast<double>(b + 1) / static_cast<double>(state.size()));
    }
    return counts;
}

}  // namespace lidar_refine::reference
