// SPEC 2.2: bilateral position smoothing on the device (kernels/position_smoothing.cl). The
// kernel returns the move along n_p; it is added to the double position here.
#include "lidar_refine/parallel.hpp"
#include "opencl/opencl_stages.hpp"

namespace lidar_refine::opencl {

void smooth_positions(Session& session, Workspace& ws,
                      const std::vector<Eigen::Vector3d>& positions_in,
                      const std::vector<Eigen::Vector3d>& normals, const NeighbourLists& neighbours,
                      const PositionSmoothingParams& params,
                      std::vector<Eigen::Vector3d>& positions_out) {
    const std::size_t n = positions_in.size();
    require_size("smooth_positions: normals", normals.size(), n);
    cl_command_queue queue = session.queue();
    ws.prepare(queue, n);
    upload_positions(queue, positions_in, ws.positions);
    upload_vectors(queue, normals, ws.vectors_a);
    upload_lists(queue, neighbours, n, "smooth_positions: neighbour lists", ws.lists_a);
    ws.floats_a.resize(queue, n);
    cl_kernel kernel = session.kernel("position_smoothing");
    Args(kernel)
        .buffer(ws.positions.buffer())
        .value(ws.stride())
        .value(static_cast<std::int32_t>(n))
        .buffer(ws.vectors_a.buffer())
        .buffer(ws.lists_a.offsets)
        .buffer(ws.lists_a.indices)
        .value(inverse_square(params.sigma_f))
        .value(inverse_influence_scale(params.sigma_g_deg))
        .buffer(ws.floats_a);
    session.enqueue(kernel, n);
    const std::vector<float> moves = ws.floats_a.download(queue);
    positions_out.resize(n);
    parallel_for_chunks(n, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            positions_out[i] = positions_in[i] + static_cast<double>(moves[i]) * normals[i];
        }
    });
}

}  // namespace lidar_refine::opencl
