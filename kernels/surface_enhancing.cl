/* algorithm.md 3.3 on the device, interior filling, in colour passes (kernels/colour_pass.clh):
 * each queued point (a surface feature point, or a point a chain added) is tested again when
 * its turn comes and, if its neighbourhood still shows the feature, filled at gamma_e with its
 * insertions placed on its own fitted plane (the reference's ModelGapFiller). An inserted point
 * joins the queue, with the chain's root, when it lies within gamma of the root and passes the
 * same test. */
#include "feature_detector.clh"
#include "surface_fill.clh"

__kernel void surface_enhancing(LR_COLOUR_PASS_ARGUMENTS, float detect_radius, float model_radius,
                                float flatness, float cos_sigma_g, float theta_c, float radius,
                                float theta_min, float min_separation, float inv_sigma_f_sq,
                                float inv_g_scale, int cap) {
    const int k = (int)get_global_id(0);
    if (k >= colour_count) return;
    LR_COLOUR_PASS_GRID(g, k);
    Detector det;
    det.radius = detect_radius;
    det.model_radius = model_radius;
    det.flatness = flatness;
    det.cos_sigma_g = cos_sigma_g;
    det.theta_c = theta_c;
    det.coincident_sq = (1e-6f * detect_radius) * (1e-6f * detect_radius);
    Rule rule;
    rule.radius = radius;
    rule.radius_sq = radius * radius * (1.0f + 1e-5f);
    rule.radius_max = model_radius;
    rule.theta_c = theta_c;
    rule.theta_min = theta_min;
    rule.min_separation = min_separation;
    rule.coincident_sq = (1e-6f * radius) * (1e-6f * radius);
    rule.inv_sigma_f_sq = inv_sigma_f_sq;
    rule.inv_g_scale = inv_g_scale;
    rule.cap = cap;
    const float reach_sq = detect_radius * detect_radius;
    int4 counts = (int4)(0);
    int inserted[LR_MAX_INSERTED];
    SurfaceModel model, test_model;
    for (int s = g.start[g.cell]; s < g.start[g.cell] + g.count[g.cell]; ++s) {
        if (!take_visit(&g, s)) continue;
        const int feature = near_surface_feature(&g, &det, s, &model);
        if (feature < 0) {
            atomic_or(status, LR_OVERFLOW_PRIVATE);
            break;
        }
        if (feature == 0) continue;
        const int before = counts.y;
        if (!fill_point(&g, &rule, s, &model, inserted, status, &counts)) break;
        const int root = roots[s];
        const float3 root_position = slot_position(&g, root);
        bool stopped = false;
        for (int i = 0; i < counts.y - before && !stopped; ++i) {
            const int slot = inserted[i];
            if (!(distance_sq(slot_position(&g, slot), root_position) <= reach_sq)) continue;
            const int joins = near_surface_feature(&g, &det, slot, &test_model);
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
