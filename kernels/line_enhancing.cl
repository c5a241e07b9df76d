/* algorithm.md 3.3 on the device, boundary filling, in colour passes (kernels/colour_pass.clh):
 * every queued boundary feature point (and what its chain adds) is filled along its line at
 * gamma_e as in boundary gap filling (kernels/line_fill.clh); its points are members of the
 * boundary neighbourhoods without a boundary label. An inserted point joins the queue, with the
 * chain's root, when it lies within gamma of the root and passes the line test. */
#include "feature_detector.clh"

__kernel void line_enhancing(LR_COLOUR_PASS_ARGUMENTS, float detect_radius, float cos_sigma_g,
                             float theta_c, float radius, float radius_max, float cos_half_angle,
                             float inv_sigma_f_sq, float inv_g_scale, int cap) {
    const int k = (int)get_global_id(0);
    if (k >= colour_count) return;
    LR_COLOUR_PASS_GRID(g, k);
    Detector det;
    det.radius = detect_radius;
    det.model_radius = radius_max;
    det.flatness = 0.0f;
    det.cos_sigma_g = cos_sigma_g;
    det.theta_c = theta_c;
    det.coincident_sq = (1e-6f * detect_radius) * (1e-6f * detect_radius);
    LineRule rule;
    rule.radius = radius;
    rule.reach = radius * sqrt(1.0f + 1e-5f);
    rule.radius_max = radius_max;
    rule.cos_half_angle = cos_half_angle;
    rule.coincident = 1e-6f * radius;
    rule.separation = 0.5f * radius;
    rule.inv_sigma_f_sq = inv_sigma_f_sq;
    rule.inv_g_scale = inv_g_scale;
    rule.cap = cap;
    const float reach_sq = detect_radius * detect_radius;
    int4 counts = (int4)(0);
    int inserted[2];
    for (int s = g.start[g.cell]; s < g.start[g.cell] + g.count[g.cell]; ++s) {
        if (!take_visit(&g, s)) continue;
        const int before = counts.y;
        if (!fill_line_point(&g, &rule, s, LR_ON_LINE_MEMBER, 0u, inserted, status, &counts)) {
            break;
        }
        const int root = roots[s];
        const float3 root_position = slot_position(&g, root);
        bool stopped = false;
        for (int i = 0; i < counts.y - before && !stopped; ++i) {
            const int slot = inserted[i];
            if (!(distance_sq(slot_position(&g, slot), root_position) <= reach_sq)) continue;
            const int joins = near_line_feature(&g, &det, slot);
            if (joins < 0) {
                atomic_or(status, LR_OVERFLOW_PRIVATE);
                stopped = true;
            } else if (joins > 0) {
                flags[slot] |= LR_SLOT_VISIT;
                roots[slot] = root;
            }
        }
        if (stopped) break;
    }
    add_counts(&g, counters, status, counts);
}
