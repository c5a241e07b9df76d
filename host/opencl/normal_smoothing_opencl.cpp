// SPEC 2.1: bilateral normal smoothing on the device (kernels/normal_smoothing.cl).
#include <cmath>

#include "opencl/opencl_stages.hpp"

namespace lidar_refine::opencl {

float inverse_square(double sigma) { return static_cast<float>(1.0 / (sigma * sigma)); }

float inverse_influence_scale(double sigma_g_deg) {
    return static_cast<float>(1.0 / (1.0 - std::cos(degrees_to_radians(sigma_g_deg))));
}

void smooth_normals(Session& session, Workspace& ws, const std::vector<Eigen::Vector3d>& positions,
                    const std::vector<Eigen::Vector3d>& normals_in,
                    const NeighbourLists& neighbours, const NormalSmoothingParams& params,
                    std::vector<Eigen::Vector3d>& normals_out) {
    const std::size_t n = positions.size();
    require_size("smooth_normals: normals", normals_in.size(), n);
    cl_command_queue queue = session.queue();
    ws.prepare(queue, n);
    upload_positions(queue, positions, ws.positions);
    upload_vectors(queue, normals_in, ws.vectors_a);
    upload_lists(queue, neighbours, n, "smooth_normals: neighbour lists", ws.lists_a);
    cl_kernel kernel = session.kernel("normal_smoothing");
    Args(kernel)
        .buffer(ws.positions.buffer())
        .value(ws.stride())
        .value(static_cast<std::int32_t>(n))
        .buffer(ws.vectors_a.buffer())
        .buffer(ws.lists_a.offsets)
        .buffer(ws.lists_a.indices)
        .value(inverse_square(params.sigma_f))
        .value(inverse_influence_scale(params.sigma_g_deg))
        .buffer(ws.vectors_out.buffer());
    session.enqueue(kernel, n);
    download_vectors(queue, ws.vectors_out, normals_out);
}

}  // namespace lidar_refine::opencl
