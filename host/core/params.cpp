#include "lidar_refine/params.hpp"

#include <cmath>

#include "core/constants.hpp"
#include "core/validation.hpp"
#include "lidar_refine/error.hpp"

namespace lidar_refine {
namespace {

[[noreturn]] void reject(const std::string& field, double value, const std::string& range) {
    throw InvalidParameter("params: " + field + " = " + format_value(value) + " is outside " +
                           range);
}

// A length where 0 means "derive from the spacing".
void check_derived_length(const std::string& field, double value) {
    if (!std::isfinite(value) || value < 0.0) reject(field, value, "0 (derived) or > 0 metres");
}

void check_open(const std::string& field, double value, double low, double high) {
    if (!std::isfinite(value) || value <= low || value >= high) {
        reject(field, value, "(" + format_value(low) + ", " + format_value(high) + ")");
    }
}

void check_closed(const std::string& field, double value, double low, double high) {
    if (!std::isfinite(value) || value < low || value > high) {
        reject(field, value, "[" + format_value(low) + ", " + format_value(high) + "]");
    }
}

void check_count(const std::string& field, int value, int low, int high) {
    if (value < low || value > high) {
        reject(field, value, "[" + std::to_string(low) + ", " + std::to_string(high) + "]");
    }
}

void check_resolved_length(const std::string& field, double value) {
    if (!std::isfinite(value) || value <= 0.0) reject(field, value, "(0, inf) metres");
}

double or_default(double value, double fallback) { return value == 0.0 ? fallback : value; }

// Resolved lengths relative to the spacing s: below kShortest * s a neighbourhood or a gap holds
// no point (gamma 1e-7 inserted nothing), beyond kLongest * s it holds thousands (a row per
// point of the whole roof); lengths that default to twice another may reach twice as far.
constexpr double kShortest = 0.05;
constexpr double kLongest = 20.0;

void check_relative_length(const std::string& field, double value, double s,
                           double longest = kLongest) {
    if (!(value >= kShortest * s && value <= longest * s)) {
        reject(field, value,
               "[" + format_value(kShortest) + " s, " + format_value(longest) + " s] = [" +
                   format_value(kShortest * s) + ", " + format_value(longest * s) +
                   "] metres with s = " + format_value(s) + " m");
    }
}

}  // namespace

double degrees_to_radians(double degrees) { return degrees * kPi / 180.0; }

void SpacingParams::validate() const {
    check_derived_length("spacing.spacing", spacing);
    check_closed("spacing.cell_factor", cell_factor, 1.0, 20.0);
}

void NormalParams::validate() const {
    check_count("normals.k", k, 3, 256);
    check_derived_length("normals.radius", radius);
}

void BoundaryParams::validate() const {
    if (!std::isfinite(beta) || beta <= 0.0 || beta > 10.0) {
        reject("boundary.beta", beta, "(0, 10]");
    }
    check_derived_length("boundary.radius", radius);
    check_derived_length("boundary.height_tolerance", height_tolerance);
    check_open("boundary.theta_c_deg", theta_c_deg, 0.0, 360.0);
    check_count("boundary.min_neighbours", min_neighbours, 0, 256);
    check_derived_length("boundary.max_radius", max_radius);
    check_closed("boundary.centroid_offset", centroid_offset, 0.0, 1.0);
}

double BoundaryParams::theta_c() const { return degrees_to_radians(theta_c_deg); }

void NormalSmoothingParams::validate() const {
    check_derived_length("normal_smoothing.radius", radius);
    check_derived_length("normal_smoothing.sigma_f", sigma_f);
    check_open("normal_smoothing.sigma_g_deg", sigma_g_deg, 0.0, 90.0);
    check_count("normal_smoothing.iterations", iterations, 0, 100);
}

void PositionSmoothingParams::validate() const {
    check_derived_length("position_smoothing.radius", radius);
    check_derived_length("position_smoothing.sigma_f", sigma_f);
    check_open("position_smoothing.sigma_g_deg", sigma_g_deg, 0.0, 90.0);
    check_count("position_smoothing.iterations", iterations, 0, 100);
}

void BoundaryDirectionParams::validate() const { check_count("boundary_direction.k", k, 1, 256); }

void BoundaryDirectionSmoothingParams::validate() const {
    check_derived_length("boundary_direction_smoothing.radius", radius);
    check_derived_length("boundary_direction_smoothing.sigma_f", sigma_f);
    check_open("boundary_direction_smoothing.sigma_g_deg", sigma_g_deg, 0.0, 90.0);
    check_count("boundary_direction_smoothing.iterations", iterations, 0, 100);
}

void BoundaryPositionSmoothingParams::validate() const {
    check_derived_length("boundary_position_smoothing.radius", radius);
    check_derived_length("boundary_position_smoothing.sigma_f", sigma_f);
    check_open("boundary_position_smoothing.sigma_g_deg", sigma_g_deg, 0.0, 90.0);
    check_count("boundary_position_smoothing.iterations", iterations, 0, 100);
}

void InteriorFollowParams::validate() const {
    check_derived_length("interior_follow.radius", radius);
}

void BoundaryPushParams::validate() const {
    if (!std::isfinite(fraction) || fraction < 0.0 || fraction > 1.0) {
        reject("boundary_push.fraction", fraction, "[0, 1]");
    }
    check_derived_length("boundary_push.window", window);
    if (!std::isfinite(max_share_of_window) || max_share_of_window <= 0.0 ||
        max_share_of_window > 1.0) {
        reject("boundary_push.max_share_of_window", max_share_of_window, "(0, 1]");
    }
}

void UpsamplingParams::validate() const {
    check_derived_length("upsampling.gamma", gamma);
    check_derived_length("upsampling.gamma_max", gamma_max);
    if (gamma > 0.0 && gamma_max > 0.0 && gamma_max <= gamma) {
        reject("upsampling.gamma_max", gamma_max,
               "(gamma, inf) with gamma = " + format_value(gamma));
    }
    check_open("upsampling.theta_c_deg", theta_c_deg, 0.0, 360.0);
    check_open("upsampling.theta_min_deg", theta_min_deg, 0.0, 90.0);
    check_open("upsampling.sigma_g_deg", sigma_g_deg, 0.0, 90.0);
    check_count("upsampling.max_insertions_per_point", max_insertions_per_point, 1, 1024);
    if (!std::isfinite(min_separation) || min_separation < 0.0 || min_separation >= 1.0) {
        reject("upsampling.min_separation", min_separation, "[0, 1)");
    }
    if (!std::isfinite(separation_height) || separation_height < 0.0 || separation_height > 10.0) {
        reject("upsampling.separation_height", separation_height, "[0, 10]");
    }
}

void FeatureEnhanceParams::validate() const {
    check_derived_length("enhance.gamma_enhance", gamma_enhance);
    if (!std::isfinite(min_separation) || min_separation < 0.0 || min_separation >= 1.0) {
        reject("enhance.min_separation", min_separation, "[0, 1)");
    }
}

void RefineParams::validate() const {
    spacing.validate();
    normals.validate();
    boundary.validate();
    normal_smoothing.validate();
    position_smoothing.validate();
    boundary_direction.validate();
    boundary_direction_smoothing.validate();
    boundary_position_smoothing.validate();
    interior_follow.validate();
    boundary_push.validate();
    upsampling.validate();
    enhance.validate();
    if (!std::isfinite(max_memory_gb) || max_memory_gb < 0.0) {
        reject("max_memory_gb", max_memory_gb, "0 (80% of the physical memory) or > 0 GB");
    }
}

RefineParams RefineParams::resolve(double s) const {
    validate();
    if (!std::isfinite(s) || s <= 0.0) reject("spacing (resolved)", s, "(0, inf) metres");
    RefineParams out = *this;
    out.spacing.spacing = s;
    const double r = boundary.beta * s;
    out.normals.radius = or_default(normals.radius, r);
    out.boundary.radius = or_default(boundary.radius, r);
    out.boundary.height_tolerance = or_default(boundary.height_tolerance, 2.0 * s);
    out.boundary.max_radius = or_default(boundary.max_radius, 2.0 * out.boundary.radius);
    out.normal_smoothing.radius = or_default(normal_smoothing.radius, r);
    out.normal_smoothing.sigma_f =
        or_default(normal_smoothing.sigma_f, out.normal_smoothing.radius / 2.0);
    out.position_smoothing.radius = or_default(position_smoothing.radius, r);
    out.position_smoothing.sigma_f =
        or_default(position_smoothing.sigma_f, out.position_smoothing.radius / 2.0);
    auto& direction = out.boundary_direction_smoothing;
    direction.radius = or_default(direction.radius, r);
    direction.sigma_f = or_default(direction.sigma_f, direction.radius / 2.0);
    auto& position = out.boundary_position_smoothing;
    position.radius = or_default(position.radius, r);
    position.sigma_f = or_default(position.sigma_f, position.radius / 2.0);
    out.interior_follow.radius = or_default(interior_follow.radius, r);
    out.boundary_push.window = or_default(boundary_push.window, 2.0 * r);
    out.upsampling.gamma = or_default(upsampling.gamma, s);
    out.upsampling.gamma_max =
        or_default(upsampling.gamma_max, kDefaultReachInGamma * out.upsampling.gamma);
    out.enhance.gamma_enhance = or_default(enhance.gamma_enhance, out.upsampling.gamma / 2.0);

    check_resolved_length("normals.radius", out.normals.radius);
    check_resolved_length("boundary.radius", out.boundary.radius);
    check_resolved_length("boundary.height_tolerance", out.boundary.height_tolerance);
    if (out.boundary.max_radius < out.boundary.radius) {
        reject("boundary.max_radius", out.boundary.max_radius,
               "[radius, inf) with radius = " + format_value(out.boundary.radius));
    }
    if (out.upsampling.gamma_max <= out.upsampling.gamma) {
        reject("upsampling.gamma_max", out.upsampling.gamma_max,
               "(gamma, inf) with gamma = " + format_value(out.upsampling.gamma));
    }
    if (out.enhance.gamma_enhance >= out.upsampling.gamma) {
        reject("enhance.gamma_enhance", out.enhance.gamma_enhance,
               "(0, gamma) with gamma = " + format_value(out.upsampling.gamma));
    }
    check_relative_length("normals.radius", out.normals.radius, s);
    check_relative_length("boundary.radius", out.boundary.radius, s);
    check_relative_length("boundary.max_radius", out.boundary.max_radius, s, 2.0 * kLongest);
    check_relative_length("normal_smoothing.radius", out.normal_smoothing.radius, s);
    check_relative_length("position_smoothing.radius", out.position_smoothing.radius, s);
    check_relative_length("boundary_direction_smoothing.radius", direction.radius, s);
    check_relative_length("boundary_position_smoothing.radius", position.radius, s);
    check_relative_length("interior_follow.radius", out.interior_follow.radius, s);
    check_relative_length("boundary_push.window", out.boundary_push.window, s, 2.0 * kLongest);
    check_relative_length("upsampling.gamma", out.upsampling.gamma, s);
    check_relative_length("upsampling.gamma_max", out.upsampling.gamma_max, s, 2.0 * kLongest);
    check_relative_length("enhance.gamma_enhance", out.enhance.gamma_enhance, s);
    return out;
}

}  // namespace lidar_refine
