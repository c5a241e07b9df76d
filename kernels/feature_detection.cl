/* algorithm.md 3.3 on the device, first part: which points are next to a feature, all found
 * before anything is inserted (the reference's detection loop). One work-item a cell, every
 * cell in one launch (nothing is written but the points' own flags): a boundary point that
 * passes the line test gets LR_SLOT_LINE_FEATURE, an interior point that passes the surface test
 * LR_SLOT_SURFACE_FEATURE and LR_SLOT_VISIT (the surface pass's queue), its own slot as the
 * root of its chain. */
#include "feature_detector.clh"

__kernel void feature_detection(LR_COLOUR_PASS_ARGUMENTS, float radius, float model_radius,
                                float flatness, float cos_sigma_g, float theta_c) {
    const int k = (int)get_global_id(0);
    if (k >= colour_count) return;
    LR_COLOUR_PASS_GRID(g, k);
    const Detector det = make_detector(radius, model_radius, flatness, cos_sigma_g, theta_c);
    SurfaceModel model;
    const int end = g.start[g.cell] + g.count[g.cell];
    for (int s = g.start[g.cell]; s < end; ++s) {
        const bool line = has_boundary_label(&g, s);
        const int found =
            line ? near_line_feature(&g, &det, s) : near_surface_feature(&g, &det, s, &model);
        if (found < 0) {
            atomic_or(status, LR_OVERFLOW_PRIVATE);
            return;
        }
        if (found == 0) continue;
        flags[s] |= line ? LR_SLOT_LINE_FEATURE : (LR_SLOT_SURFACE_FEATURE | LR_SLOT_VISIT);
        roots[s] = s;
    }
}
