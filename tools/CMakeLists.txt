# Developer tools built with the library: tables of docs/results.md.
add_executable(results_tables "${CMAKE_CURRENT_SOURCE_DIR}/results_tables.cpp")
target_link_libraries(results_tables PRIVATE lidar_refine::lidar_refine lidar_refine::synth)
lidar_refine_set_warnings(results_tables)

# Table 3 and Table 2's refined columns of docs/results.md (up-sampling and enhancing).
add_executable(upsampling_tables "${CMAKE_CURRENT_SOURCE_DIR}/upsampling_tables.cpp")
target_link_libraries(upsampling_tables PRIVATE lidar_refine::lidar_refine lidar_refine::synth)
target_compile_definitions(upsampling_tables PRIVATE
                           LIDAR_REFINE_DATA_DIR="${LIDAR_REFINE_DATA_DIR}")
lidar_refine_set_warnings(upsampling_tables)

# The roof-block table of docs/results.md (blocks, small blocks, boundary share on real data).
add_executable(roof_blocks_table "${CMAKE_CURRENT_SOURCE_DIR}/roof_blocks_table.cpp")
target_link_libraries(roof_blocks_table PRIVATE lidar_refine::lidar_refine)
target_compile_definitions(roof_blocks_table PRIVATE
                           LIDAR_REFINE_DATA_DIR="${LIDAR_REFINE_DATA_DIR}")
lidar_refine_set_warnings(roof_blocks_table)

# The boundary table of docs/results.md (near-outline boundary error before and after).
add_executable(boundary_table "${CMAKE_CURRENT_SOURCE_DIR}/boundary_table.cpp")
target_link_libraries(boundary_table PRIVATE lidar_refine::lidar_refine lidar_refine::synth)
lidar_refine_set_warnings(boundary_table)

# The feature enhancing table of docs/decisions.md (where enhancing inserts, ridge error, growth).
add_executable(enhancing_table "${CMAKE_CURRENT_SOURCE_DIR}/enhancing_table.cpp")
target_link_libraries(enhancing_table PRIVATE lidar_refine::lidar_refine lidar_refine::synth)
target_compile_definitions(enhancing_table PRIVATE
                           LIDAR_REFINE_DATA_DIR="${LIDAR_REFINE_DATA_DIR}")
lidar_refine_set_warnings(enhancing_table)

# The wall table of docs/results.md (boundary spread and offset along BGT footprint walls).
add_executable(wall_spread_table "${CMAKE_CURRENT_SOURCE_DIR}/wall_spread_table.cpp"
                                 "${CMAKE_CURRENT_SOURCE_DIR}/footprint_walls.cpp")
target_link_libraries(wall_spread_table PRIVATE lidar_refine::lidar_refine)
target_compile_definitions(wall_spread_table PRIVATE
                           LIDAR_REFINE_DATA_DIR="${LIDAR_REFINE_DATA_DIR}")
lidar_refine_set_warnings(wall_spread_table)
