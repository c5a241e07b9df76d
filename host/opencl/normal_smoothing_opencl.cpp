// algorithm.md 2.1: bilateral normal smoothing on the device (kernels/normal_smoothing.cl).
#include <cmath>
#include <utility>

#include "opencl/opencl_backend.hpp"

namespace lidar_refine::opencl {

void OpenClBackend::smooth_normals(const std::vector<Eigen::Vector3d>& positions,
                                   const std::vector<Eigen::Vector3d>& normals_in,
                                   const NeighbourLists& neighbours,
                                   const NormalSmoothingParams& params,
                                   std::vector<Eigen::Vector3d>& normals_out) {
    normals_out = normals_in;
    smooth_normals_repeatedly(positions, normals_out, neighbours, params, 1);
}

void OpenClBackend::smooth_normals_repeatedly(const std::vector<Eigen::Vector3d>& positions,
                                              std::vector<Eigen::Vector3d>& normals,
                                              const NeighbourLists& neighbours,
                                              const NormalSmoothingParams& params, int iterations) {
    const std::size_t n = positions.size();
    require_size("smooth_normals: normals", normals.size(), n);
    if (iterations <= 0) return;
    cl_command_queue queue = begin_pass(positions);
    upload_field(queue, normals, workspace_.vectors_a, holders_.vectors_a);
    upload_sliced_rows(queue, neighbours, n, "smooth_normals: neighbour lists", workspace_.sliced_a,
                       holders_.sliced_a);
    cl_kernel kernel = session_.kernel("normal_smoothing");
    // Each pass reads the last one's output where it lies: the normals go to the host once, at
    // the end. A float normal taken to double and back is the same float, so this is the
    // one-pass loop's result exactly.
    holders_.vectors_a = nullptr;
    for (int it = 0; it < iterations; ++it) {
        run_smoothing_pass(kernel, n, workspace_.vectors_a, workspace_.vectors_out.buffer(),
                           params.sigma_f, params.sigma_g_deg);
        std::swap(workspace_.vectors_a, workspace_.vectors_out);
    }
    download_vectors(queue, workspace_.vectors_a, normals);
}

}  // namespace lidar_refine::opencl
