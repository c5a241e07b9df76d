// algorithm.md 3.3: feature enhancing (paper section 5.3). An interior point is next to a
// feature when keeping only its same-normal interior neighbours opens an angular gap the whole
// neighbourhood does not have, and the positions around it confirm what the normals suggest:
// two fitted planes that meet within gamma of it (a crease), or a boundary beside it, on its
// plane, that its interior neighbours alone leave open (a rim). A boundary point is a feature
// point by the same gap test on its same-direction boundary neighbours, which every boundary
// line passes. Both sets are found before anything is inserted, then filled at the finer
// radius gamma_e in index order (an interior feature point is tested again when its turn
// comes). Interior filling places its points on the feature point's own fitted plane, on its
// side of the crease and within gamma of the crease or a boundary point; an inserted point
// joins its set when it passes the same test within gamma of the feature point its chain
// started from. docs/decisions.md ("Feature enhancing") gives the measurements behind each
// choice.

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <chrono>
#include <cmath>
#include <deque>
#include <vector>

#include "core/timing.hpp"
#include "reference/upsampling/upsampling_reference.hpp"

namespace lidar_refine::reference {
namespace {

constexpr double kCoincidentFraction = 1e-9;
// The fewest points a face is fitted from: a plane through fewer is not evidence of one.
constexpr std::size_t kMinPlanePoints = 3;

struct Plane {
    Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
    Eigen::Vector3d point = Eigen::Vector3d::Zero();

    Eigen::Vector3d project(const Eigen::Vector3d& x) const {
        return x - (x - point).dot(normal) * normal;
    }
};

// The least-squares plane of `points` (at least three), its normal on the side of `towards`.
Plane fit_plane(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& towards) {
    Plane plane;
    for (const Eigen::Vector3d& x : points) plane.point += x;
    plane.point /= static_cast<double>(points.size());
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
    for (const Eigen::Vector3d& x : points) {
        scatter += (x - plane.point) * (x - plane.point).transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(scatter);
    plane.normal = solver.eigenvectors().col(0);
    if (plane.normal.dot(towards) < 0.0) plane.normal = -plane.normal;
    return plane;
}

// RMS distance of `points` from `plane`, metres.
double rms_distance(const std::vector<Eigen::Vector3d>& points, const Plane& plane) {
    double sum = 0.0;
    for (const Eigen::Vector3d& x : points) sum += std::pow((x - plane.point).dot(plane.normal), 2);
    return std::sqrt(sum / static_cast<double>(points.size()));
}

// The surface around an interior feature point: its own plane and, at a crease, the other
// plane with their intersection line (through `line_point`, the line's point nearest the
// feature point, along `line`; `away` lies in the own plane, across the line, towards the
// other plane's points).
struct SurfaceModel {
    Plane own;
    bool crease = false;
    Plane other;
    Eigen::Vector3d line_point = Eigen::Vector3d::Zero();
    Eigen::Vector3d line = Eigen::Vector3d::Zero();
    Eigen::Vector3d away = Eigen::Vector3d::Zero();
};

class FeatureDetector {
  public:
    // `radius` is the detector's (gamma), `model_radius` the one the planes are fitted in
    // (gamma_max, the projector's radius of 3.1), `flatness` the RMS distance from its plane
    // a face's points may have (metres).
    FeatureDetector(const InsertionState& state, double radius, double model_radius,
                    double flatness, double sigma_g, double theta_c)
        : state_(state),
          radius_(radius),
          model_radius_(model_radius),
          flatness_(flatness),
          cos_sigma_g_(std::cos(sigma_g)),
          theta_c_(theta_c),
          coincident_sq_(std::pow(kCoincidentFraction * radius, 2)) {}

    // Interior p: N^sn_gamma(p) keeps the interior neighbours with 1 - <n_p, n_i> <
    // 1 - cos sigma_g. Its largest angular gap must exceed both theta_c and the largest gap of
    // the whole N_gamma(p) (a gap that sampling left open is not a feature), and the model
    // must confirm it (fit_model). On noisy input the first part alone passes wherever a
    // neighbour's normal strays.
    bool near_surface_feature(std::size_t p) {
        const Eigen::Vector3d centre = state_.positions()[p];
        const Eigen::Vector3d normal = state_.normals()[p];
        if (!is_unit_vector(normal)) return false;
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
        if (!(filtered > gaps_.largest() + kGapTolerance)) return false;
        if (!fit_model(p)) return false;
        return model_.crease || beside_flat_rim(centre, frame);
    }

    // Where an insertion around the last point that passed near_surface_feature lands: the
    // base point projected on the own plane, with that plane's normal. Refused past the crease
    // line (the other face's feature points fill that side, on their plane), and farther than
    // gamma from the crease line or, at a rim, from every boundary point.
    bool place(const Eigen::Vector3d& base, Eigen::Vector3d& point, Eigen::Vector3d& normal) const {
        point = model_.own.project(base);
        normal = model_.own.normal;
        if (model_.crease) {
            const Eigen::Vector3d offset = point - model_.line_point;
            if (offset.dot(model_.away) > 0.0) return false;
            return (offset - offset.dot(model_.line) * model_.line).norm() <= radius_;
        }
        state_.neighbours(point, radius_, band_);
        for (const Neighbour& nb : band_) {
            if (is_boundary(state_.cloud().labels[nb.index])) return true;
        }
        return false;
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
        if (!is_unit_vector(direction) || !is_unit_vector(normal)) return false;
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
    // A rim beside p (boundary points are left out of N^sn_gamma, so the interior next to a
    // rim shows a gap): p has a boundary neighbour within gamma, its interior neighbours alone,
    // whatever their normals, leave a gap over theta_c, and the boundary points within the
    // model radius (found_ holds them after fit_model) lie on p's own plane, as flat as its
    // face. Boundary points scattered in height (vegetation, clutter) are no rim.
    bool beside_flat_rim(const Eigen::Vector3d& centre, const TangentFrame& frame) {
        interior_.clear();
        for (const Neighbour& nb : all_) {
            if (!is_boundary(state_.cloud().labels[nb.index])) interior_.push_back(nb);
        }
        if (interior_.size() == all_.size()) return false;
        gaps_.compute(centre, frame, state_.positions(), interior_, coincident_sq_);
        if (!(gaps_.largest() > theta_c_ + kGapTolerance)) return false;
        rim_.clear();
        for (const Neighbour& nb : found_) {
            if (is_boundary(state_.cloud().labels[nb.index])) {
                rim_.push_back(state_.positions()[nb.index]);
            }
        }
        return !rim_.empty() && rms_distance(rim_, model_.own) <= flatness_;
    }

    // Fits the model of p from its interior neighbours within model_radius_: the own plane
    // through those with p's normal (and p), the other plane through the rest. Returns false
    // when the own plane has fewer than kMinPlanePoints points, strays more than sigma_g from
    // n_p (n_p then disagrees with the positions around p) or is not flat. A crease
    // (model_.crease): the other plane from kMinPlanePoints points at least, flat, more than
    // sigma_g from the own, the line where they meet within gamma of p.
    bool fit_model(std::size_t p) {
        const Eigen::Vector3d centre = state_.positions()[p];
        const Eigen::Vector3d normal = state_.normals()[p];
        state_.neighbours(centre, model_radius_, found_);
        own_.clear();
        other_.clear();
        for (const Neighbour& nb : found_) {
            if (is_boundary(state_.cloud().labels[nb.index])) continue;
            const bool same = 1.0 - normal.dot(state_.normals()[nb.index]) < 1.0 - cos_sigma_g_;
            (same || nb.index == p ? own_ : other_).push_back(state_.positions()[nb.index]);
        }
        model_.crease = false;
        if (own_.size() < kMinPlanePoints) return false;
        model_.own = fit_plane(own_, normal);
        if (model_.own.normal.dot(normal) < cos_sigma_g_) return false;
        if (rms_distance(own_, model_.own) > flatness_) return false;
        if (other_.size() < kMinPlanePoints) return true;
        model_.other = fit_plane(other_, normal);
        const Eigen::Vector3d& a = model_.own.normal;
        const Eigen::Vector3d& b = model_.other.normal;
        if (rms_distance(other_, model_.other) > flatness_ || !(a.dot(b) < cos_sigma_g_)) {
            return true;
        }
        model_.line = a.cross(b).normalized();
        // On both planes, and level with p along the line.
        Eigen::Matrix3d rows;
        rows.row(0) = a.transpose();
        rows.row(1) = b.transpose();
        rows.row(2) = model_.line.transpose();
        const Eigen::Vector3d values(a.dot(model_.own.point), b.dot(model_.other.point),
                                     model_.line.dot(centre));
        model_.line_point = rows.fullPivLu().solve(values);
        model_.away = model_.line.cross(a);
        if (model_.away.dot(model_.other.point - model_.line_point) < 0.0) {
            model_.away = -model_.away;
        }
        model_.crease = (model_.line_point - centre).norm() <= radius_;
        return true;
    }

    const InsertionState& state_;
    double radius_, model_radius_, flatness_, cos_sigma_g_, theta_c_, coincident_sq_;
    std::vector<Neighbour> found_, all_, similar_, interior_;
    mutable std::vector<Neighbour> band_;
    std::vector<Eigen::Vector3d> own_, other_, rim_;
    AngularGaps gaps_;
    SurfaceModel model_;
};

// Fills around an interior feature point on its model, fitted when the point's turn comes
// (points inserted before it are part of its neighbourhood by then); a point whose
// neighbourhood no longer shows the feature is left as it is.
class ModelGapFiller {
  public:
    ModelGapFiller(InsertionState& state, const GapFillRule& rule, FeatureDetector& detector)
        : detector_(detector),
          filler_(
              state, rule,
              [this](const Eigen::Vector3d& base, Eigen::Vector3d& point, Eigen::Vector3d& normal) {
                  return detector_.place(base, point, normal);
              }) {}

    void fill(std::size_t p, PassCounts& counts) {
        if (detector_.near_surface_feature(p)) filler_.fill(p, counts);
    }

  private:
    FeatureDetector& detector_;
    SurfaceGapFiller filler_;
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
    const double flatness = kFeatureFlatnessFraction * interior.radius;
    FeatureDetector surface_test(state, detect_radius, interior.radius_max, flatness, sigma_g,
                                 interior.theta_c);
    FeatureDetector line_test(state, detect_radius, interior.radius_max, flatness, sigma_g,
                              boundary.theta_c);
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

    // The filler's own detector: its model must outlive the test of the points it joins.
    FeatureDetector model_test(state, detect_radius, interior.radius_max, flatness, sigma_g,
                               interior.theta_c);
    ModelGapFiller surface(state, interior, model_test);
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
