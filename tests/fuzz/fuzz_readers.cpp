// Fuzz target for the readers: the input is a file of the format this target is built for
// (LIDAR_REFINE_FUZZ_EXTENSION: ".las", ".ply" or ".xyz"). A reader may refuse it with the
// library's exceptions; anything else (a crash, a sanitizer report, another exception) is a
// finding. A cloud that is read is validated and summarised as `info` does.
#include <exception>

#include "fuzz_target.hpp"
#include "lidar_refine/error.hpp"
#include "lidar_refine/io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = lidar_refine::fuzz::input_file(
        data, size, std::string("input") + LIDAR_REFINE_FUZZ_EXTENSION);
    try {
        const lidar_refine::PointCloud cloud = lidar_refine::read_point_cloud(path);
        lidar_refine::validate_point_cloud(cloud, path);
        (void)lidar_refine::summarise_source(cloud);
    } catch (const lidar_refine::Error&) {
        // a refusal with a message: what bad input must get
    }
    return 0;
}
