// Sampling patterns, subsampling, noise and random holes of the synthetic scenes.
#include "synth/sampling.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "core/constants.hpp"
#include "lidar_refine/error.hpp"
#include "synth/roof_shapes.hpp"

namespace lidar_refine::synth {
namespace {

constexpr int kJitterTries = 8;
constexpr int kHoleAttempts = 2000;

std::uint64_t splitmix64(std::uint64_t x) {
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

bool in_rectangle(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, const Eigen::Vector2d& p) {
    return p.x() >= lo.x() && p.x() <= hi.x() && p.y() >= lo.y() && p.y() <= hi.y();
}

// Number of lattice intervals over `length` for a step near `spacing` (0 for a degenerate side).
std::size_t intervals(double length, double spacing) {
    if (!(length > 0.0)) return 0;
    return std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(length / spacing)));
}

// Moves p uniformly within the cell [p - half, p + half], redrawing moves that leave the
// rectangle; after kJitterTries the sample stays where it was.
Eigen::Vector2d jitter(const Eigen::Vector2d& p, const Eigen::Vector2d& half,
                       const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, Rng& rng) {
    for (int t = 0; t < kJitterTries; ++t) {
        const Eigen::Vector2d q(p.x() + rng.uniform(-half.x(), half.x()),
                                p.y() + rng.uniform(-half.y(), half.y()));
        if (in_rectangle(lo, hi, q)) return q;
    }
    return p;
}

std::vector<Eigen::Vector2d> sample_scanlines(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi,
                                              double spacing, double degrees, Rng& rng) {
    const Eigen::Vector2d u = scanline_direction(degrees);
    const Eigen::Vector2d v(-u.y(), u.x());
    const double along = spacing / std::sqrt(3.0);
    const double across = spacing * std::sqrt(3.0);
    double u_min = std::numeric_limits<double>::infinity();
    double v_min = u_min;
    double v_max = -u_min;
    for (const auto& c : rectangle(lo, hi)) {
        u_min = std::min(u_min, c.dot(u));
        v_min = std::min(v_min, c.dot(v));
        v_max = std::max(v_max, c.dot(v));
    }
    std::vector<Eigen::Vector2d> out;
    for (double line_v = v_min + 0.5 * across; line_v <= v_max; line_v += across) {
        // Clip the line p(t) = t u + line_v v to the rectangle (u.x, u.y > 0).
        const double t_lo =
            std::max((lo.x() - line_v * v.x()) / u.x(), (lo.y() - line_v * v.y()) / u.y());
        const double t_hi =
            std::min((hi.x() - line_v * v.x()) / u.x(), (hi.y() - line_v * v.y()) / u.y());
        const double phase = u_min + rng.uniform(0.0, along);
        if (t_hi < t_lo) continue;
        const double j0 = std::ceil((t_lo - phase) / along);
        for (double j = j0; phase + j * along <= t_hi; j += 1.0) {
            const Eigen::Vector2d p = (phase + j * along) * u + line_v * v;
            if (in_rectangle(lo, hi, p)) out.push_back(p);
        }
    }
    return out;
}

}  // namespace

Rng::Rng(std::uint64_t seed, std::uint64_t stream)
    : engine_(splitmix64(seed ^ splitmix64(stream))) {}

double Rng::uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

double Rng::uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

std::uint64_t Rng::below(std::uint64_t n) {
    // Rejecting the incomplete top block of 2^64 makes r % n exactly uniform.
    const std::uint64_t threshold = (0 - n) % n;
    for (;;) {
        const std::uint64_t r = engine_();
        if (r >= threshold) return r % n;
    }
}

double Rng::normal() {
    if (has_spare_) {
        has_spare_ = false;
        return spare_;
    }
    const double u1 = 1.0 - uniform();  // (0, 1], so the log is finite
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * kPi * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * kPi * u2);
}

Eigen::Vector2d scanline_direction(double degrees) {
    const double angle = degrees * kPi / 180.0;
    return {std::cos(angle), std::sin(angle)};
}

std::vector<Eigen::Vector2d> sample_rectangle(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi,
                                              double spacing, const SamplePattern& pattern,
                                              Rng& rng) {
    const Sampling mode = pattern.mode;
    if (mode == Sampling::kScanlines) {
        return sample_scanlines(lo, hi, spacing, pattern.scanline_degrees, rng);
    }
    const Eigen::Vector2d size = hi - lo;
    const std::size_t nx = intervals(size.x(), spacing);
    const std::size_t ny = intervals(size.y(), spacing);
    const Eigen::Vector2d step(nx ? size.x() / static_cast<double>(nx) : 0.0,
                               ny ? size.y() / static_cast<double>(ny) : 0.0);
    std::vector<Eigen::Vector2d> out;
    out.reserve((nx + 1) * (ny + 1));
    if (mode == Sampling::kRandom) {
        for (std::size_t k = 0; k < (nx + 1) * (ny + 1); ++k) {
            out.emplace_back(lo.x() + size.x() * rng.uniform(), lo.y() + size.y() * rng.uniform());
        }
        return out;
    }
    for (std::size_t j = 0; j <= ny; ++j) {
        for (std::size_t i = 0; i <= nx; ++i) {
            const Eigen::Vector2d p(i == nx ? hi.x() : lo.x() + static_cast<double>(i) * step.x(),
                                    j == ny ? hi.y() : lo.y() + static_cast<double>(j) * step.y());
            out.push_back(mode == Sampling::kJitter ? jitter(p, 0.5 * step, lo, hi, rng) : p);
        }
    }
    return out;
}

std::vector<Eigen::Vector2d> sample_rectangle_graded(const Eigen::Vector2d& lo,
                                                     const Eigen::Vector2d& hi, double spacing,
                                                     const SamplePattern& pattern, Rng& rng) {
    const Sampling mode = pattern.mode;
    const Eigen::Vector2d size = hi - lo;
    const auto local_spacing = [&](double x) {
        return spacing * std::pow(2.0, 0.5 - (x - lo.x()) / size.x());
    };
    if (mode == Sampling::kRandom || mode == Sampling::kScanlines) {
        // Thin a pattern of the finest spacing: keeping (finest / local)^2 gives density 1/h^2.
        const double finest = spacing / std::sqrt(2.0);
        std::vector<Eigen::Vector2d> out;
        for (const auto& p : sample_rectangle(lo, hi, finest, pattern, rng)) {
            const double ratio = finest / local_spacing(p.x());
            if (rng.uniform() < ratio * ratio) out.push_back(p);
        }
        return out;
    }
    // Columns spaced by the local spacing, each a lattice of that spacing along y; the column
    // positions are then stretched so that the last lands on hi.x.
    std::vector<double> columns{lo.x()};
    while (columns.back() < hi.x() - 0.5 * local_spacing(columns.back())) {
        columns.push_back(columns.back() + local_spacing(columns.back()));
    }
    const double stretch = columns.size() > 1 ? size.x() / (columns.back() - lo.x()) : 1.0;
    std::vector<Eigen::Vector2d> out;
    for (std::size_t c = 0; c < columns.size(); ++c) {
        const double x =
            c + 1 == columns.size() && c > 0 ? hi.x() : lo.x() + (columns[c] - lo.x()) * stretch;
        const double h = local_spacing(x);
        const std::size_t ny = intervals(size.y(), h);
        const double step_y = ny ? size.y() / static_cast<double>(ny) : 0.0;
        for (std::size_t j = 0; j <= ny; ++j) {
            const Eigen::Vector2d p(x, j == ny ? hi.y() : lo.y() + static_cast<double>(j) * step_y);
            out.push_back(mode == Sampling::kJitter
                              ? jitter(p, Eigen::Vector2d(0.5 * h, 0.5 * step_y), lo, hi, rng)
                              : p);
        }
    }
    return out;
}

std::vector<std::size_t> keep_subset(std::size_t n, double keep, Rng& rng) {
    std::vector<std::size_t> index(n);
    std::iota(index.begin(), index.end(), std::size_t{0});
    if (n == 0 || keep >= 1.0) return index;
    const auto wanted = static_cast<std::size_t>(std::llround(keep * static_cast<double>(n)));
    const std::size_t m = std::clamp<std::size_t>(wanted, 1, n);
    for (std::size_t i = 0; i < m; ++i) {  // partial Fisher-Yates
        std::swap(index[i], index[i + rng.below(n - i)]);
    }
    index.resize(m);
    std::sort(index.begin(), index.end());
    return index;
}

void add_noise(std::vector<Eigen::Vector3d>& points, double sigma, Rng& rng) {
    if (sigma <= 0.0) return;
    for (auto& p : points) {
        const double dx = rng.normal();
        const double dy = rng.normal();
        const double dz = rng.normal();
        p += sigma * Eigen::Vector3d(dx, dy, dz);
    }
}

void cut_random_holes(std::vector<Roof>& roofs, int count, double spacing, Rng& rng,
                      const std::string& scene) {
    if (count <= 0 || roofs.empty()) return;
    std::vector<double> cumulative_area;
    double total = 0.0;
    for (const auto& roof : roofs) cumulative_area.push_back(total += roof.area());
    for (int placed = 0; placed < count; ++placed) {
        bool done = false;
        for (int attempt = 0; attempt < kHoleAttempts && !done; ++attempt) {
            // Roofs are drawn by area, so holes spread evenly over the footprint.
            const double pick = rng.uniform(0.0, total);
            const auto it = std::upper_bound(cumulative_area.begin(), cumulative_area.end(), pick);
            Roof& roof =
                roofs[std::min<std::size_t>(it - cumulative_area.begin(), roofs.size() - 1)];
            const double radius = rng.uniform(spacing, 3.0 * spacing);
            const Eigen::Vector2d lo = roof.lo();
            const Eigen::Vector2d hi = roof.hi();
            const Eigen::Vector2d centre(rng.uniform(lo.x(), hi.x()), rng.uniform(lo.y(), hi.y()));
            if (!polygon_contains(roof.outline, centre) ||
                polygon_edge_distance(roof.outline, centre) < radius + spacing) {
                continue;
            }
            const bool clear =
                std::all_of(roof.holes.begin(), roof.holes.end(), [&](const auto& h) {
                    return (h.centre - centre).norm() >= h.radius + radius + spacing;
                });
            if (!clear) continue;
            roof.holes.push_back(Circle{centre, radius});
            done = true;
        }
        if (!done) {
            throw InvalidParameter("synth: scene '" + scene + "' has room for only " +
                                   std::to_string(placed) + " of " + std::to_string(count) +
                                   " random holes (holes)");
        }
    }
}

}  // namespace lidar_refine::synth
