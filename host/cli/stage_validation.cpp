// The stages in the order run_smoothing_step and refine_point_cloud chain them, each through its
// public stage function (stages.hpp), which builds the same neighbour lists the pipeline does.
// The Morton sort of the pipeline is left out: it changes no result, and without it every index
// reported is the input's.

#include "cli/stage_validation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "cli/equivalence_rules.hpp"
#include "core/timing.hpp"
#include "lidar_refine/error.hpp"
#include "lidar_refine/stages.hpp"
#include "neighbours/stage_lists.hpp"
#include "pipeline/duplicate_collapse.hpp"
#include "pipeline/equivalence_tolerances.hpp"
#include "pipeline/upsampling_outcome.hpp"

namespace lidar_refine::cli {
namespace {

using equivalence::kAngleToleranceDeg;

template <typename Body>
double timed(Body&& body) {
    const auto start = Clock::now();
    body();
    return seconds_since(start);
}

// Directions compared as lines; an interior point has (0, 0, 0), so a zero on one side only is
// as wrong as a direction can be.
double direction_difference_deg(const Eigen::Vector3d& reference, const Eigen::Vector3d& other) {
    const bool zero_ref = reference.isZero(0.0), zero_other = other.isZero(0.0);
    if (zero_ref && zero_other) return 0.0;
    if (zero_ref != zero_other) return 90.0;
    return line_angle_between_deg(reference, other);
}

double normal_difference_deg(const Eigen::Vector3d& reference, const Eigen::Vector3d& other) {
    if (std::abs(reference.z()) < equivalence::kHorizontalNormalZ) {
        return line_angle_between_deg(reference, other);
    }
    return angle_between_deg(reference, other);
}

std::vector<std::uint8_t> boundary_flags(const PointCloud& cloud) {
    std::vector<std::uint8_t> flags(cloud.size(), 0);
    for (std::size_t i = 0; i < cloud.size(); ++i) flags[i] = is_boundary(cloud.labels[i]) ? 1 : 0;
    return flags;
}

// The chain of stages: `base_` holds the reference's output so far, the input of the next stage.
class StageChain {
  public:
    StageChain(PointCloud base, const RefineParams& resolved, double spacing,
               ComputeBackend& reference, ComputeBackend& candidate,
               const StagePerturbation& perturb, std::vector<StageComparison>& rows,
               std::vector<HostStage>& host_stages)
        : base_(std::move(base)),
          p_(resolved),
          s_(spacing),
          reference_(reference),
          candidate_(candidate),
          perturb_(perturb),
          rows_(rows),
          host_stages_(host_stages) {}

    void run(const RefineSteps& steps);

  private:
    PointCloud base_;
    std::vector<Eigen::Vector3d> directions_;
    RefineParams p_;
    double s_;
    ComputeBackend& reference_;
    ComputeBackend& candidate_;
    const StagePerturbation& perturb_;
    std::vector<StageComparison>& rows_;
    std::vector<HostStage>& host_stages_;

    double position_tolerance_mm() const { return equivalence::kPositionTolerance * s_ * 1e3; }
    void perturb(const std::string& stage, PointCloud& candidate) {
        std::vector<Eigen::Vector3d> directions = directions_;
        if (perturb_) perturb_(stage, candidate, directions);
    }
    void perturb_directions(const std::string& stage, std::vector<Eigen::Vector3d>& directions) {
        PointCloud candidate = base_;
        if (perturb_) perturb_(stage, candidate, directions);
    }
    void add_positions(StageTally& tally, const PointCloud& ref, const PointCloud& other) const;
    void add_normals(StageTally& tally, const PointCloud& ref, const PointCloud& other) const;

    void normal_estimation();
    void roof_blocks();
    void boundary_detection();
    void normal_smoothing();
    void position_smoothing();
    void boundary_directions(bool smooth);
    void boundary_positions(bool keep_chain);
    void interior_follow(const PointCloud& moved);
    void upsampling(const std::string& name, bool enhance);
    void compare_outcomes(const std::string& name, const PointCloud& ref, const PointCloud& other,
                          double ref_s, double other_s);
};

void StageChain::run(const RefineSteps& steps) {
    normal_estimation();
    roof_blocks();
    boundary_detection();
    if (steps.smooth) {
        normal_smoothing();
        position_smoothing();
    }
    boundary_directions(steps.smooth);
    const bool upsample = steps.upsample || (steps.enhance && p_.enhance.enabled);
    if (steps.smooth) boundary_positions(upsample);
    if (steps.upsample) {
        upsampling("interior_upsampling", false);
        upsampling("boundary_upsampling", false);
    }
    if (steps.enhance && p_.enhance.enabled) upsampling("feature_enhancing", true);
}

void StageChain::add_positions(StageTally& tally, const PointCloud& ref,
                               const PointCloud& other) const {
    for (std::size_t i = 0; i < ref.size(); ++i) {
        tally.add(Quantity::kPosition, i, (ref.positions[i] - other.positions[i]).norm() * 1e3,
                  position_tolerance_mm(), ref.origin + ref.positions[i],
                  other.origin + other.positions[i]);
    }
}

void StageChain::add_normals(StageTally& tally, const PointCloud& ref,
                             const PointCloud& other) const {
    for (std::size_t i = 0; i < ref.size(); ++i) {
        tally.add(Quantity::kNormal, i, normal_difference_deg(ref.normals[i], other.normals[i]),
                  kAngleToleranceDeg, ref.normals[i], other.normals[i]);
    }
}

// Both backends get the lists the smoothing step builds for this stage.
void StageChain::normal_estimation() {
    const NeighbourLists lists = radius_or_knn_lists(base_.positions, p_.normals.radius,
                                                     static_cast<std::size_t>(p_.normals.k));
    PointCloud ref = base_, other = base_;
    const double ref_s =
        timed([&] { reference_.estimate_normals(base_.positions, lists, ref.normals); });
    const double other_s =
        timed([&] { candidate_.estimate_normals(base_.positions, lists, other.normals); });
    perturb("normal_estimation", other);
    const std::vector<bool> ties = plane_choice_ties(
        base_.positions, lists, equivalence::kPlaneScoreBand * s_ * s_, kAngleToleranceDeg);
    StageTally tally("normal_estimation", base_.positions, base_.origin);
    for (std::size_t i = 0; i < base_.size(); ++i) {
        if (ties[i]) {
            tally.exclude();
            continue;
        }
        tally.add(Quantity::kNormal, i, normal_difference_deg(ref.normals[i], other.normals[i]),
                  kAngleToleranceDeg, ref.normals[i], other.normals[i]);
    }
    StageComparison row = tally.finish(ref_s, other_s);
    // As the smoothing step does: the input's usable normals (unit length, validate_point_cloud
    // refused non-finite ones) win over the estimate.
    if (base_.has_normals()) {
        row.note = "the input has normals: later stages keep its usable ones";
        for (std::size_t i = 0; i < base_.size(); ++i) {
            const double length = base_.normals[i].stableNorm();
            if (length > 1e-12) ref.normals[i] = base_.normals[i] / length;
        }
    }
    base_.normals = std::move(ref.normals);
    rows_.push_back(std::move(row));
}

void StageChain::roof_blocks() {
    const double seconds = timed([&] { compute_roof_blocks(base_, p_.boundary); });
    host_stages_.push_back({"roof_blocks", seconds});
}

void StageChain::boundary_detection() {
    PointCloud ref = base_, other = base_;
    BoundaryDetection r, o;
    const double ref_s = timed([&] { r = detect_boundary(ref, p_.boundary, reference_); });
    const double other_s = timed([&] { o = detect_boundary(other, p_.boundary, candidate_); });
    perturb("boundary_detection", other);
    StageTally tally("boundary_detection", base_.positions, base_.origin);
    for (std::size_t i = 0; i < base_.size(); ++i) {
        // The neighbourhood precedes every decision: its size must match for every point.
        tally.add_decision(Quantity::kNeighbourCount, i, r.kept_count[i], o.kept_count[i]);
        if (boundary_decision_is_borderline(r, p_.boundary, i)) {
            tally.exclude();
            continue;
        }
        tally.add_decision(Quantity::kLabel, i, is_boundary(ref.labels[i]) ? 1.0 : 0.0,
                           is_boundary(other.labels[i]) ? 1.0 : 0.0);
    }
    rows_.push_back(tally.finish(ref_s, other_s));
    base_.labels = std::move(ref.labels);
}

void StageChain::normal_smoothing() {
    PointCloud ref = base_, other = base_;
    const double ref_s = timed([&] { smooth_normals(ref, p_.normal_smoothing, reference_); });
    const double other_s = timed([&] { smooth_normals(other, p_.normal_smoothing, candidate_); });
    perturb("normal_smoothing", other);
    StageTally tally("normal_smoothing", base_.positions, base_.origin);
    add_normals(tally, ref, other);
    rows_.push_back(tally.finish(ref_s, other_s));
    base_.normals = std::move(ref.normals);
}

void StageChain::position_smoothing() {
    PointCloud ref = base_, other = base_;
    const double ref_s = timed([&] { smooth_positions(ref, p_.position_smoothing, reference_); });
    const double other_s =
        timed([&] { smooth_positions(other, p_.position_smoothing, candidate_); });
    perturb("position_smoothing", other);
    StageTally tally("position_smoothing", base_.positions, base_.origin);
    add_positions(tally, ref, other);
    rows_.push_back(tally.finish(ref_s, other_s));
    base_.positions = std::move(ref.positions);
}

void StageChain::boundary_directions(bool smooth) {
    auto compare = [&](const std::string& name, const std::vector<Eigen::Vector3d>& ref,
                       std::vector<Eigen::Vector3d>& other, double ref_s, double other_s) {
        perturb_directions(name, other);
        StageTally tally(name, base_.positions, base_.origin);
        for (std::size_t i = 0; i < base_.size(); ++i) {
            tally.add(Quantity::kDirection, i, direction_difference_deg(ref[i], other[i]),
                      kAngleToleranceDeg, ref[i], other[i]);
        }
        rows_.push_back(tally.finish(ref_s, other_s));
    };
    std::vector<Eigen::Vector3d> ref, other;
    double ref_s = timed(
        [&] { ref = estimate_boundary_directions(base_, p_.boundary_direction, reference_); });
    double other_s = timed(
        [&] { other = estimate_boundary_directions(base_, p_.boundary_direction, candidate_); });
    compare("boundary_direction_estimation", ref, other, ref_s, other_s);
    directions_ = ref;
    if (!smooth) return;
    const auto& params = p_.boundary_direction_smoothing;
    other = ref;
    ref_s = timed([&] { smooth_boundary_directions(base_, ref, params, reference_); });
    other_s = timed([&] { smooth_boundary_directions(base_, other, params, candidate_); });
    compare("boundary_direction_smoothing", ref, other, ref_s, other_s);
    directions_ = std::move(ref);
}

// As the equivalence test: the boundary passes without the follow-up, then one follow-up pass
// on their total move, each compared on its own. The chain then takes the pipeline's own result
// (the follow-up after every pass) when a later stage needs it.
void StageChain::boundary_positions(bool keep_chain) {
    InteriorFollowParams no_follow = p_.interior_follow;
    no_follow.enabled = false;
    const auto& params = p_.boundary_position_smoothing;
    PointCloud ref = base_, other = base_;
    const double ref_s =
        timed([&] { smooth_boundary_positions(ref, directions_, params, no_follow, reference_); });
    const double other_s = timed(
        [&] { smooth_boundary_positions(other, directions_, params, no_follow, candidate_); });
    perturb("boundary_position_smoothing", other);
    StageTally tally("boundary_position_smoothing", base_.positions, base_.origin);
    add_positions(tally, ref, other);
    rows_.push_back(tally.finish(ref_s, other_s));
    if (p_.interior_follow.enabled) interior_follow(ref);
    if (keep_chain) {
        smooth_boundary_positions(base_, directions_, params, p_.interior_follow, reference_);
    }
}

void StageChain::interior_follow(const PointCloud& moved) {
    const std::vector<Eigen::Vector3d>& before = base_.positions;
    const NeighbourLists lists =
        interior_to_boundary_lists(before, boundary_flags(base_), p_.interior_follow.radius);
    PointCloud ref = base_, other = base_;
    std::vector<std::uint8_t> ref_followed, other_followed;
    const double ref_s = timed([&] {
        reference_.follow_interior(before, moved.positions, lists, ref.positions, ref_followed);
    });
    const double other_s = timed([&] {
        candidate_.follow_interior(before, moved.positions, lists, other.positions, other_followed);
    });
    perturb("interior_follow", other);
    StageTally tally("interior_follow", before, base_.origin);
    const double band = equivalence::kPositionTolerance * s_;
    for (std::size_t q = 0; q < base_.size(); ++q) {
        if (follow_decision_is_borderline(before, moved.positions, lists, q, band)) {
            tally.exclude();
            continue;
        }
        tally.add(Quantity::kPosition, q, (ref.positions[q] - other.positions[q]).norm() * 1e3,
                  position_tolerance_mm(), ref.world(q), other.world(q));
        tally.add_decision(Quantity::kLabel, q, ref_followed[q], other_followed[q]);
    }
    rows_.push_back(tally.finish(ref_s, other_s));
}

// An up-sampling pass grows the cloud. The points it had stay as they were on both sides. The
// engine visits the points in colour passes, another order than the reference's, so the passes
// are compared by outcome (pipeline/upsampling_outcome.hpp).
void StageChain::upsampling(const std::string& name, bool enhance) {
    PointCloud ref = base_, other = base_;
    std::vector<Eigen::Vector3d> ref_dirs = directions_, other_dirs = directions_;
    auto run = [&](PointCloud& cloud, std::vector<Eigen::Vector3d>& dirs, Backend& backend) {
        if (enhance) {
            enhance_features(cloud, dirs, p_.upsampling, p_.enhance, backend);
        } else if (name == "interior_upsampling") {
            upsample_interior(cloud, p_.upsampling, backend);
        } else {
            upsample_boundary(cloud, dirs, p_.upsampling, backend);
        }
    };
    const double ref_s = timed([&] { run(ref, ref_dirs, reference_); });
    const double other_s = timed([&] { run(other, other_dirs, candidate_); });
    if (perturb_) perturb_(name, other, other_dirs);
    compare_outcomes(name, ref, other, ref_s, other_s);
    base_ = std::move(ref);
    directions_ = std::move(ref_dirs);
}

void StageChain::compare_outcomes(const std::string& name, const PointCloud& ref,
                                  const PointCloud& other, double ref_s, double other_s) {
    StageTally tally(name, ref.positions, ref.origin);
    const std::size_t before = base_.size();
    for (std::size_t i = 0; i < before && i < other.size(); ++i) {
        tally.add(Quantity::kPosition, i, (ref.positions[i] - other.positions[i]).norm() * 1e3,
                  position_tolerance_mm(), ref.world(i), other.world(i));
    }
    const UpsamplingOutcome ref_outcome = measure_upsampling_outcome(ref, before);
    const UpsamplingOutcome other_outcome = measure_upsampling_outcome(other, before);
    const double gamma = p_.upsampling.gamma;
    // The line pass keeps half of gamma from every point (algorithm.md 3.2), the surface pass
    // its minimum separation; enhancing both at gamma_e, so the smaller of the two there.
    const double gamma_e = p_.enhance.gamma_enhance;
    double separation = p_.upsampling.min_separation * gamma;
    if (name == "boundary_upsampling") separation = 0.5 * gamma;
    if (name == "feature_enhancing")
        separation = std::min(0.5, p_.enhance.min_separation) * gamma_e;
    const std::string why = compare_upsampling_outcomes(ref_outcome, other_outcome, separation,
                                                        p_.upsampling.gamma_max);
    if (!why.empty()) tally.fail(why);
    StageComparison row = tally.finish(ref_s, other_s);
    char note[160];
    std::snprintf(note, sizeof note,
                  "compared by outcome (colour passes): inserted %zu, reference %zu; closest "
                  "pair %.3f m",
                  other_outcome.inserted, ref_outcome.inserted, other_outcome.closest_pair);
    row.note = why.empty() ? note : why;
    rows_.push_back(row);
}

}  // namespace

bool ValidationResult::passed() const {
    for (const auto& stage : stages) {
        if (!stage.passed) return false;
    }
    return !stages.empty();
}

ValidationResult validate_stages(const PointCloud& cloud, const RefineParams& params,
                                 const RefineSteps& steps, ComputeBackend& reference,
                                 ComputeBackend& candidate, const StagePerturbation& perturb) {
    params.validate();
    validate_point_cloud(cloud, "validate");
    ValidationResult result;
    result.reference_backend = reference.name();
    result.candidate_backend = candidate.name();
    result.points = cloud.size();
    PointCloud work = cloud;
    const DuplicateCollapse collapse(work);
    result.duplicates = collapse.duplicates();
    SpacingEstimate spacing;
    const double spacing_s = timed([&] { spacing = estimate_spacing(work, params.spacing); });
    result.host_stages.push_back({"spacing", spacing_s});
    result.spacing = spacing.spacing;
    if (!(spacing.spacing > 0.0)) {
        throw InputError("validate: the cloud has fewer than 2 distinct points; no stage runs");
    }
    StageChain chain(std::move(work), params.resolve(spacing.spacing), spacing.spacing, reference,
                     candidate, perturb, result.stages, result.host_stages);
    chain.run(steps);
    if (result.duplicates > 0) {
        const std::vector<std::size_t> input_index = collapse.representative_inputs();
        for (auto& stage : result.stages) {
            for (auto& point : stage.worst) {
                if (point.index < input_index.size()) point.index = input_index[point.index];
            }
        }
    }
    return result;
}

}  // namespace lidar_refine::cli
