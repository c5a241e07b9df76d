// The only file that includes nanoflann: everything else sees PointIndex and NeighbourLists.
#include "neighbours/neighbours.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nanoflann.hpp>

#include "core/parallel.hpp"
#include "lidar_refine/error.hpp"
#include "neighbours/csr_builder.hpp"

namespace lidar_refine {
namespace {

// Presents points [first, size) of the shared storage to nanoflann as points [0, size - first).
struct StorageView {
    const std::vector<Eigen::Vector3d>* points;
    std::size_t first;

    std::size_t kdtree_get_point_count() const { return points->size() - first; }
    double kdtree_get_pt(std::size_t i, std::size_t dim) const { return (*points)[first + i][dim]; }
    template <class BBox>
    bool kdtree_get_bbox(BBox&) const {
        return false;
    }
};

using Metric3d = nanoflann::L2_Simple_Adaptor<double, StorageView, double, std::uint32_t>;
using Metric2d = nanoflann::L2_Simple_Adaptor<double, StorageView, double, std::uint32_t>;
using StaticTree3d = nanoflann::KDTreeSingleIndexAdaptor<Metric3d, StorageView, 3, std::uint32_t>;
using StaticTree2d = nanoflann::KDTreeSingleIndexAdaptor<Metric2d, StorageView, 2, std::uint32_t>;
using DynamicTree3d =
    nanoflann::KDTreeSingleIndexDynamicAdaptor<Metric3d, StorageView, 3, std::uint32_t>;
using DynamicTree2d =
    nanoflann::KDTreeSingleIndexDynamicAdaptor<Metric2d, StorageView, 2, std::uint32_t>;

constexpr std::size_t kLeafSize = 16;

}  // namespace

struct PointIndex::Impl {
    SearchSpace space;
    std::vector<Eigen::Vector3d> points;
    std::size_t static_count;
    StorageView static_view;
    StorageView dynamic_view;
    std::unique_ptr<StaticTree3d> static3d;
    std::unique_ptr<StaticTree2d> static2d;
    std::unique_ptr<DynamicTree3d> dynamic3d;
    std::unique_ptr<DynamicTree2d> dynamic2d;

    Impl(const std::vector<Eigen::Vector3d>& input, SearchSpace s)
        : space(s), points(input), static_count(input.size()) {
        static_view = StorageView{&points, 0};
        dynamic_view = StorageView{&points, static_count};
        if (static_count == 0) return;
        const nanoflann::KDTreeSingleIndexAdaptorParams params(kLeafSize);
        if (space == SearchSpace::k3d) {
            static3d = std::make_unique<StaticTree3d>(3, static_view, params);
        } else {
            static2d = std::make_unique<StaticTree2d>(2, static_view, params);
        }
    }

    // All points with squared distance <= radius_sq, sorted by (distance, index). Taking the
    // squared radius keeps a k-th neighbour distance exact (sqrt then square may round down).
    void radius_sq_search(const Eigen::Vector3d& query, double radius_sq,
                          std::vector<Neighbour>& out) const {
        out.clear();
        const auto base = static_cast<std::uint32_t>(static_count);
        if (static3d) radius_in(*static3d, query.data(), radius_sq, 0, out);
        if (static2d) radius_in(*static2d, query.data(), radius_sq, 0, out);
        if (dynamic3d) radius_in(*dynamic3d, query.data(), radius_sq, base, out);
        if (dynamic2d) radius_in(*dynamic2d, query.data(), radius_sq, base, out);
        std::sort(out.begin(), out.end(), NeighbourOrder{});
    }

    template <class Tree>
    static void radius_in(const Tree& tree, const double* query, double radius_sq,
                          std::uint32_t base, std::vector<Neighbour>& out) {
        std::vector<std::pair<std::uint32_t, double>> matches;
        // nanoflann's radius test is strict; widen by one ulp-scale step and filter exactly.
        const double widened = radius_sq * (1.0 + 1e-12) + std::numeric_limits<double>::min();
        nanoflann::RadiusResultSet<double, std::uint32_t> result(widened, matches);
        tree.findNeighbors(result, query, nanoflann::SearchParams(32, 0.0f, false));
        for (const auto& match : matches) {
            if (match.second <= radius_sq) out.push_back({match.first + base, match.second});
        }
    }
};

PointIndex::PointIndex(const std::vector<Eigen::Vector3d>& points, SearchSpace space)
    : impl_(std::make_unique<Impl>(points, space)) {
    for (const auto& p : points) {
        if (!p.allFinite()) throw InputError("neighbours: point coordinates must be finite");
    }
}

PointIndex::~PointIndex() = default;
PointIndex::PointIndex(PointIndex&&) noexcept = default;
PointIndex& PointIndex::operator=(PointIndex&&) noexcept = default;

std::size_t PointIndex::size() const { return impl_->points.size(); }
SearchSpace PointIndex::space() const { return impl_->space; }
const Eigen::Vector3d& PointIndex::point(std::size_t i) const { return impl_->points[i]; }

void PointIndex::radius_search(const Eigen::Vector3d& query, double radius,
                               std::vector<Neighbour>& out) const {
    out.clear();
    if (!(radius >= 0.0)) return;
    impl_->radius_sq_search(query, radius * radius, out);
}

void PointIndex::knn_search(const Eigen::Vector3d& query, std::size_t k,
                            std::vector<Neighbour>& out) const {
    out.clear();
    const std::size_t n = size();
    k = std::min(k, n);
    if (k == 0) return;
    // Ask each tree for k+extra candidates, then keep exactly k by (distance, index), so ties at
    // the k-th distance are broken by index rather than by tree layout.
    const std::size_t ask = std::min(n, k + 8);
    auto collect = [&](const auto& tree, std::size_t tree_size, std::uint32_t base) {
        const std::size_t want = std::min(ask, tree_size);
        std::vector<std::uint32_t> idx(want);
        std::vector<double> dist(want);
        nanoflann::KNNResultSet<double, std::uint32_t> result(want);
        result.init(idx.data(), dist.data());
        tree.findNeighbors(result, query.data(), nanoflann::SearchParams());
        for (std::size_t i = 0; i < result.size(); ++i) out.push_back({idx[i] + base, dist[i]});
    };
    const std::size_t dynamic_count = n - impl_->static_count;
    const auto base = static_cast<std::uint32_t>(impl_->static_count);
    if (impl_->static3d) collect(*impl_->static3d, impl_->static_count, 0);
    if (impl_->static2d) collect(*impl_->static2d, impl_->static_count, 0);
    if (impl_->dynamic3d) collect(*impl_->dynamic3d, dynamic_count, base);
    if (impl_->dynamic2d) collect(*impl_->dynamic2d, dynamic_count, base);
    std::sort(out.begin(), out.end(), NeighbourOrder{});
    // Points tied with the k-th may lie beyond the candidates asked for; a radius query at the
    // k-th distance finds them all, so the tie-break by index is exact.
    if (out.size() > k && out[k - 1].distance_sq == out[k].distance_sq) {
        const double kth = out[k - 1].distance_sq;
        std::vector<Neighbour> ties;
        impl_->radius_sq_search(query, kth, ties);
        out = std::move(ties);
    }
    if (out.size() > k) out.resize(k);
}

std::uint32_t PointIndex::add_point(const Eigen::Vector3d& point) {
    if (!point.allFinite()) throw InputError("neighbours: point coordinates must be finite");
    impl_->points.push_back(point);
    const auto index = static_cast<std::uint32_t>(impl_->points.size() - 1);
    const auto local = static_cast<std::uint32_t>(index - impl_->static_count);
    const nanoflann::KDTreeSingleIndexAdaptorParams params(kLeafSize);
    // The dynamic trees read `points` through the view; push_back may move the storage, but the
    // view holds a pointer to the vector, not to its elements.
    if (impl_->space == SearchSpace::k3d) {
        if (!impl_->dynamic3d) {
            impl_->dynamic3d = std::make_unique<DynamicTree3d>(3, impl_->dynamic_view, params);
        } else {
            impl_->dynamic3d->addPoints(local, local);
        }
    } else {
        if (!impl_->dynamic2d) {
            impl_->dynamic2d = std::make_unique<DynamicTree2d>(2, impl_->dynamic_view, params);
        } else {
            impl_->dynamic2d->addPoints(local, local);
        }
    }
    return index;
}

namespace {

// CSR lists from a query that fills `found` for point i.
template <class Query>
NeighbourLists build_lists(std::size_t n, const Query& query) {
    return build_rows(n, [&](std::size_t i, std::vector<std::int32_t>& row) {
        thread_local std::vector<Neighbour> found;
        query(i, found);
        for (const Neighbour& nb : found) row.push_back(static_cast<std::int32_t>(nb.index));
    });
}

void drop_self(std::size_t i, std::vector<Neighbour>& found) {
    found.erase(std::remove_if(found.begin(), found.end(),
                               [i](const Neighbour& nb) { return nb.index == i; }),
                found.end());
}

}  // namespace

NeighbourLists build_radius_lists(const PointIndex& index, double radius, SelfPolicy self) {
    return build_lists(index.size(), [&](std::size_t i, std::vector<Neighbour>& found) {
        index.radius_search(index.point(i), radius, found);
        if (self == SelfPolicy::kExclude) drop_self(i, found);
    });
}

NeighbourLists build_knn_lists(const PointIndex& index, std::size_t k, SelfPolicy self) {
    return build_lists(index.size(), [&](std::size_t i, std::vector<Neighbour>& found) {
        if (self == SelfPolicy::kExclude) {
            index.knn_search(index.point(i), k + 1, found);
            // With duplicates the point itself may not be among the k+1; drop it if present,
            // otherwise drop the farthest so exactly k remain.
            const std::size_t before = found.size();
            drop_self(i, found);
            if (found.size() == before && found.size() > k) found.pop_back();
        } else {
            index.knn_search(index.point(i), k, found);
        }
    });
}

}  // namespace lidar_refine
