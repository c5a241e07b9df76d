#include "neighbours/point_search.hpp"

namespace lidar_refine {

PointSearch::PointSearch(const std::vector<Eigen::Vector3d>& points, double max_radius)
    : points_(points), max_radius_(max_radius) {
    if (max_radius > 0.0 && GridIndex::fits(points, max_radius)) grid_.emplace(points, max_radius);
}

const PointIndex& PointSearch::tree() const {
    std::call_once(tree_once_,
                   [&] { tree_ = std::make_unique<PointIndex>(points_, SearchSpace::k3d); });
    return *tree_;
}

void PointSearch::radius_search(const Eigen::Vector3d& query, double radius,
                                std::vector<Neighbour>& out) const {
    if (grid_) {
        grid_->radius_search(query, radius, out);
    } else {
        tree().radius_search(query, radius, out);
    }
}

Neighbour PointSearch::nearest(const Eigen::Vector3d& query) const {
    Neighbour found{0, 0.0};
    if (grid_ && grid_->nearest(query, max_radius_, found)) return found;
    thread_local std::vector<Neighbour> answer;
    tree().knn_search(query, 1, answer);
    return answer.front();
}

}  // namespace lidar_refine
