/* algorithm.md 3.2 on the device: boundary gap filling in colour passes (kernels/colour_pass.clh
 * has the schedule and the slot grid). A visit is the serial one (LineGapFiller::fill of the
 * reference): each side +d_b, -d_b of a boundary point b with no same-block boundary point on it
 * (within theta_c / 2 of the direction) at most gamma along d_b gets one point from the nearest
 * same-block boundary point on that side farther than gamma along d_b: the base point on the
 * segment, min(t / 2, gamma) from b along d_b, moved onto the bilaterally averaged boundary line,
 * choosing between d_b and d_q; it is kept when no point lies within gamma / 2 of it. */
#include "line_fill.clh"

/* One colour pass: work-item k visits cell colour_cells[colour_offset + k] (the arguments as in
 * kernels/interior_upsampling.cl). */
__kernel void boundary_upsampling(LR_COLOUR_PASS_ARGUMENTS, float radius, float radius_max,
                                  float cos_half_angle, float inv_sigma_f_sq, float inv_g_scale,
                                  int cap) {
    const int k = (int)get_global_id(0);
    if (k >= colour_count) return;
    LR_COLOUR_PASS_GRID(g, k);
    const LineRule rule =
        make_line_rule(radius, radius_max, cos_half_angle, inv_sigma_f_sq, inv_g_scale, cap);
    int4 counts = (int4)(0);
    /* What lands in the cell from here on waits for the next sweep (take_visit). */
    const int end = g.start[g.cell] + g.count[g.cell];
    for (int s = g.start[g.cell]; s < end; ++s) {
        if (!take_visit(&g, s)) continue;
        if (!fill_line_point(&g, &rule, s, LR_ON_LINE_MEMBER | LR_ON_LINE_LABEL, LR_SLOT_VISIT, 0,
                             status, &counts)) {
            break;
        }
    }
    add_counts(&g, counters, status, counts);
}
