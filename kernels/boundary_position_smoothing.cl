/* boundary_smoothing: one Jacobi pass of boundary position smoothing (algorithm.md 2.5).
 *
 * The prediction from b_i is the projection of b onto a boundary line through b_i, split in two:
 * x-y part over the xy rows (N^B_r(b), including b): the projection of xy(b) onto the 2D line
 * through xy(b_i) along the bisector of t_b and t_i (t = normalise(xy(d))), b itself where that
 * bisector vanishes, weighted by f(x-y distance) g(1 - |<t_b, t_i>|); z part over the block rows
 * (N^Bs_r(b)): z of the projection of b onto the 3D line through b_i along the bisector of d_b
 * and d_i, weighted by f(|z_i - z_b|) g(1 - |<d_b, d_i>|). The bisector of sign-free directions
 * a, b is normalise(a + b), or normalise(a - b) when <a, b> < 0 (docs/decisions.md: the line
 * along d_i alone passes outside a curved boundary and pushes it outwards). A part whose weights
 * vanish predicts b's own coordinate. The move is restricted to u = normalise(n_b x d_b): m =
 * <target - b, u> u. Predictions are summed as offsets from b, so no absolute coordinate enters a
 * float sum. The kernel writes m and the host adds it to the double position. Points with an empty
 * xy row do not move.
 *
 * NDRange: 1D, one work-item per point; global size >= count, extra work-items return.
 * Buffers (stride >= count, see common.clh):
 *   positions float[6 * stride] hi/lo positions, metres; normals, directions float[3 * stride]
 *   xy_offsets int[count + 1], xy_indices: N^B_r rows; block_offsets, block_indices: N^Bs_r rows
 *   moves float[3 * stride] output displacement m, metres
 * Scalars: inv_sigma_f_sq = 1 / sigma_f^2 (1/m^2), inv_g_scale = 1 / (1 - cos sigma_g).
 */
#include "common.clh"

float2 bisector2(float2 a, float2 b) {
    return lr_normalise2_or_zero(lr_dot2(a, b) < 0.0f ? a - b : a + b);
}

float3 bisector3(float3 a, float3 b) {
    return lr_normalise3_or_zero(lr_dot3(a, b) < 0.0f ? a - b : a + b);
}

__kernel void boundary_position_smoothing(
    __global const float* positions, const int stride, const int count,
    __global const float* normals, __global const float* directions, __global const int* xy_offsets,
    __global const int* xy_indices, __global const int* block_offsets,
    __global const int* block_indices, const float inv_sigma_f_sq, const float inv_g_scale,
    __global float* moves) {
    const int b = (int)get_global_id(0);
    if (b >= count) return;
    if (xy_offsets[b + 1] == xy_offsets[b]) {
        lr_store3(moves, stride, b, (float3)(0.0f));
        return;
    }
    const float3 d_b = lr_load3(directions, stride, b);
    const float2 t_b = lr_normalise2_or_zero(d_b.xy);

    /* Offsets from b: the prediction xy(b_i) + <xy(b) - xy(b_i), l> l minus xy(b). */
    float2 xy_sum = (float2)(0.0f);
    float xy_weight = 0.0f;
    for (int k = xy_offsets[b]; k < xy_offsets[b + 1]; ++k) {
        const int i = xy_indices[k];
        const float2 t_i = lr_normalise2_or_zero(lr_load3(directions, stride, i).xy);
        const float2 e = lr_offset(positions, stride, b, i).xy; /* xy(b_i) - xy(b) */
        const float2 l = bisector2(t_b, t_i);
        const float2 prediction = lr_dot2(l, l) > 0.0f ? e - lr_dot2(e, l) * l : (float2)(0.0f);
        const float w = lr_bilateral_weight(lr_dot2(e, e), inv_sigma_f_sq,
                                            1.0f - fabs(lr_dot2(t_b, t_i)), inv_g_scale);
        xy_sum += w * prediction;
        xy_weight += w;
    }

    /* z of b_i + <b - b_i, l> l, minus z(b). */
    float z_sum = 0.0f;
    float z_weight = 0.0f;
    for (int k = block_offsets[b]; k < block_offsets[b + 1]; ++k) {
        const int i = block_indices[k];
        const float3 d_i = lr_load3(directions, stride, i);
        const float3 e = lr_offset(positions, stride, b, i); /* b_i - b */
        const float w = lr_bilateral_weight(e.z * e.z, inv_sigma_f_sq,
                                            1.0f - fabs(lr_dot3(d_b, d_i)), inv_g_scale);
        const float3 l = bisector3(d_b, d_i);
        z_sum += w * (e.z - lr_dot3(e, l) * l.z);
        z_weight += w;
    }

    const float3 target = (float3)(xy_weight > 0.0f ? xy_sum / xy_weight : (float2)(0.0f),
                                   z_weight > 0.0f ? z_sum / z_weight : 0.0f);
    const float3 u = lr_normalise3_or_zero(lr_cross3(lr_load3(normals, stride, b), d_b));
    lr_store3(moves, stride, b, lr_dot3(target, u) * u);
}
