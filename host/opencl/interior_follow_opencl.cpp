// SPEC 2.6 + D8: the interior follow-up on the device (kernels/interior_follow.cl). Boundary
// moves are taken in double here, the kernel picks each interior point's pushing boundary
// point, and the chosen move is added in double.
#include "lidar_refine/parallel.hpp"
#include "opencl/opencl_stages.hpp"

namespace lidar_refine::opencl {

void follow_interior(Session& session, Workspace& ws, const std::vector<Eigen::Vector3d>& before,
                     const std::vector<Eigen::Vector3d>& after,
                     const NeighbourLists& boundary_neighbours,
                     std::vector<Eigen::Vector3d>& positions_out,
                     std::vector<std::uint8_t>& followed_out) {
    const std::size_t n = before.size();
    require_size("follow_interior: positions after the pass", after.size(), n);
    cl_command_queue queue = session.queue();
    ws.prepare(queue, n);
    std::vector<Eigen::Vector3d> moves(n);
    parallel_for_chunks(n, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) moves[i] = after[i] - before[i];
    });
    upload_positions(queue, before, ws.positions);
    upload_vectors(queue, moves, ws.vectors_a);
    upload_lists(queue, boundary_neighbours, n, "follow_interior: boundary lists", ws.lists_a);
    ws.ints_out.resize(queue, n);
    cl_kernel kernel = session.kernel("interior_follow");
    Args(kernel)
        .buffer(ws.positions.buffer())
        .value(ws.stride())
        .value(static_cast<std::int32_t>(n))
        .buffer(ws.vectors_a.buffer())
        .buffer(ws.lists_a.offsets)
        .buffer(ws.lists_a.indices)
        .buffer(ws.ints_out);
    session.enqueue(kernel, n);
    const std::vector<cl_int> chosen = ws.ints_out.download(queue);
    positions_out.resize(n);
    followed_out.assign(n, 0);
    parallel_for_chunks(n, [&](std::size_t begin, std::size_t end) {
        for (std::size_t q = begin; q < end; ++q) {
            positions_out[q] = after[q];
            if (chosen[q] >= 0) {
                positions_out[q] += moves[static_cast<std::size_t>(chosen[q])];
                followed_out[q] = 1;
            }
        }
    });
}

}  // namespace lidar_refine::opencl
