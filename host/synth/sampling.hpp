#pragma once
// Samplers of the synthetic scenes: the random source, x-y sampling patterns, subsampling,
// noise and random holes. Private to host/synth.

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <vector>

#include "synth/roof_geometry.hpp"
#include "synth/synth.hpp"

namespace lidar_refine::synth {

/// Deterministic random source. std::mt19937_64's output is fixed by the C++ standard, but the
/// standard distributions are not, so every distribution here is written out.
class Rng {
  public:
    /// Independent streams for one seed (layout, sampling, keep, noise, holes), so that
    /// changing one option does not reshuffle what another draws.
    Rng(std::uint64_t seed, std::uint64_t stream);
    double uniform();                      ///< [0, 1), 53 random bits
    double uniform(double lo, double hi);  ///< [lo, hi)
    std::uint64_t below(std::uint64_t n);  ///< uniform integer in [0, n), n > 0
    double normal();                       ///< standard normal, Box-Muller

  private:
    std::mt19937_64 engine_;
    bool has_spare_ = false;
    double spare_ = 0.0;
};

/// Stream ids for Rng.
enum Stream : std::uint64_t {
    kStreamLayout = 1,
    kStreamSampling = 2,
    kStreamKeep = 3,
    kStreamNoise = 4,
    kStreamHoles = 5,
};

/// How samples are laid out: the mode and, for scan lines, the along-track angle off the x axis
/// (degrees in (0, 90); the default keeps the lines off the grid axes).
struct SamplePattern {
    Sampling mode = Sampling::kGrid;
    double scanline_degrees = 7.0;
};

/// x-y samples of the closed rectangle [lo, hi] at about `spacing` metres (density
/// 1/spacing^2). Grid: a lattice through the corners (the step adjusted so that the edges are
/// sampled); jitter: that lattice with each sample moved uniformly within its cell; random:
/// as many uniform samples as the grid has; scanlines: lines pattern.scanline_degrees off x,
/// sqrt(3) * spacing apart, samples spacing / sqrt(3) apart along each line.
std::vector<Eigen::Vector2d> sample_rectangle(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi,
                                              double spacing, const SamplePattern& pattern,
                                              Rng& rng);

/// Like sample_rectangle, but the local spacing varies smoothly along x from spacing * sqrt(2)
/// at lo.x to spacing / sqrt(2) at hi.x (density grows by a factor of 4).
std::vector<Eigen::Vector2d> sample_rectangle_graded(const Eigen::Vector2d& lo,
                                                     const Eigen::Vector2d& hi, double spacing,
                                                     const SamplePattern& pattern, Rng& rng);

/// Along-track direction of the scanline pattern (unit x-y vector, `degrees` off x).
Eigen::Vector2d scanline_direction(double degrees);

/// Indices of a uniform random subset of [0, n) of size round(keep * n) (at least 1 when
/// n > 0), in increasing order.
std::vector<std::size_t> keep_subset(std::size_t n, double keep, Rng& rng);

/// Adds isotropic Gaussian noise of std-dev `sigma` metres to every coordinate.
void add_noise(std::vector<Eigen::Vector3d>& points, double sigma, Rng& rng);

/// Cuts `count` random circular holes of radius in [spacing, 3 spacing] into the roofs, each
/// at least one spacing clear of the outline and of the other holes. Throws InvalidParameter
/// when they do not fit.
void cut_random_holes(std::vector<Roof>& roofs, int count, double spacing, Rng& rng,
                      const std::string& scene);

}  // namespace lidar_refine::synth
