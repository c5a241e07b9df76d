/* boundary: boundary detection by the largest angular gap (algorithm.md section 1, D5), with the
 * robust centroid test of docs/decisions.md.
 *
 * For point p: candidates are CSR row i, sorted by distance, excluding p; the first
 * radius_counts[i] lie within r (decided by the host in double). A candidate is kept unless
 * both |z_j - z_p| > h and |<p_j - p, n_p>| > h (its height above p's tangent plane: steep
 * planes keep their neighbours, noisy normals on flat roofs too) or it coincides with p in the
 * tangent plane (|q|^2 <= coincident_sq). The neighbourhood is the kept candidates within r, or
 * the min_neighbours first kept ones, whichever are more (one pass over the row, stopping as soon
 * as that is decided). Projections q = (<d, u>, <d, v>) use the tangent frame of algorithm.md
 * section 1 (u = the x-axis projected onto the plane, the y-axis where |n_x| > 0.9; v = n x u).
 * Outputs per point: the largest circular gap between the sorted angles atan2(q) (2 pi with fewer
 * than 2 neighbours), the centroid offset |sum q| / sum |q| (0 without neighbours), the kept
 * neighbourhood size, and the flag: boundary when that size < 3 or (gap > theta_c and, if
 * centroid_threshold > 0, offset > centroid_threshold). Gaps within LR_GAP_TIE_MARGIN above theta_c
 * count as ties (shared_types.h), so exact-arithmetic ties of regular grids do not flip on float
 * rounding.
 *
 * Private memory: up to LR_BOUNDARY_SORT_CAP angles are kept in a private array and their largest
 * gap found by buckets in linear time (largest_gap_of; an insertion sort took half the kernel);
 * with more neighbours an exact O(k^2) successor search recomputes angles and stores none.
 *
 * NDRange: 1D, one work-item per point; global size >= count, extra work-items return.
 * Buffers (stride >= count, see common.clh):
 *   positions float[6 * stride] hi/lo positions; normals float[3 * stride] unit normals
 *   offsets int[count + 1], indices int[offsets[count]]: CSR candidate rows
 *   radius_counts int[count]; flags uchar[count]; gaps, centroid_offsets float[count];
 *   kept_counts int[count]
 */
#include "common.clh"
#include "largest_gap.clh"

typedef struct {
    float3 n, u, v;
    float h, coincident_sq;
} Frame;

/* Projection of candidate k onto p's tangent plane; false if the candidate is dropped. */
bool project(__global const float* positions, int stride, int i, int j, Frame f, float2* q) {
    const float3 d = lr_offset(positions, stride, i, j);
    /* within h in z or above p's tangent plane */
    if (fabs(d.z) > f.h && fabs(lr_dot3(d, f.n)) > f.h) return false;
    *q = (float2)(lr_dot3(d, f.u), lr_dot3(d, f.v));
    return lr_dot2(*q, *q) > f.coincident_sq;
}

/* Exact largest gap without storage: each angle's circular successor by a full scan. */
float largest_gap_unsorted(__global const float* positions, int stride, int i,
                           __global const int* row, int row_length, int used, Frame f) {
    float gap = 0.0f;
    float2 qa, qb;
    for (int a = 0, ka = 0; ka < used; ++a) {
        if (!project(positions, stride, i, row[a], f, &qa)) continue;
        const float angle_a = lr_atan2(qa.y, qa.x);
        float successor = LR_TWO_PI;
        for (int b = 0, kb = 0; kb < used && b < row_length; ++b) {
            if (!project(positions, stride, i, row[b], f, &qb)) continue;
            if (kb++ == ka) continue;
            float diff = lr_atan2(qb.y, qb.x) - angle_a;
            if (diff <= 0.0f) diff += LR_TWO_PI;
            successor = fmin(successor, diff);
        }
        gap = fmax(gap, successor);
        ++ka;
    }
    return gap;
}

__kernel void boundary_detection(__global const float* positions, const int stride, const int count,
                                 __global const float* normals, __global const int* offsets,
                                 __global const int* indices, __global const int* radius_counts,
                                 const float height_tolerance, const float coincident_sq,
                                 const int min_neighbours, const float theta_c,
                                 const float centroid_threshold, __global uchar* flags,
                                 __global float* gaps, __global float* centroid_offsets,
                                 __global int* kept_counts) {
    const int i = (int)get_global_id(0);
    if (i >= count) return;
    const float3 n = lr_load3(normals, stride, i);
    const float3 axis = fabs(n.x) > 0.9f ? (float3)(0.0f, 1.0f, 0.0f) : (float3)(1.0f, 0.0f, 0.0f);
    Frame f;
    f.n = n;
    f.u = lr_normalise3_or_zero(axis - lr_dot3(axis, n) * n);
    f.v = lr_cross3(n, f.u);
    f.h = height_tolerance;
    f.coincident_sq = coincident_sq;
    __global const int* row = indices + offsets[i];
    const int row_length = offsets[i + 1] - offsets[i];

    /* The neighbourhood is the first `used` kept candidates, used = max(within, min(m, kept
     * overall)): one pass that stops once the radius prefix is done and m are kept finds it. */
    const int radius_count = radius_counts[i];
    /* The kept projections (y in `angles`, which become their angles below). */
    float qx[LR_BOUNDARY_SORT_CAP], angles[LR_BOUNDARY_SORT_CAP];
    float2 centroid = (float2)(0.0f);
    float distance_sum = 0.0f;
    float2 q;
    int used = 0;
    for (int k = 0; k < row_length && (k < radius_count || used < min_neighbours); ++k) {
        if (!project(positions, stride, i, row[k], f, &q)) continue;
        centroid += q;
        distance_sum += sqrt(lr_dot2(q, q));
        if (used < LR_BOUNDARY_SORT_CAP) {
            qx[used] = q.x;
            angles[used] = q.y;
        }
        ++used;
    }
    /* Their angles eight at a time (lr_atan2's floats); every kept projection lies off the
     * centre by the test project() made, so none becomes NaN. */
    const int stored = min(used, LR_BOUNDARY_SORT_CAP);
    lr_angles_in_place(qx, angles, stored, f.coincident_sq);
    float lowest = INFINITY, highest = -INFINITY;
    for (int k = 0; k < stored; ++k) {
        lowest = fmin(lowest, angles[k]);
        highest = fmax(highest, angles[k]);
    }

    float gap = LR_TWO_PI;
    if (used >= 2 && used <= LR_BOUNDARY_SORT_CAP) {
        float bucket_min[LR_BOUNDARY_SORT_CAP], bucket_max[LR_BOUNDARY_SORT_CAP];
        gap = largest_gap_of(angles, used, lowest, highest, bucket_min, bucket_max);
    } else if (used > LR_BOUNDARY_SORT_CAP) {
        gap = largest_gap_unsorted(positions, stride, i, row, row_length, used, f);
    }
    const float offset = used > 0 ? sqrt(lr_dot2(centroid, centroid)) / distance_sum : 0.0f;
    const bool gap_open = gap > theta_c + LR_GAP_TIE_MARGIN;
    const bool off_centre = centroid_threshold <= 0.0f || offset > centroid_threshold;
    flags[i] = (used < 3 || (gap_open && off_centre)) ? (uchar)LR_FLAG_BOUNDARY : (uchar)0;
    gaps[i] = gap;
    centroid_offsets[i] = offset;
    kept_counts[i] = used;
}
