find_package(GTest REQUIRED)
include(GoogleTest)
find_package(Python3 REQUIRED COMPONENTS Interpreter)

set(support_sources support/backend_params.cpp support/cli_runner.cpp support/io_fixtures.cpp
                    support/las_fixtures.cpp
                    support/reference_fixtures.cpp support/upsampling_fixtures.cpp)
if(LIDAR_REFINE_WITH_OPENCL)
    list(APPEND support_sources support/opencl_fixtures.cpp)
endif()
add_library(lidar_refine_test_support STATIC ${support_sources})
# Tests reach the library's private headers (host/) and the kernels' constants.
target_link_libraries(lidar_refine_test_support PUBLIC lidar_refine::lidar_refine
                      lidar_refine::synth lidar_refine_cli GTest::gtest)
target_include_directories(lidar_refine_test_support PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}"
                           "${PROJECT_SOURCE_DIR}/host" "${PROJECT_SOURCE_DIR}")
target_compile_definitions(lidar_refine_test_support PUBLIC
    LIDAR_REFINE_DATA_DIR="${LIDAR_REFINE_DATA_DIR}"
    LIDAR_REFINE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    LIDAR_REFINE_CLI_PATH="$<TARGET_FILE:lidar-refine>")
if(LIDAR_REFINE_WITH_OPENCL)
    target_compile_definitions(lidar_refine_test_support PUBLIC LIDAR_REFINE_WITH_OPENCL=1)
else()
    target_compile_definitions(lidar_refine_test_support PUBLIC LIDAR_REFINE_WITH_OPENCL=0)
endif()

# lidar_refine_test(FOLDER/NAME [LABELS extra...] [TIMEOUT seconds]): tests/FOLDER/NAME.cpp as one
# executable, each GoogleTest case a CTest test labelled with its folder's name (unit,
# reference, opencl, io, cli) and the extra labels (equivalence, slow).
function(lidar_refine_test path)
    cmake_parse_arguments(ARG "" "TIMEOUT" "LABELS" ${ARGN})
    if(NOT ARG_TIMEOUT)
        set(ARG_TIMEOUT 300)
    endif()
    get_filename_component(folder "${path}" DIRECTORY)
    get_filename_component(name "${path}" NAME)
    add_executable(${name} "${CMAKE_CURRENT_SOURCE_DIR}/${path}.cpp")
    target_link_libraries(${name} PRIVATE lidar_refine_test_support GTest::gtest_main)
    lidar_refine_set_warnings(${name})
    if(folder STREQUAL "cli")
        add_dependencies(${name} lidar-refine)
    endif()
    # A list of labels must reach set_tests_properties as one value. gtest_discover_tests (CMake
    # 3.25) expands PROPERTIES unquoted several times on the way (its include file, then
    # GoogleTestAddTests.cmake), each eating a level of escaping, so the separators need this
    # many backslashes; with fewer, only the first label is set and `ctest -L equivalence`
    # finds nothing.
    string(REPLACE ";" "\\\\\\\\\\\\\\;" labels "${folder};${ARG_LABELS}")
    gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST
                         PROPERTIES LABELS "${labels}" TIMEOUT ${ARG_TIMEOUT})
endfunction()

foreach(name IN ITEMS boundary_lists csr_builder discard_pages grid_index insertable_grid memory_estimate metrics morton_order neighbours parallel
                      point_cloud point_subset progress_meter render shared_lists synth synth_truth
                      tile_grid)
    lidar_refine_test(unit/${name}_test)
endforeach()
foreach(name IN ITEMS bad_input las las_errors las_extra_bytes las_real_data las_stream ply xyz)
    lidar_refine_test(io/${name}_test)
endforeach()
foreach(name IN ITEMS boundary_detection boundary_position_smoothing boundary_upsampling
                      edge_cases feature_enhancing interior_upsampling invariance
                      normal_estimation normal_smoothing position_smoothing roof_blocks spacing
                      boundary_push
                      upsampling_edge_cases)
    lidar_refine_test(reference/${name}_test)
endforeach()
lidar_refine_test(cli/cli_test)
lidar_refine_test(cli/batch_cli_test)
lidar_refine_test(cli/validate_cli_test)
lidar_refine_test(cli/render_cli_test)
lidar_refine_test(cli/tile_cli_test)
# The render test reads the PNGs back with libpng.
target_link_libraries(render_cli_test PRIVATE PNG::PNG)
if(LIDAR_REFINE_WITH_OPENCL)
    lidar_refine_test(opencl/kernel_lanes_test)
    lidar_refine_test(opencl/colour_grid_test)
    lidar_refine_test(opencl/largest_gap_test)
    lidar_refine_test(opencl/sliced_rows_test)
    lidar_refine_test(opencl/opencl_infrastructure_test)
    lidar_refine_test(opencl/opencl_equivalence_test LABELS equivalence)
    lidar_refine_test(opencl/opencl_determinism_test)
    lidar_refine_test(opencl/opencl_upsampling_test LABELS equivalence)
    lidar_refine_test(opencl/validate_test)
endif()

# The fuzz targets' kept inputs (tests/fuzz/regressions/), outside libFuzzer.
add_subdirectory(fuzz)

# An independent reader (laspy) checks LAS files the CLI writes.
add_test(NAME laspy_reads_our_las
         COMMAND ${Python3_EXECUTABLE} "${PROJECT_SOURCE_DIR}/tools/check_las_with_laspy.py"
                 "$<TARGET_FILE:lidar-refine>" "${CMAKE_CURRENT_BINARY_DIR}/laspy_check")
set_tests_properties(laspy_reads_our_las PROPERTIES LABELS "io;cli" TIMEOUT 300)

# A project outside the tree finds the installed package and refines a cloud with it.
add_test(NAME installed_package_consumer
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/install/consumer_test.sh"
                 "${PROJECT_BINARY_DIR}" "${CMAKE_CURRENT_SOURCE_DIR}/install/consumer"
                 "${CMAKE_CURRENT_BINARY_DIR}/consumer_check" "${CMAKE_CXX_COMPILER}")
set_tests_properties(installed_package_consumer PROPERTIES LABELS "install" TIMEOUT 600)

# The suite holds every test file: one left out of the lists above fails here.
add_test(NAME every_test_file_is_registered
         COMMAND ${CMAKE_COMMAND} -DTEST_DIR=${CMAKE_CURRENT_SOURCE_DIR}
                 -DREGISTERED=${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt
                 -P "${CMAKE_CURRENT_SOURCE_DIR}/install/check_registered.cmake")
set_tests_properties(every_test_file_is_registered PROPERTIES LABELS "unit")
