// The OpenCL backend: one Session (queue on the device's shared context) and one Workspace
// per object; each Backend call is one kernel pass (host/opencl/*_opencl.cpp).
#include <memory>
#include <string>

#include "lidar_refine/error.hpp"
#include "lidar_refine/log.hpp"
#include "lidar_refine/opencl.hpp"
#include "opencl/opencl_stages.hpp"

namespace lidar_refine {
namespace {

class OpenClBackend final : public Backend {
  public:
    explicit OpenClBackend(const OpenClOptions& options)
        : session_(options), workspace_(session_.context()) {}

    std::string name() const override { return "opencl (" + session_.device().info().name + ")"; }

    void estimate_normals(const std::vector<Eigen::Vector3d>& positions,
                          const NeighbourLists& neighbours,
                          std::vector<Eigen::Vector3d>& normals_out) override {
        opencl::estimate_normals(session_, workspace_, positions, neighbours, normals_out);
    }

    void detect_boundary(const std::vector<Eigen::Vector3d>& positions,
                         const std::vector<Eigen::Vector3d>& normals,
                         const NeighbourLists& neighbours, const BoundaryParams& params,
                         BoundaryDetection& out) override {
        opencl::detect_boundary(session_, workspace_, positions, normals, neighbours, params, out);
    }

    void smooth_normals(const std::vector<Eigen::Vector3d>& positions,
                        const std::vector<Eigen::Vector3d>& normals_in,
                        const NeighbourLists& neighbours, const NormalSmoothingParams& params,
                        std::vector<Eigen::Vector3d>& normals_out) override {
        opencl::smooth_normals(session_, workspace_, positions, normals_in, neighbours, params,
                               normals_out);
    }

    void smooth_positions(const std::vector<Eigen::Vector3d>& positions_in,
                          const std::vector<Eigen::Vector3d>& normals,
                          const NeighbourLists& neighbours, const PositionSmoothingParams& params,
                          std::vector<Eigen::Vector3d>& positions_out) override {
        opencl::smooth_positions(session_, workspace_, positions_in, normals, neighbours, params,
                                 positions_out);
    }

    void estimate_boundary_directions(const std::vector<Eigen::Vector3d>& positions,
                                      const NeighbourLists& neighbours,
                                      std::vector<Eigen::Vector3d>& directions_out) override {
        opencl::estimate_boundary_directions(session_, workspace_, positions, neighbours,
                                             directions_out);
    }

    void smooth_boundary_directions(const std::vector<Eigen::Vector3d>& positions,
                                    const std::vector<Eigen::Vector3d>& directions_in,
                                    const NeighbourLists& xy_neighbours,
                                    const NeighbourLists& block_neighbours,
                                    const BoundaryDirectionSmoothingParams& params,
                                    std::vector<Eigen::Vector3d>& directions_out) override {
        opencl::smooth_boundary_directions(session_, workspace_, positions, directions_in,
                                           xy_neighbours, block_neighbours, params, directions_out);
    }

    void smooth_boundary_positions(const std::vector<Eigen::Vector3d>& positions_in,
                                   const std::vector<Eigen::Vector3d>& normals,
                                   const std::vector<Eigen::Vector3d>& directions,
                                   const NeighbourLists& xy_neighbours,
                                   const NeighbourLists& block_neighbours,
                                   const BoundaryPositionSmoothingParams& params,
                                   std::vector<Eigen::Vector3d>& positions_out) override {
        opencl::smooth_boundary_positions(session_, workspace_, positions_in, normals, directions,
                                          xy_neighbours, block_neighbours, params, positions_out);
    }

    void follow_interior(const std::vector<Eigen::Vector3d>& before,
                         const std::vector<Eigen::Vector3d>& after,
                         const NeighbourLists& boundary_neighbours,
                         std::vector<Eigen::Vector3d>& positions_out,
                         std::vector<std::uint8_t>& followed_out) override {
        opencl::follow_interior(session_, workspace_, before, after, boundary_neighbours,
                                positions_out, followed_out);
    }

  private:
    opencl::Session session_;
    opencl::Workspace workspace_;
};

}  // namespace

std::unique_ptr<Backend> make_opencl_backend(const OpenClOptions& options) {
    return std::make_unique<OpenClBackend>(options);
}

std::unique_ptr<Backend> make_auto_backend(const OpenClOptions& options) {
    try {
        return make_opencl_backend(options);
    } catch (const NoDeviceError& e) {
        if (opencl_required(options)) throw;
        log_warning(std::string(e.what()) + "; using the serial reference backend");
        return make_reference_backend();
    }
}

}  // namespace lidar_refine
