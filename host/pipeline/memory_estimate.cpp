#include "pipeline/memory_estimate.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/constants.hpp"
#include "core/validation.hpp"
#include "lidar_refine/error.hpp"
#include "pipeline/stage_functions.hpp"

namespace lidar_refine {
namespace {

// Per point, besides the lists: positions, normals, directions and their double buffers on the
// host, labels, blocks, the Morton order and the device copies (docs/performance.md: 593 MB
// serial and 868 MB OpenCL for the 1M-point tile with about 138 list entries per point).
constexpr double kBytesPerPoint = 320.0;
constexpr double kBytesPerListEntry = 4.0;

// Points of a disc of radius `radius` on a surface sampled at `spacing`, the point included.
double disc_points(double radius, double spacing) {
    const double ratio = radius / spacing;
    return kPi * ratio * ratio + 1.0;
}

}  // namespace

double estimated_smoothing_bytes(std::size_t points, const RefineParams& p) {
    const double s = p.spacing.spacing;
    const double r = std::max({p.boundary.radius, p.normal_smoothing.radius,
                               p.position_smoothing.radius, p.normals.radius});
    // The shared rows reach the boundary candidates' radius (or the candidate minimum); each
    // smoothing list and the normals' are prefixes within r, the candidates a prefix too.
    const double outer = std::max(disc_points(std::max(r, p.boundary.max_radius), s),
                                  static_cast<double>(boundary_candidate_minimum(p.boundary)));
    const double entries =
        2.0 * outer + 3.0 * std::max(disc_points(r, s), static_cast<double>(p.normals.k));
    return static_cast<double>(points) * (kBytesPerPoint + kBytesPerListEntry * entries);
}

double memory_limit_bytes(const RefineParams& p) {
    if (p.max_memory_gb > 0.0) return p.max_memory_gb * 1e9;
    const long pages = ::sysconf(_SC_PHYS_PAGES);
    const long page_size = ::sysconf(_SC_PAGE_SIZE);
    if (pages <= 0 || page_size <= 0) return 1e300;  // unknown: no limit
    return 0.8 * static_cast<double>(pages) * static_cast<double>(page_size);
}

void require_memory_within_limit(std::size_t points, const RefineParams& p) {
    const double need = estimated_smoothing_bytes(points, p);
    const double limit = memory_limit_bytes(p);
    if (need <= limit) return;
    const double s = p.spacing.spacing;
    const double outer = std::max(p.boundary.radius, p.boundary.max_radius);
    throw InputError("refine: the smoothing step would need about " + format_value(need / 1e9) +
                     " GB for " + std::to_string(points) + " points (about " +
                     format_value(std::round(disc_points(outer, s))) +
                     " neighbours per point within " + format_value(outer) + " m = " +
                     format_value(outer / s) + " s); the limit is " + format_value(limit / 1e9) +
                     " GB: lower --beta, refine the cloud in parts, or raise --max-memory");
}

}  // namespace lidar_refine
