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
    /* The line test reads no planes: no model radius, no flatness. */
    const Detector det = make_detector(detect_radius, radius_max, 0.0f, cos_sigma_g, theta_c);
    const LineRule rule =
        make_line_rule(radius, radius_max, cos_half_angle, inv_sigma_f_sq, inv_g_scale, cap);
    int4 counts = (int4)(0);
    int inserted[2];
    /* What lands in the cell from here on waits for the next sweep (take_visit). */
    const int end = g.start[g.cell] + g.count[g.cell];
    for (int s = g.start[g.cell]; s < end; ++s) {
        if (!take_visit(&g, s)) continue;
        const int before = counts.y;
        if (!fill_line_point(&g, &rule, s, LR_ON_LINE_MEMBER, 0u, inserted, status, &counts)) {
            break;
        }
        if (!join_chain(&g, &det, inserted, counts.y - before, roots[s], true, status, roots)) {
            break;
        }
    }
    add_counts(&g, counters, status, counts);
}
