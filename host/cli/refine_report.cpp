#include "cli/refine_report.hpp"

#include <cstdio>

#include "cli/json_writer.hpp"
#include "io/atomic_file.hpp"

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
        .field("interior_follow_radius_m", p.interior_follow.radius);
    json.field("gamma_m", p.upsampling.gamma)
        .field("gamma_max_m", p.upsampling.gamma_max)
        .field("gamma_enhance_m", p.enhance.gamma_enhance)
        .field("theta_min_deg", p.upsampling.theta_min_deg)
        .field("max_insertions_per_point", p.upsampling.max_insertions_per_point);
    json.end_object();
}

}  // namespace

void write_refine_report(const std::string& path, const RefineRun& run) {
    JsonWriter json;
    json.begin_object();
    json.field("input", run.input_path).field("output", run.output_path);
    json.field("input_points", run.input_points)
        .field("refined_points", run.selected_points)
        .field("output_points", run.output_points)
        .field("inserted_points", run.output_points - run.input_points);
    json.field("backend", run.smoothing.backend);
    json.field("spacing_m", run.smoothing.spacing)
        .field("spacing_estimated", run.smoothing.spacing_estimated)
        .field("duplicate_points", run.smoothing.duplicates)
        .field("normals_estimated", run.smoothing.normals_estimated)
        .field("roof_blocks", run.smoothing.roof_blocks)
        .field("boundary_points", run.smoothing.boundary_points);
    json.field("parameters_resolved", run.params_resolved);
    write_params(json, run.params);
    json.begin_array("stages");
    json.begin_object().field("name", "read").field("seconds", run.read_seconds).end_object();
    for (const auto& stage : run.smoothing.stages) {
        json.begin_object()
            .field("name", stage.name)
            .field("step", "smooth")
            .field("seconds", stage.seconds)
            .field("iterations", stage.iterations)
            .field("points", stage.points)
            .field("changed", stage.changed)
            .end_object();
    }
    json.begin_object().field("name", "write").field("seconds", run.write_seconds).end_object();
    json.end_array();
    json.end_object();
    AtomicFile file(path);
    file.stream() << json.text() << "\n";
    file.commit();
}

void print_refine_summary(const RefineRun& run) {
    std::printf("refine: %s: %zu points, %zu refined (%s backend)\n", run.input_path.c_str(),
                run.input_points, run.selected_points, run.smoothing.backend.c_str());
    if (run.smoothed) {
        const auto& s = run.smoothing;
        std::printf("  spacing %.4g m%s, %zu roof blocks, %zu boundary points, %zu duplicates\n",
                    s.spacing, s.spacing_estimated ? " (estimated)" : "", s.roof_blocks,
                    s.boundary_points, s.duplicates);
        std::printf("  smoothing %.3f s:", s.total_seconds);
        for (const auto& stage : s.stages) {
            std::printf(" %s %.3f s;", stage.name.c_str(), stage.seconds);
        }
        std::printf("\n");
    }
    std::printf("  %zu points (%zu inserted) -> %s\n", run.output_points,
                run.output_points - run.input_points, run.output_path.c_str());
}

}  // namespace lidar_refine::cli
