// The public up-sampling functions (algorithm.md section 3): validate once, turn the parameters
// into the backend's gap-filling rules (radians, derived radii), time the pass and report it.

#include <algorithm>

#include "core/constants.hpp"
#include "core/timing.hpp"
#include "core/validation.hpp"
#include "lidar_refine/error.hpp"
#include "lidar_refine/stages.hpp"
#include "pipeline/compute_backend.hpp"

namespace lidar_refine {
namespace {

void require_upsampling(const UpsamplingParams& params) {
    params.validate();
    require_resolved("upsampling.gamma", params.gamma);
    require_resolved("upsampling.gamma_max", params.gamma_max);
}

// Normals and labels always; roof blocks for the boundary passes.
void require_cloud(const PointCloud& cloud, bool blocks, const std::string& stage) {
    validate_point_cloud(cloud, stage);
    require_normals(cloud, stage);
    require_labels(cloud, stage);
    if (blocks) require_roof_blocks(cloud, stage);
}

void require_directions(const PointCloud& cloud, const std::vector<Eigen::Vector3d>& directions,
                        const std::string& stage) {
    if (directions.size() > cloud.size()) {
        throw InputError(stage + ": " + std::to_string(directions.size()) +
                         " boundary directions for " + std::to_string(cloud.size()) + " points");
    }
    for (std::size_t i = 0; i < directions.size(); ++i) {
        if (!directions[i].allFinite()) {
            throw InputError(stage + ": point " + std::to_string(i) +
                             " has a non-finite boundary direction");
        }
    }
}

// The reach the bilateral projector (D9) and feature enhancing keep: gamma_max up to its
// default, 2 gamma. A wider gamma_max only lets interior end points lie farther away; a
// projector as wide made up-sampling at 3 gamma 1.4x slower (docs/decisions.md, "End-point
// reach").
double kept_reach(const UpsamplingParams& params) {
    return std::min(params.gamma_max, kDefaultReachInGamma * params.gamma);
}

GapFillRule make_rule(const UpsamplingParams& params, double radius, PointLabel label) {
    GapFillRule rule;
    rule.radius = radius;
    // The paper keeps gamma_max (= beta s) for the enhancing radius gamma_e too; a shell
    // scaled with gamma_e could not reach neighbours about gamma apart.
    rule.radius_max = params.gamma_max;
    rule.theta_c = degrees_to_radians(params.theta_c_deg);
    rule.theta_min = degrees_to_radians(params.theta_min_deg);
    rule.sigma_g = degrees_to_radians(params.sigma_g_deg);
    rule.cap = params.max_insertions_per_point;
    rule.label = label;
    return rule;
}

// The pass's progress for `sink` as stage `stage`; empty without a sink.
PassProgress pass_progress(const ProgressSink& sink, const std::string& stage) {
    if (!sink) return {};
    return [sink, stage](double fraction) { sink(stage, fraction); };
}

UpsamplingReport make_report(const std::string& name, const PassCounts& counts, double seconds) {
    UpsamplingReport report;
    report.name = name;
    report.visited = counts.visited;
    report.inserted = counts.inserted;
    report.capped = counts.capped;
    report.skipped_gaps = counts.skipped_gaps;
    report.rounds = counts.rounds;
    report.seconds = seconds;
    return report;
}

}  // namespace

PassCounts& PassCounts::operator+=(const PassCounts& other) {
    visited += other.visited;
    inserted += other.inserted;
    capped += other.capped;
    skipped_gaps += other.skipped_gaps;
    rounds.insert(rounds.end(), other.rounds.begin(), other.rounds.end());
    return *this;
}

UpsamplingReport upsample_interior(PointCloud& cloud, const UpsamplingParams& params,
                                   Backend& backend, const ProgressSink& progress) {
    const auto start = Clock::now();
    require_upsampling(params);
    require_cloud(cloud, false, "upsample_interior");
    PassCounts counts;
    if (!cloud.empty()) {
        auto rule = make_rule(params, params.gamma, PointLabel::kInsertedInterior);
        rule.min_separation = params.min_separation * params.gamma;
        rule.projector_radius = kept_reach(params);
        if (params.separation_height > 0.0) {
            rule.separation_height =
                std::max(params.separation_height, params.min_separation) * params.gamma;
        }
        rule.progress = pass_progress(progress, "interior_upsampling");
        counts = passes_of(backend).upsample_interior(cloud, rule);
    }
    return make_report("interior_upsampling", counts, seconds_since(start));
}

UpsamplingReport upsample_boundary(PointCloud& cloud, std::vector<Eigen::Vector3d>& directions,
                                   const UpsamplingParams& params, Backend& backend,
                                   const ProgressSink& progress) {
    const auto start = Clock::now();
    require_upsampling(params);
    require_cloud(cloud, true, "upsample_boundary");
    require_directions(cloud, directions, "upsample_boundary");
    PassCounts counts;
    if (!cloud.empty()) {
        GapFillRule rule = make_rule(params, params.gamma, PointLabel::kInsertedBoundary);
        rule.progress = pass_progress(progress, "boundary_upsampling");
        counts = passes_of(backend).upsample_boundary(cloud, directions, rule);
    }
    directions.resize(cloud.size(), Eigen::Vector3d::Zero());
    return make_report("boundary_upsampling", counts, seconds_since(start));
}

EnhanceReport enhance_features(PointCloud& cloud, std::vector<Eigen::Vector3d>& directions,
                               const UpsamplingParams& params, const FeatureEnhanceParams& enhance,
                               Backend& backend, const ProgressSink& progress) {
    const auto start = Clock::now();
    require_upsampling(params);
    enhance.validate();
    require_resolved("enhance.gamma_enhance", enhance.gamma_enhance);
    if (!(enhance.gamma_enhance < params.gamma)) {
        throw InvalidParameter(
            "params: enhance.gamma_enhance = " + format_value(enhance.gamma_enhance) +
            " is outside (0, gamma) with gamma = " + format_value(params.gamma));
    }
    require_cloud(cloud, true, "enhance_features");
    require_directions(cloud, directions, "enhance_features");
    EnhanceReport report;
    report.interior.name = "interior_enhancing";
    report.boundary.name = "boundary_enhancing";
    if (enhance.enabled && !cloud.empty()) {
        auto rule = make_rule(params, enhance.gamma_enhance, PointLabel::kInsertedFeature);
        // Enhancing fills at gamma_e near features, where gaps are short.
        rule.radius_max = kept_reach(params);
        rule.min_separation = enhance.min_separation * enhance.gamma_enhance;
        rule.progress = pass_progress(progress, "feature_enhancing");
        const FeatureCounts counts = passes_of(backend).enhance_features(
            cloud, directions, params.gamma, degrees_to_radians(params.sigma_g_deg), rule, rule);
        report.interior_features = counts.interior_features;
        report.detection_seconds = counts.detection_seconds;
        report.boundary_features = counts.boundary_features;
        report.interior = make_report("interior_enhancing", counts.interior,
                                      counts.detection_seconds + counts.interior_seconds);
        report.boundary =
            make_report("boundary_enhancing", counts.boundary, counts.boundary_seconds);
    }
    directions.resize(cloud.size(), Eigen::Vector3d::Zero());
    report.seconds = seconds_since(start);
    return report;
}

}  // namespace lidar_refine
