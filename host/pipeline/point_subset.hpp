#pragma once
// The points a boundary stage reads or writes, gathered into a cloud of their own so that the
// stage's passes run over them alone. Boundary stages touch the boundary points (7-30% of a
// cloud) and the interior points next to them; run over the whole cloud, every pass moved
// every point's fields to the device and back for rows that are empty. The members keep their
// input order and their rows keep theirs, so a pass computes the same bytes on the subset as
// on the whole cloud.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "neighbours/neighbours.hpp"

namespace lidar_refine {

class PointSubset {
  public:
    /// The points i with `member[i] != 0`, in increasing order.
    explicit PointSubset(const std::vector<std::uint8_t>& member);

    std::size_t size() const { return members_.size(); }
    /// Per member, its index in the whole cloud.
    const std::vector<std::uint32_t>& members() const { return members_; }

    /// The members' values of a per-point field of the whole cloud.
    template <typename T>
    std::vector<T> gather(const std::vector<T>& whole) const {
        std::vector<T> part(members_.size());
        for (std::size_t k = 0; k < members_.size(); ++k) part[k] = whole[members_[k]];
        return part;
    }

    /// Writes the members' values back into a per-point field of the whole cloud.
    template <typename T>
    void scatter(const std::vector<T>& part, std::vector<T>& whole) const {
        for (std::size_t k = 0; k < members_.size(); ++k) whole[members_[k]] = part[k];
    }

    /// The members' rows of `lists` (rows of the whole cloud), with every neighbour renumbered
    /// as a member. Throws std::logic_error if a member's row names a point outside the subset:
    /// the subset must hold everything its members read.
    NeighbourLists restrict(const NeighbourLists& lists) const;

  private:
    std::vector<std::uint32_t> members_;
    std::vector<std::int32_t> slot_of_;  // per point of the whole cloud: its member index or -1
};

}  // namespace lidar_refine
