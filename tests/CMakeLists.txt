find_package(GTest REQUIRED)
include(GoogleTest)
find_package(Python3 REQUIRED COMPONENTS Interpreter)

file(GLOB LIDAR_REFINE_TEST_SUPPORT CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp")
add_library(lidar_refine_test_support STATIC ${LIDAR_REFINE_TEST_SUPPORT})
target_link_libraries(lidar_refine_test_support PUBLIC lidar_refine::lidar_refine GTest::gtest)
target_include_directories(lidar_refine_test_support PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}"
                           "${PROJECT_SOURCE_DIR}/host")
target_compile_definitions(lidar_refine_test_support PUBLIC
    LIDAR_REFINE_DATA_DIR="${LIDAR_REFINE_DATA_DIR}"
    LIDAR_REFINE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    LIDAR_REFINE_CLI_PATH="$<TARGET_FILE:lidar-refine>")

# lidar_refine_test(NAME LABELS label... [TIMEOUT seconds]): tests/NAME.cpp as one executable,
# each GoogleTest case a CTest test carrying the labels (unit, reference, opencl, equivalence,
# io, cli, slow).
function(lidar_refine_test name)
    cmake_parse_arguments(ARG "" "TIMEOUT" "LABELS" ${ARGN})
    if(NOT ARG_TIMEOUT)
        set(ARG_TIMEOUT 300)
    endif()
    add_executable(${name} "${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp")
    target_link_libraries(${name} PRIVATE lidar_refine_test_support GTest::gtest_main)
    lidar_refine_set_warnings(${name})
    if(name MATCHES "cli")
        add_dependencies(${name} lidar-refine)
    endif()
    # A list of labels must reach set_tests_properties as one value. gtest_discover_tests (CMake
    # 3.25) expands PROPERTIES unquoted several times on the way (its include file, then
    # GoogleTestAddTests.cmake), each eating a level of escaping, so the separators need this
    # many backslashes; with fewer, only the first label is set and `ctest -L equivalence`
    # finds nothing.
    string(REPLACE ";" "\\\\\\\\\\\\\\;" labels "${ARG_LABELS}")
    gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST
                         PROPERTIES LABELS "${labels}" TIMEOUT ${ARG_TIMEOUT})
endfunction()

# Each test file registers here with its labels; a file that exists but is not listed is
# registered with the label "unit" so nothing is silently left out.
set(LIDAR_REFINE_TEST_LABELS
    "neighbours_test=unit"
    "point_cloud_test=unit"
    "las_test=io"
    "las_real_data_test=io"
    "las_extra_bytes_test=io"
    "las_errors_test=io"
    "ply_test=io"
    "xyz_test=io"
    "bad_input_test=io"
    "synth_test=unit"
    "metrics_test=unit"
    "cli_test=cli"
    "opencl_infrastructure_test=opencl"
    "opencl_equivalence_test=opencl,equivalence"
    "opencl_determinism_test=opencl"
    "spacing_test=reference"
    "normals_test=reference"
    "roof_blocks_test=reference"
    "boundary_test=reference"
    "normal_smoothing_test=reference"
    "position_smoothing_test=reference"
    "boundary_smoothing_test=reference"
    "invariance_test=reference"
    "edge_cases_test=reference"
    "upsampling_test=reference"
    "boundary_upsampling_test=reference"
    "feature_enhance_test=reference"
    "upsampling_edge_cases_test=reference")
file(GLOB LIDAR_REFINE_TEST_FILES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
foreach(file IN LISTS LIDAR_REFINE_TEST_FILES)
    get_filename_component(name "${file}" NAME_WE)
    set(labels "unit")
    foreach(entry IN LISTS LIDAR_REFINE_TEST_LABELS)
        string(REPLACE "=" ";" pair "${entry}")
        list(GET pair 0 entry_name)
        list(GET pair 1 entry_labels)
        if(entry_name STREQUAL name)
            string(REPLACE "," ";" labels "${entry_labels}")
        endif()
    endforeach()
    if("slow" IN_LIST labels)
        lidar_refine_test(${name} LABELS ${labels} TIMEOUT 1200)
    else()
        lidar_refine_test(${name} LABELS ${labels})
    endif()
endforeach()

# An independent reader (laspy) checks LAS files the CLI writes.
add_test(NAME laspy_reads_our_las
         COMMAND ${Python3_EXECUTABLE} "${PROJECT_SOURCE_DIR}/tools/check_las_with_laspy.py"
                 "$<TARGET_FILE:lidar-refine>" "${CMAKE_CURRENT_BINARY_DIR}/laspy_check")
set_tests_properties(laspy_reads_our_las PROPERTIES LABELS "io;cli" TIMEOUT 300)
