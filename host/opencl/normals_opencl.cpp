// SPEC D3: PCA normals on the device: a plane per point (kernels/normals.cl), then the best
// fitting plane of each point's neighbourhood (kernels/best_plane.cl).
#include "opencl/opencl_stages.hpp"

namespace lidar_refine::opencl {

void estimate_normals(Session& session, Workspace& ws,
                      const std::vector<Eigen::Vector3d>& positions,
                      const NeighbourLists& neighbours, std::vector<Eigen::Vector3d>& normals_out) {
    const std::size_t n = positions.size();
    cl_command_queue queue = session.queue();
    ws.prepare(queue, n);
    upload_positions(queue, positions, ws.positions);
    upload_lists(queue, neighbours, n, "normals: neighbour lists", ws.lists_a);
    ws.floats_a.resize(queue, n);
    cl_kernel kernel = session.kernel("normals");
    Args(kernel)
        .buffer(ws.positions.buffer())
        .value(ws.stride())
        .value(static_cast<std::int32_t>(n))
        .buffer(ws.lists_a.offsets)
        .buffer(ws.lists_a.indices)
        .buffer(ws.vectors_a.buffer())
        .buffer(ws.vectors_b.buffer())
        .buffer(ws.floats_a);
    session.enqueue(kernel, n);
    cl_kernel choose = session.kernel("best_plane");
    Args(choose)
        .buffer(ws.positions.buffer())
        .value(ws.stride())
        .value(static_cast<std::int32_t>(n))
        .buffer(ws.lists_a.offsets)
        .buffer(ws.lists_a.indices)
        .buffer(ws.vectors_a.buffer())
        .buffer(ws.vectors_b.buffer())
        .buffer(ws.floats_a)
        .buffer(ws.vectors_out.buffer());
    session.enqueue(choose, n);
    download_vectors(queue, ws.vectors_out, normals_out);
}

}  // namespace lidar_refine::opencl
