find_package(benchmark REQUIRED)
set(bench_names bench_reference bench_upsampling)
if(LIDAR_REFINE_WITH_OPENCL)
    list(APPEND bench_names bench_opencl)
endif()
foreach(name IN LISTS bench_names)
    add_executable(${name} "${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp")
    # Benchmarks time single passes too, so they reach the private headers (host/).
    target_link_libraries(${name} PRIVATE lidar_refine::lidar_refine lidar_refine::synth
                          benchmark::benchmark benchmark::benchmark_main)
    target_include_directories(${name} PRIVATE "${PROJECT_SOURCE_DIR}/host" "${PROJECT_SOURCE_DIR}")
    lidar_refine_set_warnings(${name})
endforeach()
