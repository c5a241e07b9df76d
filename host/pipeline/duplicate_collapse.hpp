#pragma once
// Exact duplicates refined as one point (algorithm.md D2a): the first occurrence of a position,
// in input order, stands for every copy during the stages, so that no neighbour row holds a
// stack of copies (20,000 points at two positions made rows of 10,000 and gigabytes of lists),
// and the copies take its results afterwards. A cloud without duplicates is left untouched.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "lidar_refine/point_cloud.hpp"

namespace lidar_refine {

class DuplicateCollapse {
  public:
    /// Finds the copies among the original points of `cloud` (only when it holds no inserted
    /// point yet) and, when there are any, replaces `cloud` by the cloud of representatives.
    explicit DuplicateCollapse(PointCloud& cloud);

    /// Points whose position equals an earlier point's exactly.
    std::size_t duplicates() const { return duplicates_; }

    /// Per point of the collapsed cloud, the index of the input point it stands for (the first
    /// occurrence of its position); empty when the cloud had no duplicates.
    std::vector<std::size_t> representative_inputs() const;

    /// `refined` (the representatives after the stages, inserted points after them) back as the
    /// whole cloud: every copy takes its representative's position, normal, label and roof
    /// block and keeps its own class and attribute record; inserted points follow. `directions`
    /// (one per point of `refined`, or empty) is expanded the same way.
    void expand(PointCloud& refined, std::vector<Eigen::Vector3d>& directions) const;

  private:
    PointCloud full_;                     // the input, moved out; empty without duplicates
    std::vector<std::uint32_t> slot_of_;  // per input point: its representative's index
    std::size_t duplicates_ = 0;
};

}  // namespace lidar_refine
