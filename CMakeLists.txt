cmake_minimum_required(VERSION 3.20)
project(lidar_refine VERSION 0.1.0 LANGUAGES C CXX)

option(LIDAR_REFINE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(LIDAR_REFINE_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(LIDAR_REFINE_WERROR "Treat compiler warnings as errors" OFF)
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

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nanoflann REQUIRED)
find_package(OpenCL REQUIRED)
find_package(Threads REQUIRED)

file(GLOB LIDAR_REFINE_KERNEL_FILES CONFIGURE_DEPENDS
     "${PROJECT_SOURCE_DIR}/kernels/*.cl" "${PROJECT_SOURCE_DIR}/kernels/*.clh"
     "${PROJECT_SOURCE_DIR}/kernels/*.h")
lidar_refine_embed_kernels(OUTPUT "${PROJECT_BINARY_DIR}/generated/embedded_kernels.cpp"
                           FILES ${LIDAR_REFINE_KERNEL_FILES})

file(GLOB LIDAR_REFINE_SOURCES CONFIGURE_DEPENDS
     "${PROJECT_SOURCE_DIR}/host/*.cpp" "${PROJECT_SOURCE_DIR}/host/io/*.cpp"
     "${PROJECT_SOURCE_DIR}/host/reference/*.cpp" "${PROJECT_SOURCE_DIR}/host/synth/*.cpp"
     "${PROJECT_SOURCE_DIR}/host/opencl/*.cpp")
add_library(lidar_refine STATIC ${LIDAR_REFINE_SOURCES}
            "${PROJECT_BINARY_DIR}/generated/embedded_kernels.cpp")
add_library(lidar_refine::lidar_refine ALIAS lidar_refine)
target_include_directories(lidar_refine PUBLIC "${PROJECT_SOURCE_DIR}/include"
                           PRIVATE "${PROJECT_SOURCE_DIR}/host" "${PROJECT_SOURCE_DIR}")
target_compile_definitions(lidar_refine PUBLIC CL_TARGET_OPENCL_VERSION=120
                           CL_HPP_TARGET_OPENCL_VERSION=120 CL_HPP_MINIMUM_OPENCL_VERSION=120)
target_link_libraries(lidar_refine PUBLIC Eigen3::Eigen PRIVATE nanoflann::nanoflann OpenCL::OpenCL
                      Threads::Threads)
lidar_refine_set_warnings(lidar_refine)
# nanoflann 1.4.3's dynamic index trips GCC 12's -Wmaybe-uninitialized inside its own header
# (root_bbox is assigned before use on every path); the warning is not ours to fix.
set_source_files_properties("${PROJECT_SOURCE_DIR}/host/neighbours.cpp" PROPERTIES
                            COMPILE_OPTIONS "-Wno-maybe-uninitialized")

file(GLOB LIDAR_REFINE_CLI_SOURCES CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/host/cli/*.cpp")
add_executable(lidar-refine ${LIDAR_REFINE_CLI_SOURCES})
target_link_libraries(lidar-refine PRIVATE lidar_refine::lidar_refine)
target_include_directories(lidar-refine PRIVATE "${PROJECT_SOURCE_DIR}/host")
lidar_refine_set_warnings(lidar-refine)

if(LIDAR_REFINE_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
if(LIDAR_REFINE_BUILD_BENCHMARKS)
    add_subdirectory(bench)
endif()
add_subdirectory(tools)
