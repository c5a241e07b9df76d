/* normals: PCA plane of every point, the first pass of the normal estimation (algorithm.md D3).
 *
 * Point i's neighbourhood is i itself and CSR row i (which excludes i). The covariance of the
 * neighbourhood about its centroid is diagonalised in-kernel (eigen3.clh); the plane normal is
 * the unit eigenvector of the smallest eigenvalue, oriented n_z >= 0, and a horizontal normal
 * gets its first non-zero x-y component positive. Degenerate neighbourhoods: a single location
 * gives (0, 0, 1); collinear points (middle eigenvalue <= kLineRatio * largest, the float
 * resolution of the covariance) give the unit vector perpendicular to the line closest to +z.
 * The plane's residual is the smallest eigenvalue (mean squared distance to the plane, >= 0).
 * best_plane.cl then gives each point the best fitting plane of itself or a neighbour.
 *
 * NDRange: 1D, one work-item per point; global size >= count, extra work-items return.
 * Buffers (stride >= count, see common.clh):
 *   positions  float[6 * stride]   hi/lo position field, metres, local frame
 *   offsets    int[count + 1]      CSR row starts into indices
 *   indices    int[offsets[count]] neighbour ids
 *   normals    float[3 * stride]   output plane normals, unit length
 *   centroids  float[3 * stride]   output plane centroid minus the point, metres
 *   residuals  float[count]        output smallest eigenvalue, square metres
 */
#include "eigen3.clh"

#define kLineRatio 1e-6f

/* The unit vector perpendicular to direction d closest to +z (+x when d is vertical). */
float3 perpendicular_towards_up(float3 d) {
    float3 n = (float3)(0.0f, 0.0f, 1.0f) - d.z * d;
    if (sqrt(lr_dot3(n, n)) < 1e-4f) n = (float3)(1.0f, 0.0f, 0.0f) - d.x * d;
    return lr_normalise3_or_zero(n);
}

float3 orient_up(float3 n) {
    const bool flip = n.z < 0.0f || (n.z == 0.0f && (n.x < 0.0f || (n.x == 0.0f && n.y < 0.0f)));
    return flip ? -n : n;
}

__kernel void normal_estimation(__global const float* positions, const int stride, const int count,
                                __global const int* offsets, __global const int* indices,
                                __global float* normals_out, __global float* centroids,
                                __global float* residuals) {
    const int i = (int)get_global_id(0);
    if (i >= count) return;
    const int begin = offsets[i];
    const int end = offsets[i + 1];
    float a[9];
    const float3 mean = lr_row_covariance(positions, stride, i, indices, begin, end, true, a);

    float v[9];
    lr_eigen_symmetric3(a, v);
    int order[3];
    lr_eigen_order(a, order);
    const int smallest = order[0], middle = order[1], largest = order[2];
    float3 n;
    if (!(a[4 * largest] > 1e-30f)) {
        n = (float3)(0.0f, 0.0f, 1.0f);
    } else if (a[4 * middle] <= kLineRatio * a[4 * largest]) {
        n = perpendicular_towards_up(lr_normalise3_or_zero(lr_eigen_vector(v, largest)));
    } else {
        n = orient_up(lr_normalise3_or_zero(lr_eigen_vector(v, smallest)));
    }
    lr_store3(normals_out, stride, i, n);
    lr_store3(centroids, stride, i, mean);
    residuals[i] = fmax(a[4 * smallest], 0.0f);
}
