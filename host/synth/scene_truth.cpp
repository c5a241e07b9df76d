// RoofSceneTruth: nearest-roof queries through a bucket grid of roof bounding boxes.
#include "synth/scene_truth.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/constants.hpp"

namespace lidar_refine::synth {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
Eigen::Vector2d xy_of(const Eigen::Vector3d& p) { return {p.x(), p.y()}; }

std::size_t steps_for(double length, double step) {
    return std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(length / step)));
}

}  // namespace

RoofSceneTruth::RoofSceneTruth(std::vector<Roof> roofs, std::optional<Ground> ground)
    : roofs_(std::move(roofs)), features_(feature_segments(roofs_)), ground_(std::move(ground)) {
    if (roofs_.empty()) {
        cell_offsets_.assign(2, 0);
        return;
    }
    Eigen::Vector2d lo = roofs_.front().lo();
    Eigen::Vector2d hi = roofs_.front().hi();
    for (const auto& roof : roofs_) {
        lo = lo.cwiseMin(roof.lo());
        hi = hi.cwiseMax(roof.hi());
    }
    // About one roof per cell: a query then reads a handful of cells.
    const Eigen::Vector2d size = (hi - lo).cwiseMax(Eigen::Vector2d::Constant(1e-3));
    cell_ = std::max(1e-3, std::sqrt(size.x() * size.y() / static_cast<double>(roofs_.size())));
    grid_lo_ = lo;
    for (const auto& roof : roofs_) {
        roof_lo_.push_back(roof.lo());
        roof_hi_.push_back(roof.hi());
    }
    nx_ = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(size.x() / cell_)));
    ny_ = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(size.y() / cell_)));
    std::vector<std::vector<std::uint32_t>> cells(static_cast<std::size_t>(nx_ * ny_));
    for (std::size_t r = 0; r < roofs_.size(); ++r) {
        const auto x0 = std::clamp<std::int64_t>(cell_x(roofs_[r].lo().x()), 0, nx_ - 1);
        const auto x1 = std::clamp<std::int64_t>(cell_x(roofs_[r].hi().x()), 0, nx_ - 1);
        const auto y0 = std::clamp<std::int64_t>(cell_y(roofs_[r].lo().y()), 0, ny_ - 1);
        const auto y1 = std::clamp<std::int64_t>(cell_y(roofs_[r].hi().y()), 0, ny_ - 1);
        for (auto y = y0; y <= y1; ++y) {
            for (auto x = x0; x <= x1; ++x) {
                cells[static_cast<std::size_t>(y * nx_ + x)].push_back(
                    static_cast<std::uint32_t>(r));
            }
        }
    }
    cell_offsets_.assign(1, 0);
    for (const auto& cell : cells) {
        cell_roofs_.insert(cell_roofs_.end(), cell.begin(), cell.end());
        cell_offsets_.push_back(static_cast<std::uint32_t>(cell_roofs_.size()));
    }
}

std::vector<std::vector<RoofSceneTruth::Segment>> RoofSceneTruth::feature_segments(
    const std::vector<Roof>& roofs) {
    constexpr double kOnLine = 1e-6;  // metres: vertices this close count as on the edge
    std::vector<std::vector<Segment>> features(roofs.size());
    for (std::size_t r = 0; r < roofs.size(); ++r) {
        const Roof& roof = roofs[r];
        // Creases: face edges whose midpoint is not on the outline.
        for (const auto& face : roof.faces) {
            const std::size_t n = face.polygon.size();
            for (std::size_t e = 0; e < n; ++e) {
                const Eigen::Vector2d& a = face.polygon[e];
                const Eigen::Vector2d& b = face.polygon[(e + 1) % n];
                if (polygon_edge_distance(roof.outline, 0.5 * (a + b)) > kOnLine) {
                    features[r].push_back({a, b});
                }
            }
        }
        // Steps: the overlap of an outline edge with a collinear outline edge of another roof.
        const std::size_t n = roof.outline.size();
        for (std::size_t e = 0; e < n; ++e) {
            const Eigen::Vector2d& a = roof.outline[e];
            const Eigen::Vector2d& b = roof.outline[(e + 1) % n];
            const Eigen::Vector2d ab = b - a;
            const double length2 = ab.squaredNorm();
            if (!(length2 > 0.0)) continue;
            for (std::size_t o = 0; o < roofs.size(); ++o) {
                if (o == r) continue;
                const auto& other = roofs[o].outline;
                for (std::size_t f = 0; f < other.size(); ++f) {
                    const Eigen::Vector2d& c = other[f];
                    const Eigen::Vector2d& d = other[(f + 1) % other.size()];
                    if (segment_distance(a, b, c) > kOnLine && segment_distance(c, d, a) > kOnLine)
                        continue;
                    const double cross_c = std::abs(ab.x() * (c - a).y() - ab.y() * (c - a).x());
                    const double cross_d = std::abs(ab.x() * (d - a).y() - ab.y() * (d - a).x());
                    const double tolerance = kOnLine * std::sqrt(length2);
                    if (cross_c > tolerance || cross_d > tolerance) continue;
                    const double tc = (c - a).dot(ab) / length2;
                    const double td = (d - a).dot(ab) / length2;
                    const double t0 = std::max(0.0, std::min(tc, td));
                    const double t1 = std::min(1.0, std::max(tc, td));
                    if ((t1 - t0) * std::sqrt(length2) > kOnLine) {
                        features[r].push_back({a + t0 * ab, a + t1 * ab});
                    }
                }
            }
        }
    }
    return features;
}

std::int64_t RoofSceneTruth::cell_x(double x) const {
    return static_cast<std::int64_t>(std::floor((x - grid_lo_.x()) / cell_));
}

std::int64_t RoofSceneTruth::cell_y(double y) const {
    return static_cast<std::int64_t>(std::floor((y - grid_lo_.y()) / cell_));
}

template <class Visit>
double RoofSceneTruth::nearest(const Eigen::Vector2d& xy, Visit&& visit) const {
    double best = kInfinity;
    if (roofs_.empty()) return best;
    const std::int64_t cx = cell_x(xy.x());
    const std::int64_t cy = cell_y(xy.y());
    // Rings nearer than the grid hold no cells; the last ring needed covers the whole grid.
    const std::int64_t k0 = std::max<std::int64_t>({0, -cx, cx - (nx_ - 1), -cy, cy - (ny_ - 1)});
    const std::int64_t k_max = std::max<std::int64_t>({cx, nx_ - 1 - cx, cy, ny_ - 1 - cy});
    std::vector<std::uint32_t> seen;
    const auto visit_cell = [&](std::int64_t x, std::int64_t y) {
        if (x < 0 || x >= nx_) return;
        const auto cell = static_cast<std::size_t>(y * nx_ + x);
        for (auto i = cell_offsets_[cell]; i < cell_offsets_[cell + 1]; ++i) {
            const std::uint32_t r = cell_roofs_[i];
            if (std::find(seen.begin(), seen.end(), r) != seen.end()) continue;
            seen.push_back(r);
            // Every distance measured here is at least the x-y distance to the bounding box.
            const Eigen::Vector2d gap =
                (roof_lo_[r] - xy).cwiseMax(xy - roof_hi_[r]).cwiseMax(Eigen::Vector2d::Zero());
            if (gap.norm() < best) best = std::min(best, visit(r));
        }
    };
    for (std::int64_t k = k0; k <= k_max; ++k) {
        for (std::int64_t y = std::max<std::int64_t>(0, cy - k);
             y <= std::min<std::int64_t>(ny_ - 1, cy + k); ++y) {
            if (y == cy - k || y == cy + k) {
                for (std::int64_t x = std::max<std::int64_t>(0, cx - k);
                     x <= std::min<std::int64_t>(nx_ - 1, cx + k); ++x) {
                    visit_cell(x, y);
                }
            } else {
                visit_cell(cx - k, y);
                visit_cell(cx + k, y);
            }
        }
        // Unvisited roofs lie wholly outside the square of rings 0..k around the query's
        // cell, so they are at least the query's distance to that square's border away.
        const Eigen::Vector2d square_lo =
            grid_lo_ +
            cell_ * Eigen::Vector2d(static_cast<double>(cx - k), static_cast<double>(cy - k));
        const Eigen::Vector2d square_hi =
            square_lo + Eigen::Vector2d::Constant(cell_ * static_cast<double>(2 * k + 1));
        const double margin = std::min((xy - square_lo).minCoeff(), (square_hi - xy).minCoeff());
        if (best <= margin) break;
    }
    return best;
}

double RoofSceneTruth::distance_to_surface(const Eigen::Vector3d& world) const {
    return nearest(xy_of(world),
                   [&](std::uint32_t r) { return roof_surface_distance(roofs_[r], world); });
}

double RoofSceneTruth::distance_to_outline(const Eigen::Vector3d& world) const {
    const Eigen::Vector2d xy = xy_of(world);
    return nearest(xy, [&](std::uint32_t r) { return roof_outline_distance(roofs_[r], xy); });
}

double RoofSceneTruth::distance_to_feature(const Eigen::Vector3d& world) const {
    const Eigen::Vector2d xy = xy_of(world);
    return nearest(xy, [&](std::uint32_t r) {
        double best = kInfinity;
        for (const auto& segment : features_[r])
            best = std::min(best, segment_distance(segment.a, segment.b, xy));
        return best;
    });
}

bool RoofSceneTruth::inside_footprint(const Eigen::Vector3d& world) const {
    return roof_at(xy_of(world)) >= 0;
}

Eigen::Vector3d RoofSceneTruth::surface_normal(const Eigen::Vector3d& world) const {
    Eigen::Vector3d best_normal = Eigen::Vector3d::UnitZ();
    double best = kInfinity;
    nearest(xy_of(world), [&](std::uint32_t r) {
        Eigen::Vector3d normal;
        const double d = roof_surface_distance(roofs_[r], world, &normal);
        if (d < best) {
            best = d;
            best_normal = normal;
        }
        return d;
    });
    return best_normal;
}

int RoofSceneTruth::roof_at(const Eigen::Vector2d& xy) const {
    // Roofs never overlap and holes lie strictly inside their outline, so the outline holding
    // the point decides.
    const int r = outline_at(xy);
    if (r < 0 || in_any_hole(roofs_[static_cast<std::size_t>(r)].holes, xy)) return -1;
    return r;
}

int RoofSceneTruth::outline_at(const Eigen::Vector2d& xy) const {
    if (roofs_.empty()) return -1;
    // A point on a cell border may belong to a roof registered only in the neighbouring cell.
    const double eps = 1e-9;
    const std::int64_t x0 = std::max<std::int64_t>(0, cell_x(xy.x() - eps));
    const std::int64_t x1 = std::min<std::int64_t>(nx_ - 1, cell_x(xy.x() + eps));
    const std::int64_t y0 = std::max<std::int64_t>(0, cell_y(xy.y() - eps));
    const std::int64_t y1 = std::min<std::int64_t>(ny_ - 1, cell_y(xy.y() + eps));
    for (std::int64_t y = y0; y <= y1; ++y) {
        for (std::int64_t x = x0; x <= x1; ++x) {
            const auto cell = static_cast<std::size_t>(y * nx_ + x);
            for (auto i = cell_offsets_[cell]; i < cell_offsets_[cell + 1]; ++i) {
                const std::uint32_t r = cell_roofs_[i];
                const bool in_box = (xy.array() >= roof_lo_[r].array() - eps).all() &&
                                    (xy.array() <= roof_hi_[r].array() + eps).all();
                if (in_box && polygon_contains(roofs_[r].outline, xy)) return static_cast<int>(r);
            }
        }
    }
    return -1;
}

std::vector<Eigen::Vector3d> RoofSceneTruth::sample_surface(double step) const {
    std::vector<Eigen::Vector3d> out;
    for (const auto& roof : roofs_) {
        for (const auto& face : roof.faces) {
            // A finer x-y step on slopes keeps the 3D spacing within `step`.
            const double step_xy = step * face.plane.normal().z();
            Eigen::Vector2d lo = face.polygon.front();
            Eigen::Vector2d hi = lo;
            for (const auto& p : face.polygon) {
                lo = lo.cwiseMin(p);
                hi = hi.cwiseMax(p);
            }
            const std::size_t nx = steps_for(hi.x() - lo.x(), step_xy);
            const std::size_t ny = steps_for(hi.y() - lo.y(), step_xy);
            for (std::size_t j = 0; j <= ny; ++j) {
                for (std::size_t i = 0; i <= nx; ++i) {
                    const Eigen::Vector2d p(lo.x() + (hi.x() - lo.x()) * static_cast<double>(i) /
                                                         static_cast<double>(nx),
                                            lo.y() + (hi.y() - lo.y()) * static_cast<double>(j) /
                                                         static_cast<double>(ny));
                    if (polygon_contains(face.polygon, p) && !in_any_hole(roof.holes, p)) {
                        out.push_back(face.plane.lift(p));
                    }
                }
            }
        }
    }
    return out;
}

std::vector<Eigen::Vector3d> RoofSceneTruth::sample_outline(double step) const {
    std::vector<Eigen::Vector3d> out;
    for (const auto& roof : roofs_) {
        const std::size_t n = roof.outline.size();
        for (std::size_t e = 0; e < n; ++e) {
            const Eigen::Vector2d& a = roof.outline[e];
            const Eigen::Vector2d& b = roof.outline[(e + 1) % n];
            const std::size_t steps = steps_for((b - a).norm(), step);
            for (std::size_t i = 0; i < steps; ++i) {
                const Eigen::Vector2d p =
                    a + (b - a) * (static_cast<double>(i) / static_cast<double>(steps));
                out.emplace_back(p.x(), p.y(), roof_height(roof, p));
            }
        }
        for (const auto& hole : roof.holes) {
            const std::size_t steps = steps_for(2.0 * kPi * hole.radius, step);
            for (std::size_t i = 0; i < steps; ++i) {
                const double t = 2.0 * kPi * static_cast<double>(i) / static_cast<double>(steps);
                const Eigen::Vector2d p =
                    hole.centre + hole.radius * Eigen::Vector2d(std::cos(t), std::sin(t));
                out.emplace_back(p.x(), p.y(), roof_height(roof, p));
            }
        }
    }
    return out;
}

double RoofSceneTruth::distance_to_ground(const Eigen::Vector3d& world) const {
    if (!ground_) return kInfinity;
    const double dx = std::max({ground_->lo.x() - world.x(), 0.0, world.x() - ground_->hi.x()});
    const double dy = std::max({ground_->lo.y() - world.y(), 0.0, world.y() - ground_->hi.y()});
    const double dz = world.z() - ground_->z;
    return std::sqrt(dx * dx + dy * dy + dz * dz);
}

std::pair<Eigen::Vector3d, Eigen::Vector3d> RoofSceneTruth::bounding_box() const {
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(kInfinity);
    Eigen::Vector3d hi = -lo;
    for (const auto& roof : roofs_) {
        for (const auto& face : roof.faces) {
            for (const auto& p : face.polygon) {
                lo = lo.cwiseMin(face.plane.lift(p));
                hi = hi.cwiseMax(face.plane.lift(p));
            }
        }
    }
    return {lo, hi};
}

}  // namespace lidar_refine::synth
