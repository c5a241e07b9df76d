/* algorithm.md 3.1 on the device: interior gap filling in colour passes (docs/decisions.md,
 * "Engine up-sampling: colour passes"). One work-item runs the serial rules for every point of
 * one grid cell, in slot order, and appends what it inserts to the slots of the cell it lands
 * in. Cells are at least as wide as everything a visit reads or writes is far from the visited
 * point, so a work-item touches only the 3 x 3 cells around its own; the host launches the
 * cells of one colour (column mod 3, row mod 3) together, whose 3 x 3 blocks never overlap, and
 * the result does not depend on how the device schedules them.
 *
 * Slots: point fields with stride `stride` (component c of slot i at [c * stride + i]);
 * positions hi/lo as in common.clh, normals 3 components. A work-item computes in float
 * coordinates relative to its cell's corner (cell_corner: x hi, x lo, y hi, y lo), exact to
 * float precision of the offset wherever the cloud lies (algorithm.md D1). Cell k holds slots
 * cell_start[k] .. + cell_count[k], room up to cell_start[k] + cell_capacity[k];
 * cell_block[9 k + 3 (dy + 1) + dx + 1] is the cell (dx, dy) away from k, or -1 when the grid has
 * none there (nothing lies in it).
 *
 * Limits, compiled in by the host: LR_MAX_NEIGHBOURS (points within gamma_max of a visited
 * point) and LR_MAX_TRIED (gaps one visit tries; the serial rule allows 8 (cap + 1)). A visit that
 * would pass one, or insert into a full or missing cell, sets a bit of *overflow and stops its
 * work-item; the host then runs the whole pass again with more room, so nothing is dropped. */
#include "common.clh"

#define LR_OVERFLOW_PRIVATE 1 /* LR_MAX_NEIGHBOURS or LR_MAX_TRIED */
#define LR_OVERFLOW_CAPACITY 2
#define LR_OVERFLOW_OUTSIDE 4

#define LR_SLOT_VISIT 1u   /* the pass visits this point */
#define LR_SLOT_VISITED 2u /* ... and has */

#define LR_TWO_PI 6.28318530717958647692f

typedef struct {
    __global float* pos;
    __global float* nrm;
    __global uchar* flags;
    __global const int* start;
    __global const int* capacity;
    __global int* count;
    __global const int* block;
    int stride;
    int cell;      /* the work-item's cell */
    float4 corner; /* its corner: x hi, x lo, y hi, y lo */
    float width;   /* cell width, metres */
} Grid;

typedef struct {
    float radius, radius_sq, radius_max, theta_c, theta_min, min_separation, coincident_sq;
    float inv_sigma_f_sq, inv_g_scale;
    int cap;
} Rule;

/* Slot s relative to the work-item's cell corner. */
inline float3 slot_position(const Grid* g, int s) {
    const float3 hi = lr_load3(g->pos, g->stride, s);
    const float3 lo = lr_load3(g->pos + 3 * g->stride, g->stride, s);
    return (float3)((hi.x - g->corner.x) + (lo.x - g->corner.y),
                    (hi.y - g->corner.z) + (lo.y - g->corner.w), hi.z + lo.z);
}

/* Stores a point given relative to the cell corner as hi/lo (two-sum: the corner is the larger
 * term, so hi + lo carries corner + local exactly up to float rounding of the local part). */
inline void store_position(const Grid* g, int s, float3 rel) {
    const float x = g->corner.x + rel.x, y = g->corner.z + rel.y;
    const float3 hi = (float3)(x, y, rel.z);
    const float3 lo = (float3)((rel.x - (x - g->corner.x)) + g->corner.y,
                               (rel.y - (y - g->corner.z)) + g->corner.w, 0.0f);
    lr_store3(g->pos, g->stride, s, hi);
    lr_store3(g->pos + 3 * g->stride, g->stride, s, lo);
}

inline float3 slot_normal(const Grid* g, int s) { return lr_load3(g->nrm, g->stride, s); }

/* The cell (dx, dy in -1..1) of the work-item's block that x-y coordinate `v` lies in; -1 when
 * it lies outside the block or the grid has no cell there. */
inline int block_cell(const Grid* g, float2 v) {
    const int dx = (int)floor(v.x / g->width);
    const int dy = (int)floor(v.y / g->width);
    if (dx < -1 || dx > 1 || dy < -1 || dy > 1) return -1;
    return g->block[9 * g->cell + 3 * (dy + 1) + dx + 1];
}

/* The cell range of the block a query of `radius` around `q` reads, clamped to the block. */
inline int4 block_range(const Grid* g, float3 q, float radius) {
    const int x0 = (int)floor((q.x - radius) / g->width);
    const int x1 = (int)floor((q.x + radius) / g->width);
    const int y0 = (int)floor((q.y - radius) / g->width);
    const int y1 = (int)floor((q.y + radius) / g->width);
    return (int4)(max(x0, -1), min(x1, 1), max(y0, -1), min(y1, 1));
}

inline float distance_sq(float3 a, float3 b) {
    const float3 d = a - b;
    return d.x * d.x + d.y * d.y + d.z * d.z;
}

/* Whether any point lies within `radius` (inclusive) of `q`. */
inline bool any_within(const Grid* g, float3 q, float radius) {
    if (!(radius > 0.0f)) return false;
    const float r_sq = radius * radius;
    const int4 r = block_range(g, q, radius);
    for (int dy = r.z; dy <= r.w; ++dy) {
        for (int dx = r.x; dx <= r.y; ++dx) {
            const int c = g->block[9 * g->cell + 3 * (dy + 1) + dx + 1];
            if (c < 0) continue;
            const int end = g->start[c] + g->count[c];
            for (int s = g->start[c]; s < end; ++s) {
                if (distance_sq(slot_position(g, s), q) <= r_sq) return true;
            }
        }
    }
    return false;
}

/* Every point other than `self` within `radius` of `q` into ids / d2; returns how many, or -1
 * when there are more than LR_MAX_NEIGHBOURS. */
inline int gather(const Grid* g, float3 q, float radius, int self, int* ids, float* d2) {
    const float r_sq = radius * radius;
    const int4 r = block_range(g, q, radius);
    int n = 0;
    for (int dy = r.z; dy <= r.w; ++dy) {
        for (int dx = r.x; dx <= r.y; ++dx) {
            const int c = g->block[9 * g->cell + 3 * (dy + 1) + dx + 1];
            if (c < 0) continue;
            const int end = g->start[c] + g->count[c];
            for (int s = g->start[c]; s < end; ++s) {
                if (s == self) continue;
                const float d = distance_sq(slot_position(g, s), q);
                if (!(d <= r_sq)) continue;
                if (n == LR_MAX_NEIGHBOURS) return -1;
                ids[n] = s;
                d2[n] = d;
                ++n;
            }
        }
    }
    return n;
}

/* The bilateral projector (algorithm.md 3.1): the weighted mean offset along n_p and, when
 * has_q, along n_q of the points within radius_max of `base`; NaN where the weights vanish. */
inline float2 surface_offsets(const Grid* g, const Rule* rule, float3 base, float3 n_p, float3 n_q,
                              bool has_q) {
    const float r_sq = rule->radius_max * rule->radius_max;
    const int4 r = block_range(g, base, rule->radius_max);
    float weighted_p = 0.0f, weights_p = 0.0f, weighted_q = 0.0f, weights_q = 0.0f;
    for (int dy = r.z; dy <= r.w; ++dy) {
        for (int dx = r.x; dx <= r.y; ++dx) {
            const int c = g->block[9 * g->cell + 3 * (dy + 1) + dx + 1];
            if (c < 0) continue;
            const int end = g->start[c] + g->count[c];
            for (int s = g->start[c]; s < end; ++s) {
                const float3 offset = slot_position(g, s) - base;
                const float d = lr_dot3(offset, offset);
                if (!(d <= r_sq)) continue;
                const float3 n_i = slot_normal(g, s);
                const float w_p = lr_bilateral_weight(d, rule->inv_sigma_f_sq,
                                                      1.0f - lr_dot3(n_p, n_i), rule->inv_g_scale);
                weighted_p += w_p * lr_dot3(offset, n_p);
                weights_p += w_p;
                if (has_q) {
                    const float w_q = lr_bilateral_weight(
                        d, rule->inv_sigma_f_sq, 1.0f - lr_dot3(n_q, n_i), rule->inv_g_scale);
                    weighted_q += w_q * lr_dot3(offset, n_q);
                    weights_q += w_q;
                }
            }
        }
    }
    const float nan = NAN;
    return (float2)(weights_p > 1e-30f ? weighted_p / weights_p : nan,
                    has_q && weights_q > 1e-30f ? weighted_q / weights_q : nan);
}

inline bool is_unit_normal(float3 n) { return fabs(lr_dot3(n, n) - 1.0f) < 1e-5f; }

/* Angle of the projection of `offset` on (u, v), or NaN when it is within the coincident
 * distance of the centre. */
inline float projected_angle(float3 offset, float3 u, float3 v, float coincident_sq) {
    const float x = lr_dot3(offset, u), y = lr_dot3(offset, v);
    if (!(x * x + y * y > coincident_sq)) return NAN;
    return lr_atan2(y, x);
}

/* Whether `angle` lies inside the gap from `start` of `size`, more than `margin` from both
 * edges; every direction is open when the neighbourhood was empty (from < 0). */
inline bool gap_admits(float angle, float start, float size, int from, float margin) {
    if (!isfinite(angle)) return false;
    if (from < 0) return true;
    float offset = fmod(angle - start, LR_TWO_PI);
    if (offset < 0.0f) offset += LR_TWO_PI;
    return offset > margin && size - offset > margin;
}

/* Appends a point to the cell it lands in; returns false (and sets *overflow) when the cell is
 * full or outside the block. */
inline bool insert_point(const Grid* g, float3 point, float3 normal,
                         volatile __global int* overflow) {
    const int c = block_cell(g, point.xy);
    if (c < 0) {
        atomic_or(overflow, LR_OVERFLOW_OUTSIDE);
        return false;
    }
    const int n = g->count[c];
    if (n == g->capacity[c]) {
        atomic_or(overflow, LR_OVERFLOW_CAPACITY);
        return false;
    }
    const int s = g->start[c] + n;
    store_position(g, s, point);
    lr_store3(g->nrm, g->stride, s, normal);
    g->flags[s] = LR_SLOT_VISIT;
    g->count[c] = n + 1;
    return true;
}

/* The visit of algorithm.md 3.1 for slot p. Returns false when it stopped on an overflow. */
inline bool fill_point(const Grid* g, const Rule* rule, int p, volatile __global int* overflow,
                       int4* counts) {
    const float3 centre = slot_position(g, p);
    const float3 normal = slot_normal(g, p);
    /* tangent_frame of algorithm.md section 1 */
    const float3 axis =
        fabs(normal.x) > 0.9f ? (float3)(0.0f, 1.0f, 0.0f) : (float3)(1.0f, 0.0f, 0.0f);
    const float3 u = lr_normalise3_or_zero(axis - lr_dot3(axis, normal) * normal);
    const float3 v = lr_cross3(normal, u);
    counts->x += 1;

    int ids[LR_MAX_NEIGHBOURS];
    float d2[LR_MAX_NEIGHBOURS];
    float ray_angle[LR_MAX_NEIGHBOURS];
    int ray_id[LR_MAX_NEIGHBOURS];
    int shell[LR_MAX_NEIGHBOURS];
    int tried_from[LR_MAX_TRIED];
    int tried_to[LR_MAX_TRIED];
    int tried = 0;
    int inserted = 0;
    const int max_rounds = 8 * (rule->cap + 1);
    for (int round = 0; round < max_rounds && inserted < rule->cap; ++round) {
        const int n = gather(g, centre, rule->radius_max, p, ids, d2);
        if (n < 0) {
            atomic_or(overflow, LR_OVERFLOW_PRIVATE);
            return false;
        }
        /* Rays of the inner neighbours, sorted by (angle, id); the shell by (d2, id). */
        int rays = 0, shell_size = 0;
        for (int k = 0; k < n; ++k) {
            if (d2[k] <= rule->radius_sq) {
                const float angle =
                    projected_angle(slot_position(g, ids[k]) - centre, u, v, rule->coincident_sq);
                if (!isfinite(angle)) continue;
                int at = rays;
                while (at > 0 && (ray_angle[at - 1] > angle ||
                                  (ray_angle[at - 1] == angle && ray_id[at - 1] > ids[k]))) {
                    ray_angle[at] = ray_angle[at - 1];
                    ray_id[at] = ray_id[at - 1];
                    --at;
                }
                ray_angle[at] = angle;
                ray_id[at] = ids[k];
                ++rays;
            } else {
                int at = shell_size;
                while (at > 0 && (d2[shell[at - 1]] > d2[k] ||
                                  (d2[shell[at - 1]] == d2[k] && ids[shell[at - 1]] > ids[k]))) {
                    shell[at] = shell[at - 1];
                    --at;
                }
                shell[at] = k;
                ++shell_size;
            }
        }
        /* The largest untried gap over theta_c (ties: lower `from`). */
        float gap_size = -1.0f, gap_start = 0.0f;
        int gap_from = -1, gap_to = -1;
        bool found = false;
        const int gap_count = rays == 0 ? 1 : rays;
        for (int k = 0; k < gap_count; ++k) {
            float size, start;
            int from, to;
            if (rays == 0) {
                size = LR_TWO_PI;
                start = 0.0f;
                from = -1;
                to = -1;
            } else {
                const bool last = k + 1 == rays;
                start = ray_angle[k];
                size = last ? ray_angle[0] + LR_TWO_PI - start : ray_angle[k + 1] - start;
                from = ray_id[k];
                to = last ? ray_id[0] : ray_id[k + 1];
            }
            if (!(size > rule->theta_c + LR_GAP_TIE_MARGIN)) continue;
            if (found && (size < gap_size || (size == gap_size && from >= gap_from))) continue;
            bool was_tried = false;
            for (int t = 0; t < tried; ++t) {
                if (tried_from[t] == from && tried_to[t] == to) was_tried = true;
            }
            if (was_tried) continue;
            found = true;
            gap_size = size;
            gap_start = start;
            gap_from = from;
            gap_to = to;
        }
        if (!found) break;
        if (tried == LR_MAX_TRIED) {
            atomic_or(overflow, LR_OVERFLOW_PRIVATE);
            return false;
        }
        tried_from[tried] = gap_from;
        tried_to[tried] = gap_to;
        ++tried;

        /* End points by increasing distance (algorithm.md 3.1, try_end_points). */
        bool placed = false;
        for (int k = 0; k < shell_size && !placed; ++k) {
            const int q = ids[shell[k]];
            const float3 qp = slot_position(g, q);
            const float angle = projected_angle(qp - centre, u, v, rule->coincident_sq);
            if (!gap_admits(angle, gap_start, gap_size, gap_from, rule->theta_min)) continue;
            const float distance = sqrt(d2[shell[k]]);
            const float3 base =
                centre + fmin(distance / 2.0f, rule->radius) * (qp - centre) / distance;
            if (any_within(g, base, rule->min_separation)) continue;
            const float3 n_q = slot_normal(g, q);
            const float2 along = surface_offsets(g, rule, base, normal, n_q, is_unit_normal(n_q));
            const float limit = isnan(along.y) ? INFINITY : fabs(along.y);
            if (isnan(along.x) || fabs(along.x) > limit) continue;
            const float3 point = base + along.x * normal;
            if (any_within(g, point, rule->min_separation)) continue;
            if (!insert_point(g, point, normal, overflow)) return false;
            placed = true;
        }
        if (placed) {
            ++inserted;
            counts->y += 1;
        } else {
            counts->w += 1;
        }
    }
    if (inserted >= rule->cap) counts->z += 1;
    return true;
}

/* One colour pass: work-item k visits cell colour_cells[colour_offset + k]. counters: 4 per cell
 * (visited, inserted, capped, skipped gaps), added to; status[0]: overflow bits, status[1]: points
 * inserted by every pass so far. */
__kernel void interior_upsampling(
    __global float* positions, __global float* normals, __global uchar* flags, int stride,
    __global const int* cell_start, __global const int* cell_capacity, __global int* cell_count,
    __global const int* cell_block, __global const float* cell_corner,
    __global const int* colour_cells, int colour_offset, int colour_count, __global int* counters,
    volatile __global int* status, float cell_width, float radius, float radius_max, float theta_c,
    float theta_min, float min_separation, float inv_sigma_f_sq, float inv_g_scale, int cap) {
    const int k = (int)get_global_id(0);
    if (k >= colour_count) return;
    Grid g;
    g.pos = positions;
    g.nrm = normals;
    g.flags = flags;
    g.start = cell_start;
    g.capacity = cell_capacity;
    g.count = cell_count;
    g.block = cell_block;
    g.stride = stride;
    g.cell = colour_cells[colour_offset + k];
    g.corner = vload4(g.cell, cell_corner);
    g.width = cell_width;
    Rule rule;
    rule.radius = radius;
    /* inclusive with slack: points inserted exactly gamma apart stay neighbours in float */
    rule.radius_sq = radius * radius * (1.0f + 1e-5f);
    rule.radius_max = radius_max;
    rule.theta_c = theta_c;
    rule.theta_min = theta_min;
    rule.min_separation = min_separation;
    rule.coincident_sq = (1e-6f * radius) * (1e-6f * radius);
    rule.inv_sigma_f_sq = inv_sigma_f_sq;
    rule.inv_g_scale = inv_g_scale;
    rule.cap = cap;
    int4 counts = (int4)(0);
    /* The cell's count grows as its own insertions land in it: they are visited in turn. */
    for (int s = g.start[g.cell]; s < g.start[g.cell] + g.count[g.cell]; ++s) {
        if (flags[s] != LR_SLOT_VISIT) continue;
        flags[s] = LR_SLOT_VISIT | LR_SLOT_VISITED;
        if (!fill_point(&g, &rule, s, status, &counts)) break;
    }
    counters[4 * g.cell] += counts.x;
    counters[4 * g.cell + 1] += counts.y;
    counters[4 * g.cell + 2] += counts.z;
    counters[4 * g.cell + 3] += counts.w;
    if (counts.y > 0) atomic_add(status + 1, counts.y);
}
