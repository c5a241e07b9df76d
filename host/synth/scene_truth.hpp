#pragma once
// The SceneTruth of every synthetic scene: a set of roof blocks (and, for tiles, a ground
// rectangle), with a uniform bucket grid so that queries on large tiles touch few roofs.
// Private to host/synth.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "synth/roof_geometry.hpp"
#include "synth/synth.hpp"

namespace lidar_refine::synth {

/// Flat ground over an x-y rectangle, world coordinates.
struct Ground {
    Eigen::Vector2d lo = Eigen::Vector2d::Zero();
    Eigen::Vector2d hi = Eigen::Vector2d::Zero();
    double z = 0.0;
};

class RoofSceneTruth final : public SceneTruth {
  public:
    /// Roofs and ground must already be in world coordinates.
    explicit RoofSceneTruth(std::vector<Roof> roofs, std::optional<Ground> ground = {});

    double distance_to_surface(const Eigen::Vector3d& world) const override;
    double distance_to_outline(const Eigen::Vector3d& world) const override;
    bool inside_footprint(const Eigen::Vector3d& world) const override;
    Eigen::Vector3d surface_normal(const Eigen::Vector3d& world) const override;
    std::vector<Eigen::Vector3d> sample_surface(double step) const override;
    std::vector<Eigen::Vector3d> sample_outline(double step) const override;
    double distance_to_ground(const Eigen::Vector3d& world) const override;
    double distance_to_feature(const Eigen::Vector3d& world) const override;

    const std::vector<Roof>& roofs() const { return roofs_; }
    /// Index of the roof whose closed footprint holds `xy`, or -1.
    int roof_at(const Eigen::Vector2d& xy) const;
    /// Index of the roof whose closed outline (holes included) holds `xy`, or -1.
    int outline_at(const Eigen::Vector2d& xy) const;
    /// 3D bounding box of the roof surfaces: corners lo and hi.
    std::pair<Eigen::Vector3d, Eigen::Vector3d> bounding_box() const;

  private:
    // Calls visit(roof index) for roofs in order of their bucket's ring around `xy` and stops
    // once every unvisited roof is farther than the best distance found (`visit` returns it).
    template <class Visit>
    double nearest(const Eigen::Vector2d& xy, Visit&& visit) const;
    std::int64_t cell_x(double x) const;
    std::int64_t cell_y(double y) const;

    // The x-y segments of creases and steps of each roof (step edges belong to both roofs).
    struct Segment {
        Eigen::Vector2d a, b;
    };
    static std::vector<std::vector<Segment>> feature_segments(const std::vector<Roof>& roofs);

    std::vector<Roof> roofs_;
    std::vector<std::vector<Segment>> features_;
    std::vector<Eigen::Vector2d> roof_lo_;  // x-y bounding boxes of the outlines
    std::vector<Eigen::Vector2d> roof_hi_;
    std::optional<Ground> ground_;
    Eigen::Vector2d grid_lo_ = Eigen::Vector2d::Zero();
    double cell_ = 1.0;  // metres
    std::int64_t nx_ = 1;
    std::int64_t ny_ = 1;
    std::vector<std::uint32_t> cell_offsets_;  // CSR: roofs of cell (y * nx + x)
    std::vector<std::uint32_t> cell_roofs_;
};

}  // namespace lidar_refine::synth
