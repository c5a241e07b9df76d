# The extension module lidar_refine._core, built by scikit-build-core (pyproject.toml) from the
# C++ library of the repository (the folder above), or of the copy an sdist carries in cpp/.
cmake_minimum_required(VERSION 3.20)
project(lidar_refine_python LANGUAGES C CXX)

if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/cpp/CMakeLists.txt")
    set(lidar_refine_source "${CMAKE_CURRENT_SOURCE_DIR}/cpp")
else()
    set(lidar_refine_source "${CMAKE_CURRENT_SOURCE_DIR}/..")
endif()
# Every library goes into a shared module.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# The library, its command line and the scenes only: no tests, benchmarks or tools.
set(LIDAR_REFINE_BUILD_TESTS OFF CACHE BOOL "" FORCE)
set(LIDAR_REFINE_BUILD_BENCHMARKS OFF CACHE BOOL "" FORCE)
set(LIDAR_REFINE_BUILD_TOOLS OFF CACHE BOOL "" FORCE)
add_subdirectory("${lidar_refine_source}" lidar_refine_cpp EXCLUDE_FROM_ALL)

find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(_core src/module.cpp)
target_link_libraries(_core PRIVATE lidar_refine_cli)
target_compile_definitions(_core PRIVATE VERSION_INFO="${SKBUILD_PROJECT_VERSION}")
# Only the module goes into the wheel (pyproject.toml installs this component alone).
install(TARGETS _core LIBRARY DESTINATION lidar_refine COMPONENT python)
