# A separate project that uses the installed lidar_refine package.
cmake_minimum_required(VERSION 3.20)
project(lidar_refine_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(lidar_refine 0.1 REQUIRED)
add_executable(refine_with_lidar_refine main.cpp)
target_link_libraries(refine_with_lidar_refine PRIVATE lidar_refine::lidar_refine)
