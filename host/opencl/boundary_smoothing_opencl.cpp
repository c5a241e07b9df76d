// SPEC 2.5: boundary position smoothing on the device (kernels/boundary_smoothing.cl). The
// kernel returns each move; it is added to the double position here.
#include "lidar_refine/parallel.hpp"
#include "opencl/opencl_stages.hpp"

namespace lidar_refine::opencl {

void smooth_boundary_positions(
    Session& session, Workspace& ws, const std::vector<Eigen::Vector3d>& positions_in,
    const std::vector<Eigen::Vector3d>& normals, const std::vector<Eigen::Vector3d>& directions,
    const NeighbourLists& xy_neighbours, const NeighbourLists& block_neighbours,
    const BoundaryPositionSmoothingParams& params, std::vector<Eigen::Vector3d>& positions_out) {
    const std::size_t n = positions_in.size();
    require_size("smooth_boundary_positions: normals", normals.size(), n);
    require_size("smooth_boundary_positions: directions", directions.size(), n);
    cl_command_queue queue = session.queue();
    ws.prepare(queue, n);
    upload_positions(queue, positions_in, ws.positions);
    upload_vectors(queue, normals, ws.vectors_a);
    upload_vectors(queue, directions, ws.vectors_b);
    upload_lists(queue, xy_neighbours, n, "smooth_boundary_positions: x-y lists", ws.lists_a);
    upload_lists(queue, block_neighbours, n, "smooth_boundary_positions: block lists", ws.lists_b);
    cl_kernel kernel = session.kernel("boundary_smoothing");
    Args(kernel)
        .buffer(ws.positions.buffer())
        .value(ws.stride())
        .value(static_cast<std::int32_t>(n))
        .buffer(ws.vectors_a.buffer())
        .buffer(ws.vectors_b.buffer())
        .buffer(ws.lists_a.offsets)
        .buffer(ws.lists_a.indices)
        .buffer(ws.lists_b.offsets)
        .buffer(ws.lists_b.indices)
        .value(inverse_square(params.sigma_f))
        .value(inverse_influence_scale(params.sigma_g_deg))
        .buffer(ws.vectors_out.buffer());
    session.enqueue(kernel, n);
    std::vector<Eigen::Vector3d> moves;
    download_vectors(queue, ws.vectors_out, moves);
    positions_out.resize(n);
    parallel_for_chunks(n, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) positions_out[i] = positions_in[i] + moves[i];
    });
}

}  // namespace lidar_refine::opencl
