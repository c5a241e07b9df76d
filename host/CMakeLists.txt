# The library lidar_refine (public headers in include/, everything here private to it), the
# synthetic scenes lidar_refine_synth, and the command line. Sources are listed folder by folder:
# a new file is added here on purpose.

set(core_sources
    core/discard_pages.cpp core/log.cpp core/morton_order.cpp core/parallel.cpp core/params.cpp
    core/point_cloud.cpp core/validation.cpp)
set(neighbours_sources
    neighbours/csr_builder.cpp neighbours/grid_index.cpp neighbours/insertable_grid.cpp
    neighbours/neighbours.cpp neighbours/point_search.cpp
    neighbours/shared_lists.cpp
    neighbours/stage_lists.cpp)
set(pipeline_sources
    pipeline/duplicate_collapse.cpp pipeline/memory_estimate.cpp pipeline/point_subset.cpp
    pipeline/refine.cpp
    pipeline/boundary_push.cpp
    pipeline/roof_blocks.cpp
    pipeline/smoothing_stages.cpp
    pipeline/smoothing_step.cpp pipeline/spacing.cpp pipeline/upsampling_outcome.cpp
    pipeline/upsampling_stages.cpp)
set(reference_sources
    reference/boundary_detection_reference.cpp
    reference/boundary_direction_estimation_reference.cpp
    reference/boundary_direction_smoothing_reference.cpp
    reference/boundary_position_smoothing_reference.cpp
    reference/interior_follow_reference.cpp
    reference/normal_estimation_reference.cpp
    reference/normal_smoothing_reference.cpp
    reference/position_smoothing_reference.cpp
    reference/reference_backend.cpp
    reference/upsampling/bilateral_projector.cpp
    reference/upsampling/boundary_upsampling_reference.cpp
    reference/upsampling/feature_enhancing_reference.cpp
    reference/upsampling/gap_detector.cpp
    reference/upsampling/insertion_state.cpp
    reference/upsampling/interior_upsampling_reference.cpp)
set(io_sources
    io/atomic_file.cpp io/io.cpp io/las.cpp io/las_extra_bytes.cpp io/las_header.cpp
    io/las_layout.cpp io/las_stream.cpp io/ply.cpp io/ply_body.cpp io/ply_header.cpp io/text_io.cpp io/xyz.cpp)
# Device descriptions and the choice of --backend auto: in every build.
set(backend_choice_sources opencl/backend_choice.cpp)
set(opencl_sources
    opencl/boundary_detection_opencl.cpp
    opencl/boundary_direction_estimation_opencl.cpp
    opencl/boundary_direction_smoothing_opencl.cpp
    opencl/boundary_position_smoothing_opencl.cpp
    opencl/boundary_upsampling_opencl.cpp
    opencl/colour_grid.cpp
    opencl/colour_passes.cpp
    opencl/feature_enhancing_opencl.cpp
    opencl/interior_follow_opencl.cpp
    opencl/interior_upsampling_opencl.cpp
    opencl/normal_estimation_opencl.cpp
    opencl/normal_smoothing_opencl.cpp
    opencl/opencl_backend.cpp
    opencl/position_smoothing_opencl.cpp
    opencl/runtime/cl_handle.cpp
    opencl/runtime/device_buffer.cpp
    opencl/runtime/device_context.cpp
    opencl/runtime/device_selection.cpp
    opencl/runtime/kernel_args.cpp
    opencl/runtime/kernel_source.cpp
    opencl/runtime/point_field.cpp
    opencl/runtime/program_binary_cache.cpp
    opencl/runtime/session.cpp
    opencl/runtime/sliced_rows.cpp
    opencl/runtime/transfer.cpp
    opencl/runtime/workspace.cpp)
set(kernel_files
    best_plane.cl boundary_detection.cl boundary_direction_estimation.cl
    boundary_direction_smoothing.cl boundary_position_smoothing.cl interior_follow.cl
    interior_upsampling.cl boundary_upsampling.cl feature_detection.cl surface_enhancing.cl
    line_enhancing.cl colour_pass.clh surface_fill.clh line_fill.clh feature_detector.clh
    normal_estimation.cl normal_smoothing.cl position_smoothing.cl common.clh eigen3.clh
    largest_gap.clh sliced_rows.clh
    shared_types.h)
list(TRANSFORM kernel_files PREPEND "${PROJECT_SOURCE_DIR}/kernels/")

add_library(lidar_refine STATIC ${core_sources} ${neighbours_sources} ${pipeline_sources}
                                ${reference_sources} ${io_sources} ${backend_choice_sources})
add_library(lidar_refine::lidar_refine ALIAS lidar_refine)
set_target_properties(lidar_refine PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(lidar_refine
    PUBLIC "$<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>"
           "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>"
    PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}")
# nanoflann is header-only and private: an installed consumer does not need it.
target_link_libraries(lidar_refine PUBLIC Eigen3::Eigen Threads::Threads
                      PRIVATE "$<BUILD_INTERFACE:nanoflann::nanoflann>")
lidar_refine_set_warnings(lidar_refine)
# nanoflann 1.4.3's dynamic index trips GCC 12's -Wmaybe-uninitialized inside its own header
# (root_bbox is assigned before use on every path); the warning is not ours to fix.
set_source_files_properties(neighbours/neighbours.cpp PROPERTIES
                            COMPILE_OPTIONS "-Wno-maybe-uninitialized")
if(LIDAR_REFINE_WITH_OPENCL)
    lidar_refine_embed_kernels(OUTPUT "${PROJECT_BINARY_DIR}/generated/embedded_kernels.cpp"
                               FILES ${kernel_files})
    target_sources(lidar_refine PRIVATE ${opencl_sources}
                   "${PROJECT_BINARY_DIR}/generated/embedded_kernels.cpp")
    # Tests and benchmarks include the engine's private headers too, hence the build interface.
    target_compile_definitions(lidar_refine PUBLIC
        "$<BUILD_INTERFACE:CL_TARGET_OPENCL_VERSION=120;CL_HPP_TARGET_OPENCL_VERSION=120>"
        "$<BUILD_INTERFACE:CL_HPP_MINIMUM_OPENCL_VERSION=120>")
    target_link_libraries(lidar_refine PUBLIC OpenCL::OpenCL)
else()
    target_sources(lidar_refine PRIVATE opencl/opencl_disabled.cpp)
endif()

# Synthetic scenes with analytic truth and their metrics: the CLI's synth and eval, the tests
# and the benchmarks use them; not installed.
add_library(lidar_refine_synth STATIC
    synth/metrics.cpp synth/roof_geometry.cpp synth/roof_shapes.cpp synth/sampling.cpp
    synth/scene_truth.cpp synth/scenes.cpp synth/tile.cpp)
add_library(lidar_refine::synth ALIAS lidar_refine_synth)
target_include_directories(lidar_refine_synth PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(lidar_refine_synth PUBLIC lidar_refine::lidar_refine)
lidar_refine_set_warnings(lidar_refine_synth)

# `lidar-refine render`: cameras, colours, splatting and PNG output (libpng).
set(render_sources
    render/camera.cpp render/colour_maps.cpp render/image.cpp render/local_spacing.cpp
    render/picture.cpp render/png_writer.cpp render/point_colours.cpp render/splat_renderer.cpp
    render/surface_normals.cpp)

# Tiles with a halo, their manifest and the merge (`tile`, `merge`, `refine --tiled`).
set(tiles_sources
    tiles/tile_grid.cpp tiles/tile_manifest.cpp tiles/tile_merge.cpp tiles/tile_reach.cpp
    tiles/tiling.cpp)

# The command line: its commands as a library (the tests reach the class selection), and main.
add_library(lidar_refine_cli STATIC
    cli/arguments.cpp cli/batch_options.cpp cli/batch_outcome.cpp cli/batch_plan.cpp
    cli/batch_progress.cpp cli/batch_run.cpp cli/class_selection.cpp cli/command_convert.cpp cli/command_info.cpp
    cli/command_bench.cpp cli/command_refine.cpp cli/command_render.cpp cli/command_synth.cpp
    cli/command_validate.cpp cli/equivalence_rules.cpp cli/json_writer.cpp cli/refine_options.cpp
    cli/stage_comparison.cpp cli/stage_validation.cpp cli/validation_report.cpp
    cli/refine_file.cpp cli/refine_job.cpp cli/refine_report.cpp cli/run_command_line.cpp cli/usage.cpp
    cli/warning_context.cpp
    cli/command_merge.cpp cli/command_tile.cpp cli/tile_parameters.cpp cli/tiled_refine.cpp
    ${tiles_sources}
    ${render_sources})
target_include_directories(lidar_refine_cli PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(lidar_refine_cli PUBLIC lidar_refine::lidar_refine lidar_refine::synth
                      PRIVATE PNG::PNG nlohmann_json::nlohmann_json)
lidar_refine_set_warnings(lidar_refine_cli)
add_executable(lidar-refine cli/main.cpp)
target_link_libraries(lidar-refine PRIVATE lidar_refine_cli)
# build/lidar-refine, where the README and tools/demo.sh say it is.
set_target_properties(lidar-refine PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
lidar_refine_set_warnings(lidar-refine)
