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
    cl_command_queue queue = begin_pass(positions_in);
    upload_field(queue, normals, workspace_.vectors_a, holders_.vectors_a);
    upload_field(queue, directions, workspace_.vectors_b, holders_.vectors_b);
    upload_rows(queue, xy_neighbours, n, "smooth_boundary_positions: x-y lists", workspace_.lists_a,
                holders_.lists_a);
    upload_rows(queue, block_neighbours, n, "smooth_boundary_positions: block lists",
                workspace_.lists_b, holders_.lists_b);
    cl_kernel kernel = session_.kernel("boundary_position_smoothing");
    KernelArgs(kernel)
        .points(workspace_.positions, n)
        .field(workspace_.vectors_a)
        .field(workspace_.vectors_b)
        .lists(workspace_.lists_a)
        .lists(workspace_.lists_b)
        .bilateral_weights(params.sigma_f, params.sigma_g_deg)
        .field(workspace_.vectors_out);
    std::vector<Eigen::Vector3d> moves;
    run_pass(kernel, n, moves);
    positions_out.resize(n);
    parallel_for_each_point(n,
                            [&](std::size_t i) { positions_out[i] = positions_in[i] + moves[i]; });
}

}  // namespace lidar_refine::opencl
