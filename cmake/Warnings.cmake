# Per-target warnings; LIDAR_REFINE_WERROR turns them into errors (CI sets it).
function(lidar_refine_set_warnings target)
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                             -Wno-sign-conversion)
    if(LIDAR_REFINE_WERROR)
        target_compile_options(${target} PRIVATE -Werror)
    endif()
endfunction()
