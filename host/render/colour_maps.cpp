#include "render/colour_maps.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

namespace lidar_refine::render {
namespace {

std::uint8_t to_byte(double value) {
    // A degenerate neighbourhood (collinear points) can leave an estimated normal undefined.
    if (!std::isfinite(value)) return 0;
    return static_cast<std::uint8_t>(std::lround(std::clamp(value, 0.0, 255.0)));
}

// Piecewise-linear interpolation between evenly spaced stops.
template <std::size_t N>
Rgb interpolate(const std::array<Rgb, N>& stops, double t) {
    const double clamped = std::isfinite(t) ? std::clamp(t, 0.0, 1.0) : 0.0;
    const double scaled = clamped * static_cast<double>(N - 1);
    const std::size_t low = std::min(static_cast<std::size_t>(scaled), N - 2);
    const double f = scaled - static_cast<double>(low);
    const Rgb a = stops[low];
    const Rgb b = stops[low + 1];
    return {to_byte(a.r + f * (b.r - a.r)), to_byte(a.g + f * (b.g - a.g)),
            to_byte(a.b + f * (b.b - a.b))};
}

}  // namespace

Rgb height_ramp(double t) {
    // matplotlib's viridis sampled at 0, 1/6, ..., 1.
    static const std::array<Rgb, 7> kViridis{{{68, 1, 84},
                                              {68, 57, 131},
                                              {49, 104, 142},
                                              {33, 145, 140},
                                              {53, 183, 121},
                                              {144, 215, 67},
                                              {253, 231, 37}}};
    return interpolate(kViridis, t);
}

Rgb distance_ramp(double t) {
    // ColorBrewer's RdYlBu, reversed.
    static const std::array<Rgb, 5> kBlueToRed{
        {{49, 54, 149}, {116, 173, 209}, {255, 255, 191}, {244, 109, 67}, {165, 0, 38}}};
    return interpolate(kBlueToRed, t);
}

Rgb grey_ramp(double t) {
    const std::uint8_t v = to_byte(255.0 * (std::isfinite(t) ? std::clamp(t, 0.0, 1.0) : 0.0));
    return {v, v, v};
}

double snap_to_micro(double value) { return std::round(value * 1e6) * 1e-6; }

Rgb normal_colour(const Eigen::Vector3d& normal) {
    const Eigen::Vector3d up = normal.z() < 0.0 ? Eigen::Vector3d(-normal) : normal;
    // A component of 0 maps to 127.5, halfway between two bytes: rounding noise in an estimated
    // normal (+-1e-17) would split one plane into two colours, so components are snapped first.
    return {to_byte(127.5 * (snap_to_micro(up.x()) + 1.0)),
            to_byte(127.5 * (snap_to_micro(up.y()) + 1.0)),
            to_byte(127.5 * (snap_to_micro(up.z()) + 1.0))};
}

Rgb label_colour(PointLabel label) {
    switch (label) {
        case PointLabel::kInterior:
            return {170, 170, 170};
        case PointLabel::kBoundary:
            return {215, 25, 28};
        case PointLabel::kInsertedInterior:
            return {43, 131, 186};
        case PointLabel::kInsertedBoundary:
            return {253, 174, 97};
        case PointLabel::kInsertedFeature:
            return {26, 150, 65};
    }
    return {0, 0, 0};
}

Rgb classification_colour(std::uint8_t las_class) {
    switch (las_class) {
        case 2:  // ground
            return {166, 118, 62};
        case 3:  // low vegetation
            return {170, 220, 110};
        case 4:  // medium vegetation
            return {90, 180, 70};
        case 5:  // high vegetation
            return {30, 120, 40};
        case 6:  // building
            return {220, 60, 50};
        case 7:   // low point (noise)
        case 18:  // high noise
            return {230, 40, 220};
        case 9:  // water
            return {50, 110, 220};
        case 17:  // bridge deck
            return {240, 190, 40};
        default:  // never classified, unclassified and the rest
            return {150, 150, 150};
    }
}

Rgb scale_brightness(Rgb colour, double factor) {
    const double f = std::clamp(snap_to_micro(factor), 0.0, 1.0);
    return {to_byte(colour.r * f), to_byte(colour.g * f), to_byte(colour.b * f)};
}

}  // namespace lidar_refine::render
