// algorithm.md 3.1: interior gap filling, the paper's serial algorithm (section 5.1). Each visited
// point repeatedly takes its largest untried open gap, looks for an end point q in the shell
// (gamma, gamma_max] inside the gap, and inserts the projected base point; the new point is in
// the search structure at once, so the next look at the gaps (and every later point) sees it.

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "reference/upsampling/upsampling_reference.hpp"

namespace lidar_refine::reference {
namespace {

// Points closer than this fraction of the radius have no direction (duplicates).
constexpr double kCoincidentFraction = 1e-9;

using GapKey = std::pair<std::int64_t, std::int64_t>;

}  // namespace

SurfaceGapFiller::SurfaceGapFiller(InsertionState& state, const GapFillRule& params,
                                   SurfacePlacement placement)
    : state_(state),
      params_(params),
      placement_(std::move(placement)),
      projector_(state, ProjectorParams{params.projector_reach(), params.projector_reach() / 2.0,
                                        params.sigma_g}) {}

void SurfaceGapFiller::fill(std::size_t p, PassCounts& counts) {
    // Copies: insertions may move the cloud's storage.
    const Eigen::Vector3d centre = state_.positions()[p];
    const Eigen::Vector3d normal = state_.normals()[p];
    if (!is_unit_vector(normal)) return;
    ++counts.visited;
    const TangentFrame frame = tangent_frame(normal);
    const double radius_sq = inclusive_radius_sq(params_.radius);
    const double coincident = kCoincidentFraction * params_.radius;
    std::vector<GapKey> tried;
    int inserted = 0;
    // At most 3 gaps can exceed theta_c >= 90 degrees at once and every round either tries a
    // new gap or inserts, so the loop ends; the bound guards smaller theta_c too.
    const int max_rounds = 8 * (params_.cap + 1);
    for (int round = 0; round < max_rounds && inserted < params_.cap; ++round) {
        state_.neighbours(centre, params_.radius_max, found_);
        inner_.clear();
        shell_.clear();
        for (const Neighbour& nb : found_) {
            if (nb.index == p) continue;
            (nb.distance_sq <= radius_sq ? inner_ : shell_).push_back(nb);
        }
        gaps_.compute(centre, frame, state_.positions(), inner_, coincident * coincident);
        const AngularGap* open = nullptr;
        for (const AngularGap& gap : gaps_.gaps()) {
            if (!(gap.size > params_.theta_c + kGapTolerance)) break;  // sorted: none larger
            if (std::find(tried.begin(), tried.end(), GapKey{gap.from, gap.to}) == tried.end()) {
                open = &gap;
                break;
            }
        }
        if (open == nullptr) break;
        tried.emplace_back(open->from, open->to);
        if (try_end_points(centre, normal, *open, frame)) {
            ++inserted;
            ++counts.inserted;
        } else {
            ++counts.skipped_gaps;
        }
    }
    if (inserted >= params_.cap) ++counts.capped;
}

bool SurfaceGapFiller::crowded(const Eigen::Vector3d& point, const Eigen::Vector3d& normal) const {
    if (params_.separation_height > 0.0) {
        return state_.has_point_in_cylinder(point, normal, params_.min_separation,
                                            params_.separation_height);
    }
    return state_.has_point_within(point, params_.min_separation);
}

// Scans the shell by increasing distance for an end point q inside the gap (theta_min from
// both edges) and inserts from the first one whose projection prefers n_p (paper: choosing n_q
// would push the point out of the sphere, so such a q is skipped) and whose base point and
// projected point both keep min_separation from every point.
bool SurfaceGapFiller::try_end_points(const Eigen::Vector3d& centre, const Eigen::Vector3d& normal,
                                      const AngularGap& gap, const TangentFrame& frame) {
    const double coincident = kCoincidentFraction * params_.radius;
    for (const Neighbour& q : shell_) {
        const Eigen::Vector3d qp = state_.positions()[q.index];
        const double angle = projected_angle(qp - centre, frame, coincident * coincident);
        if (!gap.admits(angle, params_.theta_min)) continue;
        const double distance = std::sqrt(q.distance_sq);
        const Eigen::Vector3d base =
            centre + std::min(distance / 2.0, params_.radius) * (qp - centre) / distance;
        // The cheap test first: a base point already crowded is not worth projecting.
        if (crowded(base, normal)) continue;
        Eigen::Vector3d point, point_normal = normal;
        if (placement_) {
            if (!placement_(base, point, point_normal)) continue;
        } else {
            const auto [along_p, along_q] =
                projector_.surface_offsets(base, normal, state_.normals()[q.index]);
            if (std::isnan(along_p) || std::abs(along_p) > magnitude_or_infinity(along_q)) {
                continue;
            }
            point = base + along_p * normal;
        }
        if (crowded(point, normal)) continue;
        state_.insert(point, point_normal, Eigen::Vector3d::Zero(), params_.label, -1, false);
        return true;
    }
    return false;
}

PassCounts ReferenceBackend::upsample_interior(PointCloud& cloud, const GapFillRule& params) {
    std::vector<Eigen::Vector3d> no_directions;
    InsertionState state(cloud, no_directions, params.radius_max);
    PassCounts counts;
    SurfaceGapFiller filler(state, params);
    // Inserted points are interior points too (paper: "added ... as an interior point"), so
    // the pass reaches them as they are appended; every visited point ends with its gaps
    // closed or tried, which feature detection (3.3) relies on.
    ProgressMeter meter(params.progress);
    for (std::size_t p = 0; p < state.size(); ++p) {
        const PointLabel label = state.cloud().labels[p];
        if (label == PointLabel::kInterior || label == params.label) filler.fill(p, counts);
        meter.update(static_cast<double>(p + 1) / static_cast<double>(state.size()));
    }
    return counts;
}

}  // namespace lidar_refine::reference
