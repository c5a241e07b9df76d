#include "cli/stage_comparison.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace lidar_refine::cli {
namespace {

// The 99.9th percentile by the nearest-rank rule: with fewer than 1000 values it is the largest.
double percentile_999(std::vector<double>& values) {
    if (values.empty()) return 0.0;
    const auto rank =
        static_cast<std::size_t>(std::ceil(0.999 * static_cast<double>(values.size())));
    const std::size_t k = std::min(values.size() - 1, rank == 0 ? 0 : rank - 1);
    std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
    return values[k];
}

}  // namespace

const char* quantity_name(Quantity quantity) {
    switch (quantity) {
        case Quantity::kPosition:
            return "position";
        case Quantity::kNormal:
            return "normal";
        case Quantity::kDirection:
            return "direction";
        case Quantity::kLabel:
            return "label";
        case Quantity::kNeighbourCount:
            return "neighbour_count";
    }
    return "unknown";
}

StageTally::StageTally(std::string name, const std::vector<Eigen::Vector3d>& input_positions,
                       const Eigen::Vector3d& origin)
    : input_positions_(input_positions), origin_(origin), seen_(input_positions.size(), false) {
    row_.name = std::move(name);
}

StageTally::Values& StageTally::values_of(Quantity quantity) {
    if (quantity == Quantity::kPosition) return positions_;
    if (quantity == Quantity::kNormal) return normals_;
    return directions_;
}

void StageTally::add(Quantity quantity, std::size_t i, double difference, double tolerance,
                     const Eigen::Vector3d& reference, const Eigen::Vector3d& candidate) {
    Values& values = values_of(quantity);
    values.stats.measured = true;
    values.stats.tolerance = tolerance;
    ++values.stats.compared;
    values.all.push_back(difference);
    values.stats.max = std::max(values.stats.max, difference);
    // NaN counts as over the tolerance: a broken device must not pass.
    if (!(difference <= tolerance)) ++values.stats.over_tolerance;
    if (i < seen_.size() && !seen_[i]) {
        seen_[i] = true;
        ++row_.points;
    }
    if (difference > 0.0 || std::isnan(difference)) {
        const double excess = std::isnan(difference) ? HUGE_VAL : difference / tolerance;
        consider_worst({i, origin_ + input_positions_.at(i), quantity, difference, reference,
                        candidate, excess});
    }
}

void StageTally::add_decision(Quantity quantity, std::size_t i, double reference,
                              double candidate) {
    if (i < seen_.size() && !seen_[i]) {
        seen_[i] = true;
        ++row_.points;
    }
    if (reference == candidate) return;
    ++row_.label_disagreements;
    // A wrong decision outranks any continuous difference within tolerance.
    consider_worst({i, origin_ + input_positions_.at(i), quantity, 1.0,
                    Eigen::Vector3d(reference, 0.0, 0.0), Eigen::Vector3d(candidate, 0.0, 0.0),
                    1e6});
}

void StageTally::fail(const std::string& reason) {
    row_.passed = false;
    row_.note = row_.note.empty() ? reason : row_.note + "; " + reason;
}

void StageTally::consider_worst(DifferingPoint point) {
    auto& worst = row_.worst;
    const auto by_excess = [](const DifferingPoint& a, const DifferingPoint& b) {
        return a.excess > b.excess;
    };
    if (worst.size() == StageComparison::kWorstPoints && !by_excess(point, worst.back())) return;
    // A point keeps one entry, its worst quantity.
    for (auto it = worst.begin(); it != worst.end(); ++it) {
        if (it->index != point.index) continue;
        if (!by_excess(point, *it)) return;
        worst.erase(it);
        break;
    }
    worst.insert(std::upper_bound(worst.begin(), worst.end(), point, by_excess), std::move(point));
    if (worst.size() > StageComparison::kWorstPoints) worst.pop_back();
}

StageComparison StageTally::finish(double reference_seconds, double candidate_seconds) {
    for (Values* values : {&positions_, &normals_, &directions_}) {
        values->stats.p999 = percentile_999(values->all);
        if (values->stats.over_tolerance > 0) row_.passed = false;
    }
    if (row_.label_disagreements > 0) row_.passed = false;
    row_.positions = positions_.stats;
    row_.normals = normals_.stats;
    row_.directions = directions_.stats;
    row_.excluded = excluded_;
    row_.reference_seconds = reference_seconds;
    row_.candidate_seconds = candidate_seconds;
    return std::move(row_);
}

}  // namespace lidar_refine::cli
