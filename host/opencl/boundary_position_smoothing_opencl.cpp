// algorithm.md 2.5: boundary position smoothing on the device
// (kernels/boundary_position_smoothing.cl). The kernel returns each move; it is added to the double
// position here.
#include "core/parallel.hpp"
#include "opencl/opencl_backend.hpp"

namespace lidar_refine::opencl {

void OpenClBackend::smooth_boundary_positions(const std::vector<Eigen::Vector3d>& positions_in,
                                              const std::vector<Eigen::Vector3d>& normals,
                                              const std::vector<Eigen::Vector3d>& directions,
                                              const NeighbourLists& xy_neighbours,
                                              const NeighbourLists& block_neighbours,
                                              const BoundaryPositionSmoothingParams& params,
                                              std::vector<Eigen::Vector3d>& positions_out) {
    const std::size_t n = positions_in.size();
    require_size("smooth_boundary_positions: normals", normals.size(), n);
    require_size("smooth_boundary_positions: directions", directions.size(), n);
    cl_command_queue queue = session_.queue();
    workspace_.prepare(queue, n);
    upload_positions(queue, positions_in, workspace_.positions);
    upload_vectors(queue, normals, workspace_.vectors_a);
    upload_vectors(queue, directions, workspace_.vectors_b);
    upload_lists(queue, xy_neighbours, n, "smooth_boundary_positions: x-y lists",
                 workspace_.lists_a);
    upload_lists(queue, block_neighbours, n, "smooth_boundary_positions: block lists",
                 workspace_.lists_b);
    cl_kernel kernel = session_.kernel("boundary_position_smoothing");
    KernelArgs(kernel)
        .points(workspace_.positions, n)
        .field(workspace_.vectors_a)
        .field(workspace_.vectors_b)
        .lists(workspace_.lists_a)
        .lists(workspace_.lists_b)
        .value(inverse_square(params.sigma_f))
        .value(inverse_influence_scale(params.sigma_g_deg))
        .field(workspace_.vectors_out);
    session_.enqueue(kernel, n);
    std::vector<Eigen::Vector3d> moves;
    download_vectors(queue, workspace_.vectors_out, moves);
    positions_out.resize(n);
    parallel_for_chunks(n, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) positions_out[i] = positions_in[i] + moves[i];
    });
}

}  // namespace lidar_refine::opencl
