// algorithm.md 2.4: boundary direction smoothing on the device
// (kernels/boundary_direction_smoothing.cl).
#include "opencl/opencl_backend.hpp"

namespace lidar_refine::opencl {

void OpenClBackend::smooth_boundary_directions(const std::vector<Eigen::Vector3d>& positions,
                                               const std::vector<Eigen::Vector3d>& directions_in,
                                               const NeighbourLists& xy_neighbours,
                                               const NeighbourLists& block_neighbours,
                                               const BoundaryDirectionSmoothingParams& params,
                                               std::vector<Eigen::Vector3d>& directions_out) {
    const std::size_t n = positions.size();
    require_size("smooth_boundary_directions: directions", directions_in.size(), n);
    cl_command_queue queue = begin_pass(positions);
    upload_field(queue, directions_in, workspace_.vectors_a, holders_.vectors_a);
    upload_rows(queue, xy_neighbours, n, "smooth_boundary_directions: x-y lists",
                workspace_.lists_a, holders_.lists_a);
    upload_rows(queue, block_neighbours, n, "smooth_boundary_directions: block lists",
                workspace_.lists_b, holders_.lists_b);
    cl_kernel kernel = session_.kernel("boundary_direction_smoothing");
    KernelArgs(kernel)
        .points(workspace_.positions, n)
        .field(workspace_.vectors_a)
        .lists(workspace_.lists_a)
        .lists(workspace_.lists_b)
        .bilateral_weights(params.sigma_f, params.sigma_g_deg)
        .field(workspace_.vectors_out);
    run_pass(kernel, n, directions_out);
}

}  // namespace lidar_refine::opencl
