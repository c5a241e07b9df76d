/* algorithm.md 3.1 on the device: interior gap filling in colour passes (kernels/colour_pass.clh
 * has the schedule and the slot grid). A visit is the serial one (SurfaceGapFiller::fill of the
 * reference): while the largest untried angular gap of N_gamma(p) exceeds theta_c, the nearest
 * end point in the shell (gamma, gamma_max] inside the gap whose base point and projected point
 * keep the minimum separation gives one point, placed by the bilateral projector choosing
 * between n_p and n_q. */
#include "surface_fill.clh"

/* One colour pass: work-item k visits cell colour_cells[colour_offset + k]. counters: 4 per cell
 * (visited, inserted, capped, skipped gaps), added to; status[0]: overflow bits, status[1]: points
 * inserted by every pass so far. */
__kernel void interior_upsampling(LR_COLOUR_PASS_ARGUMENTS, float radius, float radius_max,
                                  float theta_c, float theta_min, float min_separation,
                                  float separation_height, float projector_radius,
                                  float inv_sigma_f_sq, float inv_g_scale, int cap) {
    const int k = (int)get_global_id(0);
    if (k >= colour_count) return;
    LR_COLOUR_PASS_GRID(g, k);
    const Rule rule =
        make_surface_rule(radius, radius_max, theta_c, theta_min, min_separation, separation_height,
                          projector_radius, inv_sigma_f_sq, inv_g_scale, cap);
    int4 counts = (int4)(0);
    /* What lands in the cell from here on waits for the next sweep (take_visit). */
    const int end = g.start[g.cell] + g.count[g.cell];
    for (int s = g.start[g.cell]; s < end; ++s) {
        if (!take_visit(&g, s)) continue;
        if (!fill_point(&g, &rule, s, 0, 0, status, &counts)) break;
    }
    add_counts(&g, counters, status, counts);
}
