// algorithm.md 2.6 + D8: the interior follow-up on the device (kernels/interior_follow.cl).
// Boundary moves are taken in double here, the kernel picks each interior point's pushing boundary
// point, and the chosen move is added in double.
#include "core/parallel.hpp"
#include "opencl/opencl_backend.hpp"

namespace lidar_refine::opencl {

void OpenClBackend::follow_interior(const std::vector<Eigen::Vector3d>& before,
                                    const std::vector<Eigen::Vector3d>& after,
                                    const NeighbourLists& boundary_neighbours,
                                    std::vector<Eigen::Vector3d>& positions_out,
                                    std::vector<std::uint8_t>& followed_out) {
    const std::size_t n = before.size();
    require_size("follow_interior: positions after the pass", after.size(), n);
    cl_command_queue queue = begin_pass(before);
    std::vector<Eigen::Vector3d> moves(n);
    parallel_for_each_point(n, [&](std::size_t i) { moves[i] = after[i] - before[i]; });
    upload_field(queue, moves, workspace_.vectors_a, holders_.vectors_a);
    upload_rows(queue, boundary_neighbours, n, "follow_interior: boundary lists",
                workspace_.lists_c, holders_.lists_c);
    workspace_.ints_out.resize(queue, n);
    cl_kernel kernel = session_.kernel("interior_follow");
    KernelArgs(kernel)
        .points(workspace_.positions, n)
        .field(workspace_.vectors_a)
        .lists(workspace_.lists_c)
        .buffer(workspace_.ints_out);
    session_.enqueue(kernel, n);
    const std::vector<cl_int> chosen = workspace_.ints_out.download(queue);
    positions_out.resize(n);
    followed_out.assign(n, 0);
    parallel_for_each_point(n, [&](std::size_t q) {
        positions_out[q] = after[q];
        if (chosen[q] >= 0) {
            positions_out[q] += moves[static_cast<std::size_t>(chosen[q])];
            followed_out[q] = 1;
        }
    });
}

}  // namespace lidar_refine::opencl
