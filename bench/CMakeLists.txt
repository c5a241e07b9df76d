find_package(benchmark REQUIRED)
set(bench_names bench_reference bench_upsampling)
if(LIDAR_REFINE_WITH_OPENCL)
    list(APPEND bench_names bench_opencl bench_upsampling_engine)
endif()
foreach(name IN LISTS bench_names)
    add_executable(${name} "${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp")
    # Benchmarks time single passes too, so they reach the private headers (host/).
    target_link_libraries(${name} PRIVATE lidar_refine::lidar_refine lidar_refine::synth
                          benchmark::benchmark benchmark::benchmark_main)
    target_include_directories(${name} PRIVATE "${PROJECT_SOURCE_DIR}/host" "${PROJECT_SOURCE_DIR}")
    lidar_refine_set_warnings(${name})
endforeach()

# The peer comparison of docs/results.md ("Peers on a city tile"): lidar-refine beside CGAL's
# bilateral smoothing and EAR up-sampling and PCL's moving least squares, on one generated
# tile. Built only where both peers are installed (Debian: libcgal-dev libpcl-dev); CI has
# neither and builds without it.
find_package(CGAL QUIET)
find_package(PCL QUIET COMPONENTS common search kdtree surface features)
if(CGAL_FOUND AND PCL_FOUND)
    add_executable(peer_comparison
        "${CMAKE_CURRENT_SOURCE_DIR}/peer_comparison.cpp"
        "${CMAKE_CURRENT_SOURCE_DIR}/peers/cgal_peers.cpp"
        "${CMAKE_CURRENT_SOURCE_DIR}/peers/lidar_refine_peer.cpp"
        "${CMAKE_CURRENT_SOURCE_DIR}/peers/pcl_mls_peer.cpp"
        "${CMAKE_CURRENT_SOURCE_DIR}/peers/peer_metrics.cpp")
    target_include_directories(peer_comparison PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}"
                               "${PROJECT_SOURCE_DIR}/host")
    # The peers' headers are theirs: our warning flags stay off them.
    target_include_directories(peer_comparison SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
    target_compile_definitions(peer_comparison PRIVATE ${PCL_DEFINITIONS})
    target_link_libraries(peer_comparison PRIVATE lidar_refine::lidar_refine lidar_refine::synth
                          CGAL::CGAL ${PCL_LIBRARIES})
    # CGAL runs its Parallel_if_available_tag algorithms on TBB when it is there.
    find_package(TBB QUIET)
    include(CGAL_TBB_support)
    if(TARGET CGAL::TBB_support)
        target_link_libraries(peer_comparison PRIVATE CGAL::TBB_support)
    endif()
    lidar_refine_set_warnings(peer_comparison)
else()
    message(STATUS "peer_comparison: skipped (needs CGAL and PCL: libcgal-dev libpcl-dev)")
endif()
