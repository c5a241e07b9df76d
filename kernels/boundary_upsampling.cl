/* algorithm.md 3.2 on the device: boundary gap filling in colour passes (kernels/colour_pass.clh
 * has the schedule and the slot grid). A visit is the serial one (LineGapFiller::fill of the
 * reference): each side +d_b, -d_b of a boundary point b with no same-block boundary point on it
 * (within theta_c / 2 of the direction) at most gamma along d_b gets one point from the nearest
 * same-block boundary point on that side farther than gamma along d_b: the base point on the
 * segment, min(t / 2, gamma) from b along d_b, moved onto the bilaterally averaged boundary line,
 * choosing between d_b and d_q; it is kept when no point lies within gamma / 2 of it. */
#include "colour_pass.clh"

typedef struct {
    float radius, reach, radius_max, cos_half_angle, coincident, separation;
    float inv_sigma_f_sq, inv_g_scale;
    int cap;
} LineRule;

inline float3 slot_direction(const Grid* g, int s) { return lr_load3(g->dir, g->stride, s); }

/* How far along sign * d `offset` reaches when it lies on that side (its angle to sign * d at
 * most the half angle), else -1. */
inline float along_line(float3 offset, float3 d, int sign, float cos_half_angle) {
    const float t = (float)sign * lr_dot3(offset, d);
    return t >= cos_half_angle * sqrt(lr_dot3(offset, offset)) ? t : -1.0f;
}

inline bool on_block_line(const Grid* g, int s, int block) {
    return g->on_line[s] != 0 && g->roof_block[s] == block;
}

/* The boundary points of roof block `block` other than `self` within `radius` of `q`, sorted by
 * (distance, slot), into ids / d2; returns how many, or -1 when there are more than
 * LR_MAX_NEIGHBOURS. */
inline int gather_line(const Grid* g, float3 q, float radius, int block, int self, int* ids,
                       float* d2) {
    const float r_sq = radius * radius;
    const int4 r = block_range(g, q, radius);
    int n = 0;
    for (int dy = r.z; dy <= r.w; ++dy) {
        for (int dx = r.x; dx <= r.y; ++dx) {
            const int c = g->block[9 * g->cell + 3 * (dy + 1) + dx + 1];
            if (c < 0) continue;
            const int end = g->start[c] + g->count[c];
            for (int s = g->start[c]; s < end; ++s) {
                if (s == self || !on_block_line(g, s, block)) continue;
                const float d = distance_sq(slot_position(g, s), q);
                if (!(d <= r_sq)) continue;
                if (n == LR_MAX_NEIGHBOURS) return -1;
                int at = n;
                while (at > 0 && (d2[at - 1] > d || (d2[at - 1] == d && ids[at - 1] > s))) {
                    ids[at] = ids[at - 1];
                    d2[at] = d2[at - 1];
                    --at;
                }
                ids[at] = s;
                d2[at] = d;
                ++n;
            }
        }
    }
    return n;
}

/* The bilateral line projector (algorithm.md 3.2): the weighted mean of the offsets from `base`
 * to the lines along `d` through the block's boundary points within radius_max, w = f(distance)
 * g(1 - |<d, d_i>|); NaN components when the weights vanish. */
inline float3 line_offset(const Grid* g, const LineRule* rule, float3 base, float3 d, int block) {
    const float r_sq = rule->radius_max * rule->radius_max;
    const int4 r = block_range(g, base, rule->radius_max);
    float3 weighted = (float3)(0.0f);
    float weights = 0.0f;
    for (int dy = r.z; dy <= r.w; ++dy) {
        for (int dx = r.x; dx <= r.y; ++dx) {
            const int c = g->block[9 * g->cell + 3 * (dy + 1) + dx + 1];
            if (c < 0) continue;
            const int end = g->start[c] + g->count[c];
            for (int s = g->start[c]; s < end; ++s) {
                if (!on_block_line(g, s, block)) continue;
                const float3 e = slot_position(g, s) - base;
                const float dist_sq = lr_dot3(e, e);
                if (!(dist_sq <= r_sq)) continue;
                const float w = lr_bilateral_weight(dist_sq, rule->inv_sigma_f_sq,
                                                    1.0f - fabs(lr_dot3(d, slot_direction(g, s))),
                                                    rule->inv_g_scale);
                weighted += w * (e - lr_dot3(e, d) * d);
                weights += w;
            }
        }
    }
    return weights > 1e-30f ? weighted / weights : (float3)(NAN);
}

inline bool is_unit_direction(float3 d) { return fabs(lr_dot3(d, d) - 1.0f) < 1e-5f; }

/* The visit of algorithm.md 3.2 for slot b. Returns false when it stopped on an overflow. */
inline bool fill_line_point(const Grid* g, const LineRule* rule, int b,
                            volatile __global int* overflow, int4* counts) {
    const float3 centre = slot_position(g, b);
    const float3 direction = slot_direction(g, b);
    const float3 normal = slot_normal(g, b);
    const int block = g->roof_block[b];
    counts->x += 1;
    int ids[LR_MAX_NEIGHBOURS];
    float d2[LR_MAX_NEIGHBOURS];
    int inserted = 0;
    for (int side = 0; side < 2; ++side) {
        if (inserted >= rule->cap) break;
        const int sign = side == 0 ? 1 : -1;
        const int n = gather_line(g, centre, rule->radius_max, block, b, ids, d2);
        if (n < 0) {
            atomic_or(overflow, LR_OVERFLOW_PRIVATE);
            return false;
        }
        bool covered = false;
        for (int k = 0; k < n && !covered; ++k) {
            const float t = along_line(slot_position(g, ids[k]) - centre, direction, sign,
                                       rule->cos_half_angle);
            covered = t > rule->coincident && t <= rule->reach;
        }
        if (covered) continue;
        bool placed = false;
        for (int k = 0; k < n && !placed; ++k) {
            const int q = ids[k];
            const float3 qp = slot_position(g, q);
            const float t = along_line(qp - centre, direction, sign, rule->cos_half_angle);
            if (!(t > rule->reach)) continue;
            const float3 base = centre + fmin(0.5f, rule->radius / t) * (qp - centre);
            const float3 along_b = line_offset(g, rule, base, direction, block);
            const float3 d_q = slot_direction(g, q);
            float move_q = INFINITY;
            if (is_unit_direction(d_q)) {
                const float3 along_q = line_offset(g, rule, base, d_q, block);
                move_q = sqrt(lr_dot3(along_q, along_q));
                if (isnan(move_q)) move_q = INFINITY;
            }
            const float move_b = sqrt(lr_dot3(along_b, along_b));
            if (isnan(move_b) || move_b > move_q) continue;
            const float3 point = base + along_b;
            if (any_within(g, point, rule->separation)) continue;
            if (!insert_point(g, point, normal, true, direction, block, overflow)) return false;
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

/* One colour pass: work-item k visits cell colour_cells[colour_offset + k] (the arguments as in
 * kernels/interior_upsampling.cl). */
__kernel void boundary_upsampling(LR_COLOUR_PASS_ARGUMENTS, float radius, float radius_max,
                                  float cos_half_angle, float inv_sigma_f_sq, float inv_g_scale,
                                  int cap) {
    const int k = (int)get_global_id(0);
    if (k >= colour_count) return;
    LR_COLOUR_PASS_GRID(g, k);
    LineRule rule;
    rule.radius = radius;
    /* inclusive with slack, as the interior pass */
    rule.reach = radius * sqrt(1.0f + 1e-5f);
    rule.radius_max = radius_max;
    rule.cos_half_angle = cos_half_angle;
    rule.coincident = 1e-6f * radius;
    rule.separation = 0.5f * radius;
    rule.inv_sigma_f_sq = inv_sigma_f_sq;
    rule.inv_g_scale = inv_g_scale;
    rule.cap = cap;
    int4 counts = (int4)(0);
    for (int s = g.start[g.cell]; s < g.start[g.cell] + g.count[g.cell]; ++s) {
        if (flags[s] != LR_SLOT_VISIT) continue;
        flags[s] = LR_SLOT_VISIT | LR_SLOT_VISITED;
        if (!fill_line_point(&g, &rule, s, status, &counts)) break;
    }
    add_counts(&g, counters, status, counts);
}
