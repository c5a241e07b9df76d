# Developer tools built with the library: tables of docs/results.md.
add_executable(results_tables "${CMAKE_CURRENT_SOURCE_DIR}/results_tables.cpp")
target_link_libraries(results_tables PRIVATE lidar_refine::lidar_refine)
lidar_refine_set_warnings(results_tables)
