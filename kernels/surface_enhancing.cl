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
    const Detector det = make_detector(detect_radius, model_radius, flatness, cos_sigma_g, theta_c);
    const Rule rule = make_surface_rule(radius, model_radius, theta_c, theta_min, min_separation,
                                        0.0f, model_radius, inv_sigma_f_sq, inv_g_scale, cap);
    int4 counts = (int4)(0);
    int inserted[LR_MAX_INSERTED];
    SurfaceModel model;
    /* What lands in the cell from here on waits for the next sweep (take_visit). */
    const int end = g.start[g.cell] + g.count[g.cell];
    for (int s = g.start[g.cell]; s < end; ++s) {
        if (!take_visit(&g, s)) continue;
        const int feature = near_surface_feature(&g, &det, s, &model);
        if (feature < 0) {
            atomic_or(status, LR_OVERFLOW_PRIVATE);
            break;
        }
        if (feature == 0) continue;
        const int before = counts.y;
        if (!fill_point(&g, &rule, s, &model, inserted, status, &counts)) break;
        if (!join_chain(&g, &det, inserted, counts.y - before, roots[s], false, status, roots)) {
            break;
        }
    }
    add_counts(&g, counters, status, counts);
}
