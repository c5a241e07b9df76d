/* interior_follow: the interior follow-up (algorithm.md 2.6, D8, gather form).
 *
 * Interior point q scans CSR row q (the boundary points near q, sorted by distance) and takes
 * the first b with |q - b| < |v_b| and <v_b, q - b> > 0, where v_b is b's move in the boundary
 * position pass; both tests use the positions before that pass. The kernel writes the chosen
 * b (or -1) and the host adds v_b to the double position, so the rule is order-free.
 *
 * NDRange: 1D, one work-item per point; global size >= count, extra work-items return.
 * Buffers (stride >= count, see common.clh):
 *   before float[6 * stride] hi/lo positions before the pass, metres
 *   boundary_moves float[3 * stride] v_b, metres (0 for interior points)
 *   offsets int[count + 1], indices int[offsets[count]]: CSR rows (empty for boundary points)
 *   chosen int[count] output: the pushing boundary point, or -1
 */
#include "common.clh"

__kernel void interior_follow(__global const float* before, const int stride, const int count,
                              __global const float* boundary_moves, __global const int* offsets,
                              __global const int* indices, __global int* chosen) {
    const int q = (int)get_global_id(0);
    if (q >= count) return;
    int pushed_by = -1;
    for (int k = offsets[q]; k < offsets[q + 1]; ++k) {
        const int b = indices[k];
        const float3 v = lr_load3(boundary_moves, stride, b);
        const float3 offset = -lr_offset(before, stride, q, b); /* q - b */
        if (lr_dot3(offset, offset) < lr_dot3(v, v) && lr_dot3(v, offset) > 0.0f) {
            pushed_by = b;
            break;
        }
    }
    chosen[q] = pushed_by;
}
