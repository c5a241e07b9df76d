// algorithm.md 2.3: boundary directions on the device (kernels/boundary_direction_estimation.cl).
#include "opencl/opencl_backend.hpp"

namespace lidar_refine::opencl {

void OpenClBackend::estimate_boundary_directions(const std::vector<Eigen::Vector3d>& positions,
                                                 const NeighbourLists& neighbours,
                                                 std::vector<Eigen::Vector3d>& directions_out) {
    const std::size_t n = positions.size();
    cl_command_queue queue = begin_pass(positions);
    upload_rows(queue, neighbours, n, "boundary directions: neighbour lists", workspace_.lists_a,
                holders_.lists_a);
    cl_kernel kernel = session_.kernel("boundary_direction_estimation");
    KernelArgs(kernel)
        .points(workspace_.positions, n)
        .lists(workspace_.lists_a)
        .field(workspace_.vectors_out);
    run_pass(kernel, n, directions_out);
}

}  // namespace lidar_refine::opencl
