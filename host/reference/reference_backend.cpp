// The serial reference backend: forwards each pass to its reference file.

#include "reference/reference_stages.hpp"

namespace lidar_refine {
namespace {

class ReferenceBackend final : public Backend {
  public:
    std::string name() const override { return "reference"; }

    void estimate_normals(const std::vector<Eigen::Vector3d>& positions,
                          const NeighbourLists& neighbours,
                          std::vector<Eigen::Vector3d>& normals_out) override {
        reference::estimate_normals(positions, neighbours, normals_out);
    }

    void detect_boundary(const std::vector<Eigen::Vector3d>& positions,
                         const std::vector<Eigen::Vector3d>& normals,
                         const NeighbourLists& neighbours, const BoundaryParams& params,
                         BoundaryDetection& out) override {
        reference::detect_boundary(positions, normals, neighbours, params, out);
    }

    void smooth_normals(const std::vector<Eigen::Vector3d>& positions,
                        const std::vector<Eigen::Vector3d>& normals_in,
                        const NeighbourLists& neighbours, const NormalSmoothingParams& params,
                        std::vector<Eigen::Vector3d>& normals_out) override {
        reference::smooth_normals(positions, normals_in, neighbours, params, normals_out);
    }

    void smooth_positions(const std::vector<Eigen::Vector3d>& positions_in,
                          const std::vector<Eigen::Vector3d>& normals,
                          const NeighbourLists& neighbours, const PositionSmoothingParams& params,
                          std::vector<Eigen::Vector3d>& positions_out) override {
        reference::smooth_positions(positions_in, normals, neighbours, params, positions_out);
    }

    void estimate_boundary_directions(const std::vector<Eigen::Vector3d>& positions,
                                      const NeighbourLists& neighbours,
                                      std::vector<Eigen::Vector3d>& directions_out) override {
        reference::estimate_boundary_directions(positions, neighbours, directions_out);
    }

    void smooth_boundary_directions(const std::vector<Eigen::Vector3d>& positions,
                                    const std::vector<Eigen::Vector3d>& directions_in,
                                    const NeighbourLists& xy_neighbours,
                                    const NeighbourLists& block_neighbours,
                                    const BoundaryDirectionSmoothingParams& params,
                                    std::vector<Eigen::Vector3d>& directions_out) override {
        reference::smooth_boundary_directions(positions, directions_in, xy_neighbours,
                                              block_neighbours, params, directions_out);
    }

    void smooth_boundary_positions(const std::vector<Eigen::Vector3d>& positions_in,
                                   const std::vector<Eigen::Vector3d>& normals,
                                   const std::vector<Eigen::Vector3d>& directions,
                                   const NeighbourLists& xy_neighbours,
                                   const NeighbourLists& block_neighbours,
                                   const BoundaryPositionSmoothingParams& params,
                                   std::vector<Eigen::Vector3d>& positions_out) override {
        reference::smooth_boundary_positions(positions_in, normals, directions, xy_neighbours,
                                             block_neighbours, params, positions_out);
    }

    void follow_interior(const std::vector<Eigen::Vector3d>& before,
                         const std::vector<Eigen::Vector3d>& after,
                         const NeighbourLists& boundary_neighbours,
                         std::vector<Eigen::Vector3d>& positions_out,
                         std::vector<std::uint8_t>& followed_out) override {
        reference::follow_interior(before, after, boundary_neighbours, positions_out, followed_out);
    }
};

}  // namespace

std::unique_ptr<Backend> make_reference_backend() { return std::make_unique<ReferenceBackend>(); }

}  // namespace lidar_refine
