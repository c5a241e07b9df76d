// algorithm.md 3.3: feature enhancing (paper section 5.3). An interior point is next to a feature
// when keeping only its same-normal interior neighbours opens an angular gap the whole
// neighbourhood does not have (a ridge, or a rim, beyond); a boundary point is a feature point
// by the same test on its same-direction boundary neighbours, which every boundary line passes.
// Both sets are found before anything is inserted, then filled at the finer radius gamma_e in
// index order; an inserted point joins its set when it passes the same test within gamma of
// the feature point its chain started from. docs/decisions.md ("Feature enhancing") gives the
// measurements behind each choice.

#include <chrono>
#include <cmath>
#include <deque>
#include <vector>

#include "core/timing.hpp"
#include "reference/upsampling/upsampling_reference.hpp"

namespace lidar_refine::reference {
namespace {

constexpr double kCoincidentFraction = 1e-9;

class FeatureDetector {
  public:
    FeatureDetector(const InsertionState& state, double radius, double sigma_g, double theta_c)
        : state_(state),
          radius_(radius),
          cos_sigma_g_(std::cos(sigma_g)),
          theta_c_(theta_c),
          coincident_sq_(std::pow(kCoincidentFraction * radius, 2)) {}

    // Interior p: N^sn_gamma(p) keeps the interior neighbours with 1 - <n_p, n_i> <
    // 1 - cos sigma_g. p is near a feature when that set's largest angular gap exceeds both
    // theta_c and the largest gap of the whole N_gamma(p): a gap that sampling left open (one
    // the regular up-sampling could not close) is not a feature.
    bool near_surface_feature(std::size_t p) {
        const Eigen::Vector3d centre = state_.positions()[p];
        const Eigen::Vector3d normal = state_.normals()[p];
        if (!is_unit(normal)) return false;
        state_.neighbours(centre, radius_, found_);
        all_.clear();
        similar_.clear();
        for (const Neighbour& nb : found_) {
            if (nb.index == p) continue;
            all_.push_back(nb);
            const bool interior = !is_boundary(state_.cloud().labels[nb.index]);
            if (interior && 1.0 - normal.dot(state_.normals()[nb.index]) < 1.0 - cos_sigma_g_) {
                similar_.push_back(nb);
            }
        }
        const TangentFrame frame = tangent_frame(normal);
        gaps_.compute(centre, frame, state_.positions(), similar_, coincident_sq_);
        const double filtered = gaps_.largest();
        if (!(filtered > theta_c_ + kGapTolerance)) return false;
        gaps_.compute(centre, frame, state_.positions(), all_, coincident_sq_);
        return filtered > gaps_.largest() + kGapTolerance;
    }

    // Boundary b: the same test with directions instead of normals (paper 5.3), on the
    // same-block boundary neighbours whose direction is within sigma_g of d_b (sign-free),
    // projected on b's tangent plane. A boundary is a line, so these neighbours leave gaps of
    // about pi > theta_c on each side and every boundary point passes: boundary points are
    // the position-discontinuous features ("position discontinuous features are boundary
    // points"), and boundary enhancing refines every boundary line at gamma_e.
    bool near_line_feature(std::size_t b) {
        const Eigen::Vector3d centre = state_.positions()[b];
        const Eigen::Vector3d direction = state_.directions()[b];
        const Eigen::Vector3d normal = state_.normals()[b];
        if (!is_unit(direction) || !is_unit(normal)) return false;
        state_.boundary_neighbours(centre, radius_, state_.cloud().roof_blocks[b], found_);
        similar_.clear();
        for (const Neighbour& nb : found_) {
            if (nb.index == b) continue;
            const Eigen::Vector3d& d = state_.directions()[nb.index];
            if (1.0 - std::abs(direction.dot(d)) < 1.0 - cos_sigma_g_) similar_.push_back(nb);
        }
        gaps_.compute(centre, tangent_frame(normal), state_.positions(), similar_, coincident_sq_);
        return gaps_.largest() > theta_c_ + kGapTolerance;
    }

  private:
    const InsertionState& state_;
    double radius_, cos_sigma_g_, theta_c_, coincident_sq_;
    std::vector<Neighbour> found_, all_, similar_;
    AngularGaps gaps_;
};

// Fills around every queued point with `filler`; a point it inserts joins the queue when it
// lies within `reach` of the feature point its chain started from and passes `test`. The
// reach bounds the chain: it never spreads beyond the detector's radius around a feature.
template <class Filler, class Test>
void fill_queue(InsertionState& state, const std::vector<std::size_t>& features, double reach,
                Filler& filler, Test&& test, PassCounts& counts, ProgressMeter& meter,
                double progress_from, double progress_to) {
    struct Entry {
        std::size_t point, root;
    };
    std::deque<Entry> queue;
    for (const std::size_t f : features) queue.push_back({f, f});
    const double reach_sq = reach * reach;
    std::size_t done = 0;
    while (!queue.empty()) {
        const Entry entry = queue.front();
        queue.pop_front();
        const std::size_t before = state.size();
        filler.fill(entry.point, counts);
        const Eigen::Vector3d root = state.positions()[entry.root];
        for (std::size_t i = before; i < state.size(); ++i) {
            if ((state.positions()[i] - root).squaredNorm() <= reach_sq && test(i)) {
                queue.push_back({i, entry.root});
            }
        }
        // The queue grows with what is inserted: the share of the work seen so far done.
        ++done;
        meter.update(progress_from + (progress_to - progress_from) * static_cast<double>(done) /
                                         static_cast<double>(done + queue.size()));
    }
}

}  // namespace

FeatureCounts ReferenceBackend::enhance_features(PointCloud& cloud,
                                                 std::vector<Eigen::Vector3d>& directions,
                                                 double detect_radius, double sigma_g,
                                                 const GapFillRule& interior,
                                                 const GapFillRule& boundary) {
    const auto detect_start = Clock::now();
    InsertionState state(cloud, directions, interior.radius_max);
    FeatureCounts counts;
    FeatureDetector surface_test(state, detect_radius, sigma_g, interior.theta_c);
    FeatureDetector line_test(state, detect_radius, sigma_g, boundary.theta_c);
    std::vector<std::size_t> surface_features, line_features;
    const std::size_t start = state.size();
    // Progress in thirds (detection, surface filling, line filling): a display, not a measure.
    ProgressMeter meter(interior.progress);
    for (std::size_t p = 0; p < start; ++p) {
        if (is_boundary(state.cloud().labels[p])) {
            if (line_test.near_line_feature(p)) line_features.push_back(p);
        } else if (surface_test.near_surface_feature(p)) {
            surface_features.push_back(p);
        }
        meter.update(static_cast<double>(p + 1) / static_cast<double>(start) / 3.0);
    }
    counts.interior_features = surface_features.size();
    counts.boundary_features = line_features.size();

    const auto surface_start = Clock::now();
    counts.detection_seconds = seconds_between(detect_start, surface_start);

    SurfaceGapFiller surface(state, interior);
    fill_queue(
        state, surface_features, detect_radius, surface,
        [&](std::size_t i) { return surface_test.near_surface_feature(i); }, counts.interior, meter,
        1.0 / 3.0, 2.0 / 3.0);
    const auto line_start = Clock::now();
    counts.interior_seconds = seconds_between(surface_start, line_start);
    LineGapFiller line(state, boundary);
    fill_queue(
        state, line_features, detect_radius, line,
        [&](std::size_t i) { return line_test.near_line_feature(i); }, counts.boundary, meter,
        2.0 / 3.0, 1.0);
    counts.boundary_seconds = seconds_since(line_start);
    return counts;
}

}  // namespace lidar_refine::reference
