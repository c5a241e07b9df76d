# LIDAR_REFINE_SANITIZER=address,undefined builds everything with those sanitizers.
if(LIDAR_REFINE_SANITIZER)
    message(STATUS "lidar-refine: sanitizers ${LIDAR_REFINE_SANITIZER}")
    add_compile_options(-fsanitize=${LIDAR_REFINE_SANITIZER} -fno-omit-frame-pointer
                        -fno-sanitize-recover=all)
    add_link_options(-fsanitize=${LIDAR_REFINE_SANITIZER})
endif()
