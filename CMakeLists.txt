cmake_minimum_required(VERSION 3.20)
project(lidar_refine VERSION 0.1.0 LANGUAGES C CXX)

option(LIDAR_REFINE_WITH_OPENCL "Build the OpenCL engine (off: the serial reference alone)" ON)
option(LIDAR_REFINE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(LIDAR_REFINE_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(LIDAR_REFINE_BUILD_TOOLS "Build the programs that regenerate docs/results.md" ON)
option(LIDAR_REFINE_WERROR "Treat compiler warnings as errors" OFF)
option(LIDAR_REFINE_BUILD_FUZZERS "Build the libFuzzer targets (clang; tools/fuzz.sh)" OFF)
set(LIDAR_REFINE_SANITIZER "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")
set(LIDAR_REFINE_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data/real"
    CACHE PATH "Folder of the real LAS samples the tests read")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(Warnings)
include(Sanitizers)
include(EmbedKernels)
include(GNUInstallDirs)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nanoflann REQUIRED)
find_package(Threads REQUIRED)
# libpng writes the pictures of `lidar-refine render`.
find_package(PNG REQUIRED)
# nlohmann/json reads and writes the tile manifests.
find_package(nlohmann_json 3.10 REQUIRED)
if(LIDAR_REFINE_WITH_OPENCL)
    find_package(OpenCL REQUIRED)
endif()

# The library, the synthetic scenes and the command line (host/CMakeLists.txt lists the sources
# folder by folder).
if(LIDAR_REFINE_BUILD_FUZZERS)
    # Every object instrumented for coverage-guided fuzzing; the targets link libFuzzer.
    add_compile_options(-fsanitize=fuzzer-no-link)
endif()
add_subdirectory(host)

if(LIDAR_REFINE_BUILD_FUZZERS)
    add_subdirectory(tests/fuzz)
elseif(LIDAR_REFINE_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
if(LIDAR_REFINE_BUILD_BENCHMARKS)
    add_subdirectory(bench)
endif()
if(LIDAR_REFINE_BUILD_TOOLS)
    add_subdirectory(tools)
endif()

# cmake --install: headers, the library and a CMake package, so another project can
# find_package(lidar_refine) and link lidar_refine::lidar_refine; and the command line.
include(CMakePackageConfigHelpers)
install(DIRECTORY include/lidar_refine DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS lidar_refine EXPORT lidar_refine_targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS lidar-refine RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT lidar_refine_targets NAMESPACE lidar_refine::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lidar_refine)
configure_package_config_file(cmake/lidar_refineConfig.cmake.in
                              "${PROJECT_BINARY_DIR}/lidar_refineConfig.cmake"
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lidar_refine)
write_basic_package_version_file("${PROJECT_BINARY_DIR}/lidar_refineConfigVersion.cmake"
                                 COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/lidar_refineConfig.cmake"
              "${PROJECT_BINARY_DIR}/lidar_refineConfigVersion.cmake"
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lidar_refine)
