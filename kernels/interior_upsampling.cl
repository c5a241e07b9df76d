/* algorithm.md 3.1 on the device: interior gap filling in colour passes (kernels/colour_pass.clh
 * has the schedule and the slot grid). A visit is the serial one (SurfaceGapFiller::fill of the
 * reference): while the largest untried angular gap of N_gamma(p) exceeds theta_c, the nearest
 * end point in the shell (gamma, gamma_max] inside the gap whose base point and projected point
 * keep the minimum separation gives one point, placed by the bilateral projector choosing
 * between n_p and n_q. */
#include "colour_pass.clh"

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
            if (!insert_point(g, point, normal, false, normal, 0, overflow)) return false;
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
__kernel void interior_upsampling(LR_COLOUR_PASS_ARGUMENTS, float radius, float radius_max,
                                  float theta_c, float theta_min, float min_separation,
                                  float inv_sigma_f_sq, float inv_g_scale, int cap) {
    const int k = (int)get_global_id(0);
    if (k >= colour_count) return;
    LR_COLOUR_PASS_GRID(g, k);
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
    add_counts(&g, counters, status, counts);
}
