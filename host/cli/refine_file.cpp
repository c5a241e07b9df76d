#include "cli/refine_file.hpp"

#include <chrono>
#include <utility>

#include "core/timing.hpp"
#include "lidar_refine/io.hpp"

namespace lidar_refine::cli {

RefineRun refine_file(const std::string& input_path, const std::string& output_path,
                      const RefineCommandOptions& options, const CheckedRefineOptions& checked,
                      const ProgressSink& progress) {
    const auto start = std::chrono::steady_clock::now();
    PointCloud input = read_point_cloud(input_path);
    validate_point_cloud(input, input_path);
    require_plausible_extent(input, input_path);
    RefineRun run;
    run.input_path = input_path;
    run.output_path = output_path;
    run.read_seconds = seconds_since(start);
    const PointCloud output =
        refine_selected_points(std::move(input), options, checked, progress, run);
    WriteOptions write;
    write.ply_binary = !options.ply_ascii;
    write.las_upgrade_to_1_4 = options.las_1_4;
    write.write_normals = options.write_normals_and_labels;
    write.write_labels = options.write_normals_and_labels;
    const auto write_start = std::chrono::steady_clock::now();
    write_point_cloud(output_path, output, write);
    run.write_seconds = seconds_since(write_start);
    return run;
}

}  // namespace lidar_refine::cli
