#include "cli/refine_report.hpp"

#include <cstdio>

#include "cli/json_writer.hpp"
#include "lidar_refine/io.hpp"
#include "lidar_refine/opencl.hpp"

namespace lidar_refine::cli {
namespace {

void write_params(JsonWriter& json, const RefineParams& p) {
    json.begin_object("parameters");
    json.field("spacing_m", p.spacing.spacing).field("spacing_cell_factor", p.spacing.cell_factor);
    json.field("normal_k", p.normals.k).field("normal_radius_m", p.normals.radius);
    json.field("beta", p.boundary.beta)
        .field("boundary_radius_m", p.boundary.radius)
        .field("height_tolerance_m", p.boundary.height_tolerance)
        .field("theta_c_deg", p.boundary.theta_c_deg)
        .field("boundary_min_neighbours", p.boundary.min_neighbours)
        .field("boundary_centroid_offset", p.boundary.centroid_offset);
    json.field("normal_smoothing_radius_m", p.normal_smoothing.radius)
        .field("normal_smoothing_sigma_f_m", p.normal_smoothing.sigma_f)
        .field("sigma_g_deg", p.normal_smoothing.sigma_g_deg)
        .field("normal_iterations", p.normal_smoothing.iterations);
    json.field("position_smoothing_radius_m", p.position_smoothing.radius)
        .field("position_iterations", p.position_smoothing.iterations);
    json.field("boundary_direction_k", p.boundary_direction.k)
        .field("boundary_direction_radius_m", p.boundary_direction_smoothing.radius)
        .field("boundary_direction_iterations", p.boundary_direction_smoothing.iterations);
    json.field("boundary_position_radius_m", p.boundary_position_smoothing.radius)
        .field("boundary_position_iterations", p.boundary_position_smoothing.iterations)
        .field("interior_follow", p.interior_follow.enabled)
        .field("interior_follow_radius_m", p.interior_follow.radius)
        .field("boundary_push", p.boundary_push.fraction)
        .field("boundary_push_window_m", p.boundary_push.window);
    json.field("gamma_m", p.upsampling.gamma)
        .field("gamma_max_m", p.upsampling.gamma_max)
        .field("gamma_enhance_m", p.enhance.gamma_enhance)
        .field("theta_min_deg", p.upsampling.theta_min_deg)
        .field("max_insertions_per_point", p.upsampling.max_insertions_per_point)
        .field("min_separation", p.upsampling.min_separation)
        .field("separation_height", p.upsampling.separation_height)
        .field("enhance_min_separation", p.enhance.min_separation);
    json.end_object();
}

void write_upsampling(JsonWriter& json, const UpsamplingReport& u, const char* step) {
    json.begin_object()
        .field("name", u.name.empty() ? std::string(step) : u.name)
        .field("step", step)
        .field("seconds", u.seconds)
        .field("visited", u.visited)
        .field("inserted", u.inserted)
        .field("capped", u.capped)
        .field("skipped_gaps", u.skipped_gaps);
    // The engine's sweeps; absent where the pass ran serially.
    if (!u.rounds.empty()) {
        json.begin_array("rounds");
        for (const UpsamplingRound& round : u.rounds) {
            json.begin_object()
                .field("launches", round.launches)
                .field("inserted", round.inserted)
                .field("seconds", round.seconds)
                .end_object();
        }
        json.end_array();
    }
    json.end_object();
}

}  // namespace

std::string format_refine_report(const RefineRun& run) {
    const RefineReport& r = run.refine;
    const SmoothingReport& s = r.smoothing;
    JsonWriter json;
    json.begin_object();
    json.field("input", run.input_path).field("output", run.output_path);
    json.field("input_points", run.input_points)
        .field("refined_points", run.selected_points)
        .field("output_points", run.output_points)
        .field("inserted_points", run.output_points - run.input_points);
    json.begin_object("table3")
        .field("input_points", r.input_points)
        .field("smoothing_seconds", r.smoothing_seconds)
        .field("upsampling_seconds", r.upsampling_seconds)
        .field("points_after_upsampling", r.upsampled_points)
        .field("enhancing_seconds", r.enhancing_seconds)
        .field("output_points", r.output_points)
        .end_object();
    json.field("backend", s.backend);
    json.field("spacing_m", s.spacing)
        .field("spacing_estimated", s.spacing_estimated)
        .field("duplicate_points", s.duplicates)
        .field("normals_estimated", s.normals_estimated)
        .field("normals_normalised", s.normals_normalised)
        .field("normals_reestimated", s.normals_reestimated)
        .field("roof_blocks", s.roof_blocks)
        .field("boundary_points", s.boundary_points)
        .field("boundary_moved", s.boundary_moved)
        .field("interior_followed", s.interior_followed)
        .field("boundary_pushed", s.boundary_pushed);
    json.field("steps_run", std::string(r.smoothed ? "smooth " : "") +
                                (r.upsampled ? "upsample " : "") + (r.enhanced ? "enhance" : ""));
    json.field("parameters_resolved", s.spacing > 0.0);
    write_params(json, r.params);
    json.begin_array("stages");
    json.begin_object().field("name", "read").field("seconds", run.read_seconds).end_object();
    for (const auto& stage : s.stages) {
        json.begin_object()
            .field("name", stage.name)
            .field("step", "smooth")
            .field("seconds", stage.seconds)
            .field("iterations", stage.iterations)
            .field("points", stage.points)
            .field("changed", stage.changed)
            .end_object();
    }
    if (r.upsampled) {
        write_upsampling(json, r.interior_upsampling, "upsample");
        write_upsampling(json, r.boundary_upsampling, "upsample");
    }
    if (r.enhanced) {
        json.begin_object()
            .field("name", "feature_detection")
            .field("step", "enhance")
            .field("interior_features", r.enhancing.interior_features)
            .field("boundary_features", r.enhancing.boundary_features)
            // Not "seconds": it is part of interior_enhancing's, and scripts sum those.
            .field("detection_seconds", r.enhancing.detection_seconds)
            .end_object();
        write_upsampling(json, r.enhancing.interior, "enhance");
        write_upsampling(json, r.enhancing.boundary, "enhance");
    }
    json.begin_object().field("name", "write").field("seconds", run.write_seconds).end_object();
    json.end_array();
    json.end_object();
    return json.text() + "\n";
}

void write_refine_report(const std::string& path, const RefineRun& run) {
    write_file_atomically(path, format_refine_report(run));
}

namespace {

std::string auto_reference_note() {
    return ": auto takes it below " + std::to_string(auto_cpu_engine_minimum_points()) +
           " points on a CPU device";
}

}  // namespace

void print_refine_summary(const RefineRun& run) {
    const RefineReport& r = run.refine;
    const SmoothingReport& s = r.smoothing;
    std::printf("refine: %s: %zu points, %zu refined (%s backend%s)\n", run.input_path.c_str(),
                run.input_points, run.selected_points, s.backend.c_str(),
                run.auto_chose_reference ? auto_reference_note().c_str() : "");
    std::printf("  spacing %.4g m%s, %zu roof blocks, %zu boundary points, %zu duplicates\n",
                s.spacing, s.spacing_estimated ? " (estimated)" : "", s.roof_blocks,
                s.boundary_points, s.duplicates);
    if (r.smoothed) std::printf("  smooth    %8.3f s\n", r.smoothing_seconds);
    if (r.upsampled) {
        std::printf("  upsample  %8.3f s  %zu -> %zu points\n", r.upsampling_seconds,
                    r.input_points, r.upsampled_points);
    }
    if (r.enhanced) {
        std::printf("  enhance   %8.3f s  %zu -> %zu points\n", r.enhancing_seconds,
                    r.upsampled_points, r.output_points);
    }
    std::printf("  %zu points (%zu inserted) -> %s\n", run.output_points,
                run.output_points - run.input_points, run.output_path.c_str());
}

}  // namespace lidar_refine::cli
