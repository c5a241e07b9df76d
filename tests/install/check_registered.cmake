# Fails when a tests/<folder>/<name>_test.cpp is not named in tests/CMakeLists.txt, so a new test
# file cannot silently stay out of the suite.
file(GLOB_RECURSE files RELATIVE "${TEST_DIR}" "${TEST_DIR}/*_test.cpp")
file(READ "${REGISTERED}" listing)
set(missing "")
foreach(file IN LISTS files)
    get_filename_component(name "${file}" NAME_WE)
    string(REGEX REPLACE "_test$" "" stem "${name}")
    # As a word of a list ("ITEMS a b c") or a path ("folder/name_test"), not as a substring of
    # another test's name (las must not count as registered because las_errors is).
    if(NOT listing MATCHES "[ \t\n(/]${stem}([ \t\n)]|_test)")
        list(APPEND missing "${file}")
    endif()
endforeach()
if(missing)
    message(FATAL_ERROR "tests not registered in tests/CMakeLists.txt: ${missing}")
endif()
list(LENGTH files count)
message(STATUS "all ${count} test files are registered")
