// Exact distances to planar roof faces with polygon outlines and circular holes. A face's
// region is its polygon minus the hole disks; the nearest point of that closed region is either
// the foot of the perpendicular or a point of its border (polygon edge pieces outside the holes,
// hole arcs inside the polygon), which is what face_distance searches.
#include "synth/roof_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/constants.hpp"

namespace lidar_refine::synth {
namespace {

constexpr double kEdgeTolerance = 1e-9;  // metres: points this close to an edge are on it
constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Whether p lies strictly inside a hole other than holes[skip]: a point computed on a circle
// may round to just inside it.
bool in_other_hole(const std::vector<Circle>& holes, std::size_t skip, const Eigen::Vector2d& p) {
    for (std::size_t h = 0; h < holes.size(); ++h) {
        if (h != skip && (p - holes[h].centre).squaredNorm() < holes[h].radius * holes[h].radius) {
            return true;
        }
    }
    return false;
}

// Parameters t in (0, 1) where the segment a + t (b - a) crosses the circle.
void segment_circle_crossings(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                              const Circle& circle, std::vector<double>& out) {
    const Eigen::Vector2d d = b - a;
    const Eigen::Vector2d f = a - circle.centre;
    const double qa = d.squaredNorm();
    if (qa == 0.0) return;
    const double qb = 2.0 * f.dot(d);
    const double qc = f.squaredNorm() - circle.radius * circle.radius;
    const double disc = qb * qb - 4.0 * qa * qc;
    if (disc <= 0.0) return;
    const double root = std::sqrt(disc);
    for (const double t : {(-qb - root) / (2.0 * qa), (-qb + root) / (2.0 * qa)}) {
        if (t > 0.0 && t < 1.0) out.push_back(t);
    }
}

// Distance from q to the lifted segment a + t (b - a), t in [t0, t1].
double lifted_segment_distance(const Plane& plane, const Eigen::Vector2d& a,
                               const Eigen::Vector2d& b, double t0, double t1,
                               const Eigen::Vector3d& q) {
    const Eigen::Vector3d pa = plane.lift(a);
    const Eigen::Vector3d d = plane.lift(b) - pa;
    const double len_sq = d.squaredNorm();
    double t = len_sq > 0.0 ? (q - pa).dot(d) / len_sq : t0;
    t = std::clamp(t, t0, t1);
    return (pa + t * d - q).norm();
}

// Distance from q to the lifted arc of `circle` between angles t0 < t1 (radians): dense
// sampling brackets the minimum, golden-section search refines it to rounding.
double lifted_arc_distance(const Plane& plane, const Circle& circle, double t0, double t1,
                           const Eigen::Vector3d& q) {
    const auto dist_sq = [&](double t) {
        const Eigen::Vector2d p =
            circle.centre + circle.radius * Eigen::Vector2d(std::cos(t), std::sin(t));
        return (plane.lift(p) - q).squaredNorm();
    };
    constexpr int kSamples = 64;
    const double step = (t1 - t0) / kSamples;
    int best_k = 0;
    double best = dist_sq(t0);
    for (int k = 1; k <= kSamples; ++k) {
        const double v = dist_sq(t0 + k * step);
        if (v < best) {
            best = v;
            best_k = k;
        }
    }
    double lo = t0 + std::max(0, best_k - 1) * step;
    double hi = t0 + std::min(kSamples, best_k + 1) * step;
    const double ratio = 0.5 * (std::sqrt(5.0) - 1.0);
    for (int iter = 0; iter < 100 && hi - lo > 1e-15; ++iter) {
        const double m1 = hi - ratio * (hi - lo);
        const double m2 = lo + ratio * (hi - lo);
        if (dist_sq(m1) < dist_sq(m2)) {
            hi = m2;
        } else {
            lo = m1;
        }
    }
    return std::sqrt(std::min(best, dist_sq(0.5 * (lo + hi))));
}

// Border of the face region: polygon edges, split where they cross holes, minus the pieces
// inside a hole.
double face_edge_distance(const Face& face, const std::vector<Circle>& holes,
                          const Eigen::Vector3d& q) {
    double best = kInfinity;
    std::vector<double> ts;
    const std::size_t n = face.polygon.size();
    for (std::size_t i = 0; i < n; ++i) {
        const Eigen::Vector2d& a = face.polygon[i];
        const Eigen::Vector2d& b = face.polygon[(i + 1) % n];
        ts.assign({0.0, 1.0});
        for (const auto& hole : holes) segment_circle_crossings(a, b, hole, ts);
        std::sort(ts.begin(), ts.end());
        for (std::size_t k = 0; k + 1 < ts.size(); ++k) {
            const Eigen::Vector2d mid = a + 0.5 * (ts[k] + ts[k + 1]) * (b - a);
            if (in_any_hole(holes, mid)) continue;
            best = std::min(best, lifted_segment_distance(face.plane, a, b, ts[k], ts[k + 1], q));
        }
    }
    return best;
}

// Border of the face region along the hole circles: the arcs that lie in the face polygon.
double face_hole_distance(const Face& face, const std::vector<Circle>& holes,
                          const Eigen::Vector3d& q) {
    double best = kInfinity;
    std::vector<double> ts;
    std::vector<double> angles;
    const std::size_t n = face.polygon.size();
    for (std::size_t h = 0; h < holes.size(); ++h) {
        const Circle& hole = holes[h];
        if (!polygon_contains(face.polygon, hole.centre) &&
            polygon_edge_distance(face.polygon, hole.centre) >= hole.radius) {
            continue;  // the circle misses the face
        }
        angles.clear();
        for (std::size_t i = 0; i < n; ++i) {
            const Eigen::Vector2d& a = face.polygon[i];
            const Eigen::Vector2d& b = face.polygon[(i + 1) % n];
            ts.clear();
            segment_circle_crossings(a, b, hole, ts);
            for (const double t : ts) {
                const Eigen::Vector2d p = a + t * (b - a) - hole.centre;
                angles.push_back(std::atan2(p.y(), p.x()));
            }
        }
        std::sort(angles.begin(), angles.end());
        if (angles.empty()) angles.push_back(-kPi);
        angles.push_back(angles.front() + 2.0 * kPi);
        for (std::size_t k = 0; k + 1 < angles.size(); ++k) {
            const double mid_angle = 0.5 * (angles[k] + angles[k + 1]);
            const Eigen::Vector2d mid =
                hole.centre +
                hole.radius * Eigen::Vector2d(std::cos(mid_angle), std::sin(mid_angle));
            if (!polygon_contains(face.polygon, mid) || in_other_hole(holes, h, mid)) continue;
            best =
                std::min(best, lifted_arc_distance(face.plane, hole, angles[k], angles[k + 1], q));
        }
    }
    return best;
}

double face_distance(const Face& face, const std::vector<Circle>& holes, const Eigen::Vector3d& q) {
    const Eigen::Vector3d n = face.plane.normal();
    const double signed_distance = n.dot(q - face.plane.anchor);
    const Eigen::Vector3d foot = q - signed_distance * n;
    const Eigen::Vector2d foot_xy(foot.x(), foot.y());
    if (polygon_contains(face.polygon, foot_xy) && !in_any_hole(holes, foot_xy)) {
        return std::abs(signed_distance);
    }
    return std::min(face_edge_distance(face, holes, q), face_hole_distance(face, holes, q));
}

}  // namespace

Plane Plane::through(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                     const Eigen::Vector3d& p2) {
    // Solve z - z0 = a (x - x0) + b (y - y0) for the two edge vectors (Cramer's rule).
    const Eigen::Vector3d e1 = p1 - p0;
    const Eigen::Vector3d e2 = p2 - p0;
    const double det = e1.x() * e2.y() - e1.y() * e2.x();
    Plane plane;
    plane.anchor = p0;
    plane.a = (e1.z() * e2.y() - e2.z() * e1.y()) / det;
    plane.b = (e1.x() * e2.z() - e2.x() * e1.z()) / det;
    return plane;
}

Eigen::Vector2d Roof::lo() const {
    Eigen::Vector2d lo = outline.front();
    for (const auto& p : outline) lo = lo.cwiseMin(p);
    return lo;
}

Eigen::Vector2d Roof::hi() const {
    Eigen::Vector2d hi = outline.front();
    for (const auto& p : outline) hi = hi.cwiseMax(p);
    return hi;
}

double Roof::area() const {
    double total = std::abs(polygon_signed_area(outline));
    for (const auto& hole : holes) total -= kPi * hole.radius * hole.radius;
    return total;
}

double segment_distance(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                        const Eigen::Vector2d& p) {
    const Eigen::Vector2d d = b - a;
    const double len_sq = d.squaredNorm();
    const double t = len_sq > 0.0 ? std::clamp((p - a).dot(d) / len_sq, 0.0, 1.0) : 0.0;
    return (a + t * d - p).norm();
}

bool polygon_contains(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p) {
    bool inside = false;
    const std::size_t n = polygon.size();
    for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
        const Eigen::Vector2d& a = polygon[i];
        const Eigen::Vector2d& b = polygon[j];
        if ((a.y() > p.y()) != (b.y() > p.y())) {
            const double x = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
            if (p.x() < x) inside = !inside;
        }
    }
    return inside || polygon_edge_distance(polygon, p) <= kEdgeTolerance;
}

double polygon_edge_distance(const std::vector<Eigen::Vector2d>& polygon,
                             const Eigen::Vector2d& p) {
    double best = kInfinity;
    const std::size_t n = polygon.size();
    for (std::size_t i = 0; i < n; ++i) {
        best = std::min(best, segment_distance(polygon[i], polygon[(i + 1) % n], p));
    }
    return best;
}

double polygon_signed_area(const std::vector<Eigen::Vector2d>& polygon) {
    double twice = 0.0;
    const std::size_t n = polygon.size();
    for (std::size_t i = 0; i < n; ++i) {
        const Eigen::Vector2d& a = polygon[i];
        const Eigen::Vector2d& b = polygon[(i + 1) % n];
        twice += a.x() * b.y() - b.x() * a.y();
    }
    return 0.5 * twice;
}

bool in_any_hole(const std::vector<Circle>& holes, const Eigen::Vector2d& p) {
    for (const auto& hole : holes) {
        if ((p - hole.centre).squaredNorm() < hole.radius * hole.radius) return true;
    }
    return false;
}

bool roof_contains(const Roof& roof, const Eigen::Vector2d& p) {
    return polygon_contains(roof.outline, p) && !in_any_hole(roof.holes, p);
}

double roof_height(const Roof& roof, const Eigen::Vector2d& p) {
    const Face* nearest = &roof.faces.front();
    double nearest_distance = kInfinity;
    for (const auto& face : roof.faces) {
        if (polygon_contains(face.polygon, p)) return face.plane.z_at(p);
        const double d = polygon_edge_distance(face.polygon, p);
        if (d < nearest_distance) {
            nearest_distance = d;
            nearest = &face;
        }
    }
    return nearest->plane.z_at(p);
}

double roof_outline_distance(const Roof& roof, const Eigen::Vector2d& p) {
    double best = polygon_edge_distance(roof.outline, p);
    for (const auto& hole : roof.holes) {
        best = std::min(best, std::abs((p - hole.centre).norm() - hole.radius));
    }
    return best;
}

double roof_surface_distance(const Roof& roof, const Eigen::Vector3d& q, Eigen::Vector3d* normal) {
    double best = kInfinity;
    for (const auto& face : roof.faces) {
        const double d = face_distance(face, roof.holes, q);
        if (d < best) {
            best = d;
            if (normal) *normal = face.plane.normal();
        }
    }
    return best;
}

void translate_roof(Roof& roof, const Eigen::Vector3d& offset) {
    const Eigen::Vector2d shift(offset.x(), offset.y());
    for (auto& p : roof.outline) p += shift;
    for (auto& hole : roof.holes) hole.centre += shift;
    for (auto& face : roof.faces) {
        for (auto& p : face.polygon) p += shift;
        face.plane.anchor += offset;
    }
}

}  // namespace lidar_refine::synth
