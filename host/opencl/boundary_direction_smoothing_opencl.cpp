// SPEC 2.4: boundary direction smoothing on the device
// (kernels/boundary_direction_smoothing.cl).
#include "opencl/opencl_stages.hpp"

namespace lidar_refine::opencl {

void smooth_boundary_directions(Session& session, Workspace& ws,
                                const std::vector<Eigen::Vector3d>& positions,
                                const std::vector<Eigen::Vector3d>& directions_in,
                                const NeighbourLists& xy_neighbours,
                                const NeighbourLists& block_neighbours,
                                const BoundaryDirectionSmoothingParams& params,
                                std::vector<Eigen::Vector3d>& directions_out) {
    const std::size_t n = positions.size();
    require_size("smooth_boundary_directions: directions", directions_in.size(), n);
    cl_command_queue queue = session.queue();
    ws.prepare(queue, n);
    upload_positions(queue, positions, ws.positions);
    upload_vectors(queue, directions_in, ws.vectors_a);
    upload_lists(queue, xy_neighbours, n, "smooth_boundary_directions: x-y lists", ws.lists_a);
    upload_lists(queue, block_neighbours, n, "smooth_boundary_directions: block lists", ws.lists_b);
    cl_kernel kernel = session.kernel("boundary_direction_smoothing");
    Args(kernel)
        .buffer(ws.positions.buffer())
        .value(ws.stride())
        .value(static_cast<std::int32_t>(n))
        .buffer(ws.vectors_a.buffer())
        .buffer(ws.lists_a.offsets)
        .buffer(ws.lists_a.indices)
        .buffer(ws.lists_b.offsets)
        .buffer(ws.lists_b.indices)
        .value(inverse_square(params.sigma_f))
        .value(inverse_influence_scale(params.sigma_g_deg))
        .buffer(ws.vectors_out.buffer());
    session.enqueue(kernel, n);
    download_vectors(queue, ws.vectors_out, directions_out);
}

}  // namespace lidar_refine::opencl
