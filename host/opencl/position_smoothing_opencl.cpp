// algorithm.md 2.2: bilateral position smoothing on the device (kernels/position_smoothing.cl). The
// kernel returns the move along n_p; it is added to the double position here.
#include "core/parallel.hpp"
#include "opencl/opencl_backend.hpp"

namespace lidar_refine::opencl {

void OpenClBackend::smooth_positions(const std::vector<Eigen::Vector3d>& positions_in,
                                     const std::vector<Eigen::Vector3d>& normals,
                                     const NeighbourLists& neighbours,
                                     const PositionSmoothingParams& params,
                                     std::vector<Eigen::Vector3d>& positions_out) {
    const std::size_t n = positions_in.size();
    require_size("smooth_positions: normals", normals.size(), n);
    cl_command_queue queue = begin_pass(positions_in);
    upload_field(queue, normals, workspace_.vectors_a, holders_.vectors_a);
    upload_sliced_rows(queue, neighbours, n, "smooth_positions: neighbour lists",
                       workspace_.sliced_a, holders_.sliced_a);
    workspace_.floats_a.resize(queue, n);
    cl_kernel kernel = session_.kernel("position_smoothing");
    run_smoothing_pass(kernel, n, workspace_.vectors_a, workspace_.floats_a, params.sigma_f,
                       params.sigma_g_deg);
    const std::vector<float> moves = workspace_.floats_a.download(queue);
    positions_out.resize(n);
    parallel_for_each_point(n, [&](std::size_t i) {
        positions_out[i] = positions_in[i] + static_cast<double>(moves[i]) * normals[i];
    });
}

}  // namespace lidar_refine::opencl
