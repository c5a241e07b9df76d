#pragma once
// The OpenCL engine as a backend: one Session (queue on the device's shared context) and one
// Workspace per object. Each member is defined in its stage's file, host/opencl/<stage>_opencl.cpp
// (the twin of host/reference/<stage>_reference.cpp and kernels/<stage>.cl): it converts the
// double arrays into float fields, runs its kernel over all points and converts the result
// back. Displacements come back as float offsets that are added to the double positions on the
// host (algorithm.md D1).

#include <CL/cl.h>

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "lidar_refine/opencl.hpp"
#include "opencl/runtime/kernel_args.hpp"
#include "opencl/runtime/session.hpp"
#include "opencl/runtime/transfer.hpp"
#include "opencl/runtime/workspace.hpp"
#include "pipeline/compute_backend.hpp"

namespace lidar_refine::opencl {

class OpenClBackend final : public ComputeBackend {
  public:
    explicit OpenClBackend(const OpenClOptions& options);

    std::string name() const override;
    /// The engine's lists come from the grid (host/neighbours/grid_index.hpp).
    RowSearch row_search() const override { return RowSearch::kGrid; }
    /// Held inputs stay on the device between passes: a smoothing stage's lists and unchanged
    /// fields are uploaded (and checked) once per stage instead of once per pass.
    void hold_inputs(const std::vector<const void*>& inputs) override;
    void release_inputs() override;

    void estimate_normals(const std::vector<Eigen::Vector3d>& positions,
                          const NeighbourLists& neighbours,
                          std::vector<Eigen::Vector3d>& normals_out) override;
    void estimate_normals_consuming(const std::vector<Eigen::Vector3d>& positions,
                                    NeighbourLists&& neighbours,
                                    std::vector<Eigen::Vector3d>& normals_out) override;
    void detect_boundary(const std::vector<Eigen::Vector3d>& positions,
                         const std::vector<Eigen::Vector3d>& normals,
                         const NeighbourLists& neighbours, const BoundaryParams& params,
                         BoundaryDetection& out) override;
    void detect_boundary_consuming(const std::vector<Eigen::Vector3d>& positions,
                                   const std::vector<Eigen::Vector3d>& normals,
                                   NeighbourLists&& neighbours, const BoundaryParams& params,
                                   BoundaryDetection& out) override;
    void smooth_normals(const std::vector<Eigen::Vector3d>& positions,
                        const std::vector<Eigen::Vector3d>& normals_in,
                        const NeighbourLists& neighbours, const NormalSmoothingParams& params,
                        std::vector<Eigen::Vector3d>& normals_out) override;
    void smooth_normals_repeatedly(const std::vector<Eigen::Vector3d>& positions,
                                   std::vector<Eigen::Vector3d>& normals,
                                   const NeighbourLists& neighbours,
                                   const NormalSmoothingParams& params, int iterations) override;
    void smooth_positions(const std::vector<Eigen::Vector3d>& positions_in,
                          const std::vector<Eigen::Vector3d>& normals,
                          const NeighbourLists& neighbours, const PositionSmoothingParams& params,
                          std::vector<Eigen::Vector3d>& positions_out) override;
    void estimate_boundary_directions(const std::vector<Eigen::Vector3d>& positions,
                                      const NeighbourLists& neighbours,
                                      std::vector<Eigen::Vector3d>& directions_out) override;
    void smooth_boundary_directions(const std::vector<Eigen::Vector3d>& positions,
                                    const std::vector<Eigen::Vector3d>& directions_in,
                                    const NeighbourLists& xy_neighbours,
                                    const NeighbourLists& block_neighbours,
                                    const BoundaryDirectionSmoothingParams& params,
                                    std::vector<Eigen::Vector3d>& directions_out) override;
    void smooth_boundary_positions(const std::vector<Eigen::Vector3d>& positions_in,
                                   const std::vector<Eigen::Vector3d>& normals,
                                   const std::vector<Eigen::Vector3d>& directions,
                                   const NeighbourLists& xy_neighbours,
                                   const NeighbourLists& block_neighbours,
                                   const BoundaryPositionSmoothingParams& params,
                                   std::vector<Eigen::Vector3d>& positions_out) override;
    void follow_interior(const std::vector<Eigen::Vector3d>& before,
                         const std::vector<Eigen::Vector3d>& after,
                         const NeighbourLists& boundary_neighbours,
                         std::vector<Eigen::Vector3d>& positions_out,
                         std::vector<std::uint8_t>& followed_out) override;

    // Up-sampling and feature enhancing in colour passes (interior_upsampling_opencl.cpp,
    // boundary_upsampling_opencl.cpp, feature_enhancing_opencl.cpp).
    PassCounts upsample_interior(PointCloud& cloud, const GapFillRule& rule) override;
    PassCounts upsample_boundary(PointCloud& cloud, std::vector<Eigen::Vector3d>& directions,
                                 const GapFillRule& rule) override;
    FeatureCounts enhance_features(PointCloud& cloud, std::vector<Eigen::Vector3d>& directions,
                                   double detect_radius, double sigma_g,
                                   const GapFillRule& interior,
                                   const GapFillRule& boundary) override;

  private:
    // Which input each device slot holds, while that input is held (nullptr otherwise).
    struct Holders {
        const void* positions = nullptr;
        const void* vectors_a = nullptr;
        const void* vectors_b = nullptr;
        const void* lists_a = nullptr;
        const void* lists_b = nullptr;
        const void* lists_c = nullptr;
        const void* sliced_a = nullptr;
    };

    // Every pass starts so: the workspace sized for `positions` and the positions on the
    // device. Returns the queue the pass's other uploads go to.
    cl_command_queue begin_pass(const std::vector<Eigen::Vector3d>& positions);
    // Uploads `vectors` into `field` / `lists` into `slot` unless the slot already holds them
    // and they are held; `holder` tracks the slot.
    void upload_field(cl_command_queue queue, const std::vector<Eigen::Vector3d>& vectors,
                      PointField& field, const void*& holder);
    void upload_rows(cl_command_queue queue, const NeighbourLists& lists, std::size_t count,
                     const std::string& what, DeviceLists& slot, const void*& holder);
    // upload_rows for the kernels that read rows in slices of the work-group size.
    void upload_sliced_rows(cl_command_queue queue, const NeighbourLists& lists, std::size_t count,
                            const std::string& what, DeviceSlicedLists& slot, const void*& holder);
    // upload_lists_releasing into `slot`, which then mirrors no host object (`holder` cleared).
    void upload_rows_releasing(cl_command_queue queue, NeighbourLists&& lists, std::size_t count,
                               const std::string& what, DeviceLists& slot, const void*& holder);
    bool is_held(const void* input) const;
    // Runs `upload` unless the slot `holder` tracks already holds `input` (only held inputs are
    // ever recorded, so an input that is not held is always uploaded).
    template <class Upload>
    void upload_unless_resident(const void* input, const void*& holder, Upload&& upload) {
        if (holder == input) return;
        holder = nullptr;  // the slot is being overwritten
        upload();
        holder = is_held(input) ? input : nullptr;
    }
    // Runs `kernel` over `count` points and downloads its 3-component output (vectors_out).
    // The two normal-estimation kernels on the lists in lists_a.
    void run_normal_estimation(const std::vector<Eigen::Vector3d>& positions,
                               std::vector<Eigen::Vector3d>& normals_out);
    // detect_boundary; with `release` set, frees *release once the rows are on the device and
    // the device rows after the pass.
    void run_boundary_detection(const std::vector<Eigen::Vector3d>& positions,
                                const std::vector<Eigen::Vector3d>& normals,
                                const NeighbourLists& neighbours, NeighbourLists* release,
                                const BoundaryParams& params, BoundaryDetection& out);
    void run_pass(cl_kernel kernel, std::size_t count, std::vector<Eigen::Vector3d>& out);
    // Sets the arguments the two bilateral smoothing kernels share (the positions, `input`, the
    // rows in slices of sliced_a, the weights) and launches them over `count` points in work
    // groups of the rows' slice, after `output` is set as the last argument.
    void run_smoothing_pass(cl_kernel kernel, std::size_t count, const PointField& input,
                            const DeviceBuffer& output, double sigma_f, double sigma_g_deg);

    Session session_;
    Workspace workspace_;
    std::vector<std::vector<const void*>> held_;  // the holds in force, latest last
    Holders holders_;
    std::size_t prepared_count_ = 0;
    int prepared_stride_ = 0;
};

}  // namespace lidar_refine::opencl
