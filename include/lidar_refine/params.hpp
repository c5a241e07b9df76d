#pragma once
/// @file params.hpp
/// Parameters of every refinement stage: one plain aggregate per stage with the paper's
/// defaults, each with validate().
///
/// Lengths are metres, angles degrees (fields ending in `_deg`). A length of 0 means "derive it
/// from the point spacing s" the way the paper does (r = beta * s, h = 2 s, gamma = s, ...);
/// RefineParams::resolve(s) turns every such 0 into metres, and the backends only ever see
/// resolved values. validate() throws InvalidParameter with a message of the form
/// `params: boundary.theta_c_deg = 200 is outside (0, 360)`. resolve(s) also bounds every
/// resolved radius and gamma to [0.05 s, 20 s] (boundary.max_radius and gamma_max to 40 s):
/// outside that a neighbourhood holds no point or the whole cloud.

#include <cstddef>
#include <string>

namespace lidar_refine {

/// Point spacing estimate (algorithm.md D2): s = sqrt(A / N) over the occupied cells of an x-y
/// grid.
struct SpacingParams {
    /// Point spacing s, metres. Default 0 = estimate it from the cloud (D2). Valid: 0 or > 0.
    /// Every derived length scales with it, so a larger value widens every neighbourhood.
    double spacing = 0.0;
    /// Width of the occupancy grid cells, in spacings. Default 3. Valid: [1, 20]. Larger cells
    /// tolerate sparser or more irregular sampling but overstate the area along the outline.
    double cell_factor = 3.0;
    /// Accept a given `spacing` more than 100x away from the estimate (the command line's
    /// --force). Default false: such a spacing is an InvalidParameter, since every
    /// neighbourhood scales with it (1e9 m on a roof made each row the whole cloud).
    bool force = false;

    void validate() const;
};

/// PCA normal estimation (algorithm.md D3), used only when the input has no normals.
struct NormalParams {
    /// Neighbours besides the point itself, count. Default 16. Valid: [3, 256]. More neighbours
    /// give smoother normals and rounder ridges.
    int k = 16;
    /// Radius, metres; when N_r(p) holds more points than k, all of N_r(p) is used. Default
    /// 0 = beta * s. Valid: 0 or > 0.
    double radius = 0.0;

    void validate() const;
};

/// Roof blocks (algorithm.md D4) and boundary detection (algorithm.md section 1, D5): both share r
/// and h.
///
/// Differs from the paper: the literal criterion (largest angular gap of N_r(p) > theta_c)
/// labels about a quarter of the interior of noisy scan-line data as boundary, so the
/// neighbourhood holds at least min_neighbours points; docs/decisions.md records the
/// measurements behind it.
struct BoundaryParams {
    /// Radius factor beta: r = beta * s. Default 2 (paper: beta in [1, 2]). Valid: (0, 10].
    /// Larger values connect sparser roofs and make detection less sensitive to gaps.
    double beta = 2.0;
    /// Neighbourhood radius r, metres. Default 0 = beta * s. Valid: 0 or > 0.
    double radius = 0.0;
    /// Height tolerance h, metres: neighbours farther than h from p both in z and from p's
    /// tangent plane belong to another roof block (algorithm.md D4).
    /// Default 0 = 2 s. Valid: 0 or > 0. Larger values merge roof blocks across smaller steps.
    double height_tolerance = 0.0;
    /// Angular gap threshold theta_c, degrees. Default 90 (paper: pi/2). Valid: (0, 360).
    /// Larger values label fewer points as boundary.
    double theta_c_deg = 90.0;
    /// Minimum neighbourhood size, count: when N_r(p) holds fewer points (after the h filter),
    /// the min_neighbours nearest are used instead. Default 24, about twice the expected size of
    /// N_r at beta = 2, so that on scan-line sampling (across-track spacing 1.7 s) the
    /// neighbourhood always reaches the next scan line on each side. 0 = the paper's bare
    /// radius. Valid: [0, 256]. Larger values find fewer false gaps in noisy interiors but
    /// round the boundary at sharp corners. docs/decisions.md has the measurements.
    int min_neighbours = 24;
    /// Farthest a min_neighbours neighbour may be, metres. Default 0 = 2 r. Valid: 0 or > 0.
    /// Keeps isolated points isolated (D5) instead of reaching for a distant roof.
    double max_radius = 0.0;
    /// Optional second test: a point is boundary only if the tangent-plane offset of its
    /// neighbourhood centroid, relative to the mean projected neighbour distance, also exceeds
    /// this value (a half-disc gives about 0.64, an even neighbourhood about 0). Dimensionless,
    /// default 0 = off (measured to add little once min_neighbours is set). Valid: [0, 1].
    /// Larger values label fewer points.
    double centroid_offset = 0.0;

    void validate() const;
    /// theta_c in radians.
    double theta_c() const;
};

/// Normal smoothing (algorithm.md 2.1): bilateral filter of normals over N_r(p).
struct NormalSmoothingParams {
    /// Neighbourhood radius r, metres. Default 0 = beta * s. Valid: 0 or > 0.
    double radius = 0.0;
    /// Spatial Gaussian width sigma_f, metres. Default 0 = radius / 2 (paper). Valid: 0 or > 0.
    /// Larger values average more evenly over the neighbourhood.
    double sigma_f = 0.0;
    /// Influence angle sigma_g, degrees. Default 15 (paper). Valid: (0, 90). Larger values let
    /// normals of neighbouring roof planes blend, rounding ridges.
    double sigma_g_deg = 15.0;
    /// Jacobi passes. Default 8 (paper: 1): the first count that halves the angle error on a
    /// plane at noise 0.5 s (docs/decisions.md). Valid: [0, 100]; 0 skips the stage. More passes
    /// remove more noise at linear cost.
    int iterations = 8;

    void validate() const;
};

/// Position smoothing (algorithm.md 2.2): each point moves along its normal towards the bilateral
/// average of its projections onto the neighbours' tangent planes.
struct PositionSmoothingParams {
    /// Neighbourhood radius r, metres. Default 0 = beta * s. Valid: 0 or > 0.
    double radius = 0.0;
    /// Spatial Gaussian width sigma_f, metres. Default 0 = radius / 2. Valid: 0 or > 0.
    double sigma_f = 0.0;
    /// Influence angle sigma_g, degrees. Default 15. Valid: (0, 90).
    double sigma_g_deg = 15.0;
    /// Jacobi passes. Default 8 (paper: 1): the first count that halves the interior error on
    /// the paper's Fig. 3, 9 and 10 scenes (docs/decisions.md). Valid: [0, 100]; 0 skips the
    /// stage. More passes remove more noise at linear cost.
    int iterations = 8;

    void validate() const;
};

/// Boundary direction estimation (algorithm.md 2.3): principal axis of b and its k nearest
/// same-block boundary points.
struct BoundaryDirectionParams {
    /// Same-block boundary neighbours besides b, count. Default 8 (D7). Valid: [1, 256]. More
    /// neighbours give straighter directions and rounder corners.
    int k = 8;

    void validate() const;
};

/// Boundary direction smoothing (algorithm.md 2.4): x-y part over N^B_r(b), z part over N^Bs_r(b).
struct BoundaryDirectionSmoothingParams {
    /// Neighbourhood radius r (x-y distance), metres. Default 0 = beta * s. Valid: 0 or > 0.
    double radius = 0.0;
    /// Spatial Gaussian width sigma_f, metres. Default 0 = radius / 2. Valid: 0 or > 0.
    double sigma_f = 0.0;
    /// Influence angle sigma_g, degrees. Default 15. Valid: (0, 90). Larger values smooth
    /// directions across corners.
    double sigma_g_deg = 15.0;
    /// Jacobi passes. Default 2 (paper: 1; more changed nothing measurable, docs/decisions.md).
    /// Valid: [0, 100]; 0 skips the stage.
    int iterations = 2;

    void validate() const;
};

/// Boundary position smoothing (algorithm.md 2.5): b moves in its tangent plane, perpendicular to
/// d_b, towards the bilateral average of its projections onto lines through the neighbours. Differs
/// from the paper: the line through b_i runs along the bisector of d_b and d_i, not d_i, which
/// keeps curved boundaries in place (docs/decisions.md).
struct BoundaryPositionSmoothingParams {
    /// Neighbourhood radius r (x-y distance), metres. Default 0 = beta * s. Valid: 0 or > 0.
    double radius = 0.0;
    /// Spatial Gaussian width sigma_f, metres. Default 0 = radius / 2. Valid: 0 or > 0.
    double sigma_f = 0.0;
    /// Influence angle sigma_g, degrees. Default 15. Valid: (0, 90).
    double sigma_g_deg = 15.0;
    /// Jacobi passes, each followed by the interior follow-up. Default 4 (paper: 1): best at
    /// 100% noise on Fig. 9 (docs/decisions.md). Valid: [0, 100]; 0 skips the stage. More passes
    /// straighten noisy edges further but let the labelled envelope's wander through.
    int iterations = 4;

    void validate() const;
};

/// Interior follow-up (algorithm.md 2.6, D8): interior points in the way of a moved boundary point
/// move with it, so none is left outside the boundary.
struct InteriorFollowParams {
    /// Whether the follow-up runs after each boundary position iteration. Default true.
    bool enabled = true;
    /// Search radius for boundary points that may push an interior point, metres. Default
    /// 0 = beta * s. Valid: 0 or > 0. A boundary move longer than this pushes only the interior
    /// points within it.
    double radius = 0.0;

    void validate() const;
};

/// Outline push (algorithm.md 2.7, a departure): after boundary position smoothing each
/// boundary point moves outward on its tangent plane, across its boundary direction, to the
/// local envelope of the boundary plus `fraction` of the across-edge sample gap the boundary
/// does not already spread over, because the true edge lies on average half a gap beyond the
/// outermost row of samples (docs/decisions.md, "Outline push").
struct BoundaryPushParams {
    /// Share of the across-edge gap the boundary moves out. Default 0.5 (the expected position
    /// of the edge in the gap); 0 = off, the paper's boundary. Valid: [0, 1].
    double fraction = 0.5;
    /// Side of the square window on the roof side of the point that the gap is counted in,
    /// metres. Default 0 = 2 beta s (boundary.max_radius). Valid: 0 or > 0. It should span
    /// several rows: smaller windows make the estimate coarser.
    double window = 0.0;
    /// Longest move, as a share of `window`. Default 0.15 (0.6 s at the defaults). Valid:
    /// (0, 1]. Bounds the move where few rows make the gap estimate large; docs/decisions.md
    /// has the trade between the mean and the farthest point outside.
    double max_share_of_window = 0.15;

    void validate() const;
};

/// Interior and boundary gap filling (algorithm.md 3.1, 3.2).
struct UpsamplingParams {
    /// Target spacing gamma, metres. Default 0 = s. Valid: 0 or > 0. Smaller values insert more
    /// points.
    double gamma = 0.0;
    /// Search radius for end points gamma_max, metres. Default 0 = 2 * gamma. Valid: 0 or
    /// > gamma. Larger values bridge wider holes.
    double gamma_max = 0.0;
    /// Gap angle threshold theta_c, degrees. Default 90. Valid: (0, 360).
    double theta_c_deg = 90.0;
    /// Minimum angle between an end point and the gap's sides theta_min, degrees. Default 22.5
    /// (paper: pi/8). Valid: (0, 90). Larger values accept fewer end points.
    double theta_min_deg = 22.5;
    /// Influence angle sigma_g of the bilateral projector, degrees. Default 15. Valid: (0, 90).
    double sigma_g_deg = 15.0;
    /// Insertions per point at most (D10). Default 32. Valid: [1, 1024].
    int max_insertions_per_point = 32;
    /// Closest a point inserted by interior gap filling may come to an existing point, as a
    /// fraction of gamma: an end point whose base point lies nearer is skipped like one whose
    /// projection prefers n_q. Dimensionless, default 0.7 (docs/decisions.md, "Interior gap
    /// filling": without it a lattice whose neighbours sit a few degrees off 90 degrees opens
    /// gaps just above theta_c and is filled to about gamma / 2); 0 = the paper's rule. Valid:
    /// [0, 1). Larger values insert fewer points; above 1/sqrt(2) a lattice of spacing
    /// sqrt(2) gamma is filled at its cell centres instead of its edge midpoints.
    double min_separation = 0.7;
    /// How far along the visited point's normal the separation test looks, as a fraction of
    /// gamma: a point blocks an insertion when it lies within min_separation gamma across that
    /// normal and within this along it (a cylinder, never shorter than min_separation, so it
    /// holds the sphere and no two points come nearer than min_separation gamma). Without it
    /// (0: the sphere of radius min_separation gamma) inserted points stack into layers inside
    /// a noisy slab once end points lie far enough apart (docs/decisions.md, "End-point
    /// reach"). Dimensionless, default 0. Valid: [0, 10].
    double separation_height = 0.0;

    void validate() const;
};

/// Feature enhancing (algorithm.md 3.3): denser filling near ridges and boundaries.
struct FeatureEnhanceParams {
    /// Whether feature enhancing runs after gap filling. Default true.
    bool enabled = true;
    /// Feature radius gamma_e, metres. Default 0 = gamma / 2. Valid: 0 or in (0, gamma).
    /// Smaller values insert more points near features.
    double gamma_enhance = 0.0;
    /// Closest a point inserted around an interior feature may come to an existing point, as a
    /// fraction of gamma_e (UpsamplingParams::min_separation at the finer radius). Default 0.5
    /// (docs/decisions.md, "Feature enhancing": without it points projected onto a ridge from
    /// both sides land on top of each other; 0.7 halves the gain at the ridge). Valid: [0, 1).
    double min_separation = 0.5;

    void validate() const;
};

/// Every stage's parameters. The CLI fills it from its option table; library users set fields
/// directly. `beta` of `boundary` also derives the radius of every smoothing stage.
struct RefineParams {
    SpacingParams spacing;
    NormalParams normals;
    BoundaryParams boundary;
    NormalSmoothingParams normal_smoothing;
    PositionSmoothingParams position_smoothing;
    BoundaryDirectionParams boundary_direction;
    BoundaryDirectionSmoothingParams boundary_direction_smoothing;
    BoundaryPositionSmoothingParams boundary_position_smoothing;
    InteriorFollowParams interior_follow;
    BoundaryPushParams boundary_push;
    UpsamplingParams upsampling;
    FeatureEnhanceParams enhance;
    /// Memory the smoothing step may plan for, GB (1e9 bytes). Default 0 = 80% of the
    /// machine's physical memory. Valid: 0 or > 0. Before the neighbour lists are built their
    /// size is estimated from the spacing and the radii; a larger estimate is an InputError
    /// that says how much and what to change, instead of an allocation failure.
    double max_memory_gb = 0.0;

    /// Validates every stage; throws InvalidParameter naming the first bad field and value.
    void validate() const;

    /// A copy with every derived length (0) set from the spacing `s` (metres, > 0): radii =
    /// beta * s, h = 2 s, sigma_f = radius / 2, gamma = s, gamma_max = 2 gamma, gamma_e =
    /// gamma / 2; `spacing.spacing` becomes s. Throws InvalidParameter when s is not positive
    /// and finite or a resolved value is out of range (e.g. gamma_max <= gamma).
    RefineParams resolve(double s) const;
};

/// Converts degrees to radians.
double degrees_to_radians(double degrees);

}  // namespace lidar_refine
