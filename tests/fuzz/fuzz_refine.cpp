// Fuzz target for refine on tiny clouds: the input bytes are up to 64 points of three float32
// coordinates (a partial last point is ignored), refined with every step on the serial
// reference. Refusals must be the library's exceptions; the result must be finite.
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "fuzz_target.hpp"
#include "lidar_refine/error.hpp"
#include "lidar_refine/refine.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    constexpr std::size_t kPointBytes = 3 * sizeof(float);
    constexpr std::size_t kMaxPoints = 64;
    std::vector<Eigen::Vector3d> world;
    for (std::size_t i = 0; i + kPointBytes <= size && world.size() < kMaxPoints;
         i += kPointBytes) {
        float xyz[3];
        std::memcpy(xyz, data + i, kPointBytes);
        world.emplace_back(xyz[0], xyz[1], xyz[2]);
    }
    try {
        lidar_refine::PointCloud cloud = lidar_refine::make_point_cloud(std::move(world));
        auto backend = lidar_refine::make_reference_backend();
        lidar_refine::refine_point_cloud(cloud, lidar_refine::RefineParams{}, *backend);
        for (std::size_t i = 0; i < cloud.size(); ++i) {
            if (!cloud.positions[i].allFinite() || !cloud.normals[i].allFinite()) std::abort();
        }
    } catch (const lidar_refine::Error&) {
        // NaN, infinite or absurd coordinates: refused with a message
    }
    return 0;
}
