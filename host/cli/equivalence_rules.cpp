#include "cli/equivalence_rules.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "core/parallel.hpp"
#include "pipeline/equivalence_tolerances.hpp"

namespace lidar_refine::cli {
namespace {

constexpr double kDegreesPerRadian = 180.0 / 3.14159265358979323846;

struct Plane {
    Eigen::Vector3d centroid;
    Eigen::Vector3d normal;
    double residual = 0.0;
};

// The PCA plane of point i and its row, in double, written apart from the reference's code so a
// shared mistake cannot hide (covariance divided by the count, as algorithm.md D3 says).
Plane fit_plane(const std::vector<Eigen::Vector3d>& positions, const NeighbourLists& lists,
                std::size_t i) {
    Eigen::Vector3d centroid = positions[i];
    for (const std::int32_t* j = lists.begin(i); j != lists.end(i); ++j) {
        centroid += positions[static_cast<std::size_t>(*j)];
    }
    const double count = 1.0 + static_cast<double>(lists.end(i) - lists.begin(i));
    centroid /= count;
    Eigen::Matrix3d covariance = (positions[i] - centroid) * (positions[i] - centroid).transpose();
    for (const std::int32_t* j = lists.begin(i); j != lists.end(i); ++j) {
        const Eigen::Vector3d d = positions[static_cast<std::size_t>(*j)] - centroid;
        covariance += d * d.transpose();
    }
    covariance /= count;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
    return {centroid, solver.eigenvectors().col(0), std::max(0.0, solver.eigenvalues()(0))};
}

}  // namespace

double angle_between_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    const double na = a.norm(), nb = b.norm();
    if (na == 0.0 && nb == 0.0) return 0.0;
    if (na == 0.0 || nb == 0.0) return 180.0;
    // atan2 of |a x b| and a . b stays accurate for tiny angles, unlike acos.
    return std::atan2(a.cross(b).norm(), a.dot(b)) * kDegreesPerRadian;
}

double line_angle_between_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    const double angle = angle_between_deg(a, b);
    return std::min(angle, 180.0 - angle);
}

std::vector<bool> plane_choice_ties(const std::vector<Eigen::Vector3d>& positions,
                                    const NeighbourLists& lists, double band, double angle_deg) {
    std::vector<Plane> planes(positions.size());
    parallel_for_each_point(positions.size(),
                            [&](std::size_t i) { planes[i] = fit_plane(positions, lists, i); });
    std::vector<char> tie(positions.size(), 0);  // char: threads write neighbouring entries
    parallel_for_each_point(positions.size(), [&](std::size_t i) {
        auto score = [&](std::size_t q) {
            const double distance = (positions[i] - planes[q].centroid).dot(planes[q].normal);
            return planes[q].residual + distance * distance;
        };
        std::size_t best = i;
        double best_score = score(i);
        for (const std::int32_t* j = lists.begin(i); j != lists.end(i); ++j) {
            const auto q = static_cast<std::size_t>(*j);
            const double s = score(q);
            if (s < best_score) {
                best = q;
                best_score = s;
            }
        }
        auto is_rival = [&](std::size_t q) {
            return score(q) - best_score <= band &&
                   line_angle_between_deg(planes[q].normal, planes[best].normal) > angle_deg;
        };
        bool rival = is_rival(i);
        for (const std::int32_t* j = lists.begin(i); j != lists.end(i) && !rival; ++j) {
            rival = is_rival(static_cast<std::size_t>(*j));
        }
        tie[i] = rival ? 1 : 0;
    });
    return std::vector<bool>(tie.begin(), tie.end());
}

bool boundary_decision_is_borderline(const BoundaryDetection& reference,
                                     const BoundaryParams& params, std::size_t i) {
    const double band = equivalence::kDecisionBand;
    const bool near_gap = std::abs(reference.largest_gap[i] - params.theta_c()) < band;
    const bool near_centroid =
        params.centroid_offset > 0.0 &&
        std::abs(reference.centroid_offset[i] - params.centroid_offset) < band;
    return near_gap || near_centroid;
}

bool follow_decision_is_borderline(const std::vector<Eigen::Vector3d>& before,
                                   const std::vector<Eigen::Vector3d>& after,
                                   const NeighbourLists& lists, std::size_t q, double band) {
    for (const std::int32_t* j = lists.begin(q); j != lists.end(q); ++j) {
        const auto b = static_cast<std::size_t>(*j);
        const Eigen::Vector3d v = after[b] - before[b];
        const double length = v.norm();
        if (length == 0.0) continue;  // a boundary point that did not move decides nothing
        const Eigen::Vector3d offset = before[q] - before[b];
        const double margin = band * length;
        if (std::abs(offset.squaredNorm() - v.squaredNorm()) < 2.0 * margin ||
            std::abs(v.dot(offset)) < margin) {
            return true;
        }
    }
    return false;
}

}  // namespace lidar_refine::cli
