#include "pipeline/point_subset.hpp"

#include <stdexcept>
#include <string>

namespace lidar_refine {

PointSubset::PointSubset(const std::vector<std::uint8_t>& member) : slot_of_(member.size(), -1) {
    for (std::size_t i = 0; i < member.size(); ++i) {
        if (member[i] == 0) continue;
        slot_of_[i] = static_cast<std::int32_t>(members_.size());
        members_.push_back(static_cast<std::uint32_t>(i));
    }
}

NeighbourLists PointSubset::restrict(const NeighbourLists& lists) const {
    if (lists.point_count() != slot_of_.size()) {
        throw std::logic_error("PointSubset::restrict: lists of " +
                               std::to_string(lists.point_count()) + " points for a cloud of " +
                               std::to_string(slot_of_.size()));
    }
    NeighbourLists part;
    part.offsets.reserve(members_.size() + 1);
    for (const std::uint32_t i : members_) {
        for (const std::int32_t* j = lists.begin(i); j != lists.end(i); ++j) {
            const std::int32_t slot = slot_of_[static_cast<std::size_t>(*j)];
            if (slot < 0) {
                throw std::logic_error("PointSubset::restrict: point " + std::to_string(i) +
                                       " reads point " + std::to_string(*j) +
                                       ", which is not in the subset");
            }
            part.indices.push_back(slot);
        }
        part.offsets.push_back(static_cast<std::int32_t>(part.indices.size()));
    }
    return part;
}

}  // namespace lidar_refine
