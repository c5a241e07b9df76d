# Embeds the OpenCL sources into the binary as a table of raw strings, each preceded by a #line
# marker so build logs point at the original file and line. An installed binary never looks for
# a kernel file on disk.
function(lidar_refine_embed_kernels)
    cmake_parse_arguments(ARG "" "OUTPUT" "FILES" ${ARGN})
    add_custom_command(
        OUTPUT "${ARG_OUTPUT}"
        COMMAND ${CMAKE_COMMAND} -DOUTPUT=${ARG_OUTPUT} "-DFILES=${ARG_FILES}"
                -P "${PROJECT_SOURCE_DIR}/cmake/EmbedKernelsScript.cmake"
        DEPENDS ${ARG_FILES} "${PROJECT_SOURCE_DIR}/cmake/EmbedKernelsScript.cmake"
        COMMENT "Embedding OpenCL kernels"
        VERBATIM)
endfunction()
