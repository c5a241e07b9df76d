# Fuzz targets: the LAS, PLY and XYZ readers and refine on tiny clouds (fuzz_readers.cpp,
# fuzz_refine.cpp). With LIDAR_REFINE_BUILD_FUZZERS (clang: tools/fuzz.sh) they are libFuzzer
# programs; in the test build each runs as a ctest over its kept inputs in regressions/<target>/
# (crashers found by fuzzing, once fixed, and hand-made hostile files).
set(fuzz_targets las ply xyz refine)

function(lidar_refine_fuzz_sources target out)
    if(target STREQUAL "refine")
        set(${out} fuzz_refine.cpp fuzz_target.cpp PARENT_SCOPE)
    else()
        set(${out} fuzz_readers.cpp fuzz_target.cpp PARENT_SCOPE)
    endif()
endfunction()

function(lidar_refine_fuzz_options program target)
    target_link_libraries(${program} PRIVATE lidar_refine::lidar_refine)
    if(NOT target STREQUAL "refine")
        target_compile_definitions(${program} PRIVATE LIDAR_REFINE_FUZZ_EXTENSION=".${target}")
    endif()
endfunction()

if(LIDAR_REFINE_BUILD_FUZZERS)
    foreach(target IN LISTS fuzz_targets)
        lidar_refine_fuzz_sources(${target} sources)
        add_executable(fuzz_${target} ${sources})
        lidar_refine_fuzz_options(fuzz_${target} ${target})
        target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    endforeach()
else()
    foreach(target IN LISTS fuzz_targets)
        lidar_refine_fuzz_sources(${target} sources)
        add_executable(fuzz_${target}_regressions regression_runner.cpp ${sources})
        lidar_refine_fuzz_options(fuzz_${target}_regressions ${target})
        add_test(NAME fuzz_${target}_regressions
                 COMMAND fuzz_${target}_regressions
                         "${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target}")
        set_tests_properties(fuzz_${target}_regressions PROPERTIES LABELS "io" TIMEOUT 300)
    endforeach()
endif()
