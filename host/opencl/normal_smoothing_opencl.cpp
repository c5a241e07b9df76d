// algorithm.md 2.1: bilateral normal smoothing on the device (kernels/normal_smoothing.cl).
#include <cmath>

#include "opencl/opencl_backend.hpp"

namespace lidar_refine::opencl {

void OpenClBackend::smooth_normals(const std::vector<Eigen::Vector3d>& positions,
                                   const std::vector<Eigen::Vector3d>& normals_in,
                                   const NeighbourLists& neighbours,
                                   const NormalSmoothingParams& params,
                                   std::vector<Eigen::Vector3d>& normals_out) {
    const std::size_t n = positions.size();
    require_size("smooth_normals: normals", normals_in.size(), n);
    cl_command_queue queue = begin_pass(positions);
    upload_field(queue, normals_in, workspace_.vectors_a, holders_.vectors_a);
    upload_sliced_rows(queue, neighbours, n, "smooth_normals: neighbour lists", workspace_.sliced_a,
                       holders_.sliced_a);
    cl_kernel kernel = session_.kernel("normal_smoothing");
    KernelArgs(kernel)
        .points(workspace_.positions, n)
        .field(workspace_.vectors_a)
        .sliced_lists(workspace_.sliced_a)
        .bilateral_weights(params.sigma_f, params.sigma_g_deg)
        .field(workspace_.vectors_out);
    run_pass(kernel, n, workspace_.sliced_a.slice, normals_out);
}

}  // namespace lidar_refine::opencl
