/* Biot-Savart kernels and a dense LU solve for aerolang.sim (built by aero_ckernel.py through
   cffi; the same formulas as sim/biot_savart.py, which the tests compare against). */
#include <math.h>
#include <stdlib.h>
#include "aero_kernels.h"

#define INV_4PI 0.07957747154594767
#define TINY 1.0e-30

/* Velocity at p of the unit segment sa -> sb with the Scully core (core2 = r_c^2), added to o. */
static void segment(double px, double py, double pz, const double *sa, const double *sb,
                    double core2, double sign_y, double *o)
{
    const double r1x = px - sa[0], r1y = py - sa[1], r1z = pz - sa[2];
    const double r2x = px - sb[0], r2y = py - sb[1], r2z = pz - sb[2];
    const double r0x = sb[0] - sa[0], r0y = sb[1] - sa[1], r0z = sb[2] - sa[2];
    const double cx = r1y * r2z - r1z * r2y;
    const double cy = r1z * r2x - r1x * r2z;
    const double cz = r1x * r2y - r1y * r2x;
    const double inv1 = 1.0 / (sqrt(r1x * r1x + r1y * r1y + r1z * r1z) + TINY);
    const double inv2 = 1.0 / (sqrt(r2x * r2x + r2y * r2y + r2z * r2z) + TINY);
    const double along = (r0x * r1x + r0y * r1y + r0z * r1z) * inv1
                       - (r0x * r2x + r0y * r2y + r0z * r2z) * inv2;
    const double denom = cx * cx + cy * cy + cz * cz + core2 * (r0x * r0x + r0y * r0y + r0z * r0z);
    const double scale = INV_4PI * along / (denom + TINY);
    o[0] += cx * scale;
    o[1] += sign_y * cy * scale;
    o[2] += cz * scale;
}

/* Line from sa to infinity along the unit vector d, added to o. */
static void semi_infinite(double px, double py, double pz, const double *sa, const double *d,
                          double core2, double sign_y, double *o)
{
    const double rx = px - sa[0], ry = py - sa[1], rz = pz - sa[2];
    const double cx = d[1] * rz - d[2] * ry;
    const double cy = d[2] * rx - d[0] * rz;
    const double cz = d[0] * ry - d[1] * rx;
    const double norm = sqrt(rx * rx + ry * ry + rz * rz) + TINY;
    const double scale = INV_4PI * (1.0 + (d[0] * rx + d[1] * ry + d[2] * rz) / norm)
                       / (cx * cx + cy * cy + cz * cz + core2 + TINY);
    o[0] += cx * scale;
    o[1] += sign_y * cy * scale;
    o[2] += cz * scale;
}

/* out[(p * n_segments + s) * 3 + k]; with mirror, the field of the image wing M u(M p) is added. */
void bs_segments(int n_points, const double *points, int n_segments, const double *a,
                 const double *b, double core2, int mirror, double *out)
{
    for (int p = 0; p < n_points; ++p) {
        const double px = points[3 * p], py = points[3 * p + 1], pz = points[3 * p + 2];
        double *o = out + (long)p * n_segments * 3;
        for (int s = 0; s < n_segments; ++s) {
            o[3 * s] = 0.0; o[3 * s + 1] = 0.0; o[3 * s + 2] = 0.0;
            segment(px, py, pz, a + 3 * s, b + 3 * s, core2, 1.0, o + 3 * s);
            if (mirror) segment(px, -py, pz, a + 3 * s, b + 3 * s, core2, -1.0, o + 3 * s);
        }
    }
}

void bs_semi_infinite(int n_points, const double *points, int n_segments, const double *a,
                      const double *direction, double core2, int mirror, double *out)
{
    for (int p = 0; p < n_points; ++p) {
        const double px = points[3 * p], py = points[3 * p + 1], pz = points[3 * p + 2];
        double *o = out + (long)p * n_segments * 3;
        for (int s = 0; s < n_segments; ++s) {
            o[3 * s] = 0.0; o[3 * s + 1] = 0.0; o[3 * s + 2] = 0.0;
            semi_infinite(px, py, pz, a + 3 * s, direction, core2, 1.0, o + 3 * s);
            if (mirror) semi_infinite(px, -py, pz, a + 3 * s, direction, core2, -1.0, o + 3 * s);
        }
    }
}

/* Distances from the point to every ring node, and their inverse lengths, shared by the (up to
   four) edges that meet at a node: a third of the square roots and divisions per edge. */
static void node_distances(double px, double py, double pz, int n_nodes, const double *restrict rings,
                           double *restrict rx, double *restrict ry, double *restrict rz,
                           double *restrict inv)
{
#pragma omp simd
    for (int k = 0; k < n_nodes; ++k) {
        rx[k] = px - rings[3 * k]; ry[k] = py - rings[3 * k + 1]; rz[k] = pz - rings[3 * k + 2];
        inv[k] = 1.0 / (sqrt(rx[k] * rx[k] + ry[k] * ry[k] + rz[k] * rz[k]) + TINY);
    }
}

/* Unit-strength velocities of the n edges a[j] -> b[j] of one grid line (contiguous node runs;
   b = a + step in node index), from node_distances; u* receive the components. */
static void line_edges(int n, const double *restrict ax, const double *restrict ay,
                       const double *restrict az, const double *restrict ai, const double *restrict bx,
                       const double *restrict by, const double *restrict bz, const double *restrict bi,
                       double core2, double *restrict ux, double *restrict uy, double *restrict uz)
{
#pragma omp simd
    for (int j = 0; j < n; ++j) {
        const double r0x = ax[j] - bx[j], r0y = ay[j] - by[j], r0z = az[j] - bz[j];
        const double cx = ay[j] * bz[j] - az[j] * by[j];
        const double cy = az[j] * bx[j] - ax[j] * bz[j];
        const double cz = ax[j] * by[j] - ay[j] * bx[j];
        const double along = (r0x * ax[j] + r0y * ay[j] + r0z * az[j]) * ai[j]
                           - (r0x * bx[j] + r0y * by[j] + r0z * bz[j]) * bi[j];
        const double scale = INV_4PI * along
            / (cx * cx + cy * cy + cz * cz + core2 * (r0x * r0x + r0y * r0y + r0z * r0z) + TINY);
        ux[j] = cx * scale; uy[j] = cy * scale; uz[j] = cz * scale;
    }
}

/* Ring grid: corners rings[(i * (n_cols + 1) + j) * 3], rings (i, j) for i < n_rows, j < n_cols.
   out[(p * n_rows * n_cols + ring) * 3 + k]: velocity of each unit ring at each point, assembled
   as ring(i, j) = S[i, j] - S[i+1, j] + C[i, j+1] - C[i, j] from edges evaluated once. With
   steady_wake the last row's rear edges are dropped and lines to infinity along direction leave
   the last ring-node row. */
void bs_ring_lattice(int n_points, const double *points, int n_rows, int n_cols, const double *rings,
                     int steady_wake, const double *direction, double core2, int mirror, double *out)
{
    const int nodes = n_cols + 1, n_nodes = (n_rows + 1) * nodes, n_rings = n_rows * n_cols;
    const int span_rows = steady_wake ? n_rows : n_rows + 1;
    const int n_span = span_rows * n_cols, n_edges = n_span + n_rows * nodes;
    double *buffer = (double *)malloc(sizeof(double) * ((size_t)4 * n_nodes + 3 * (size_t)n_edges));
    if (buffer == NULL) return;
    double *rx = buffer, *ry = rx + n_nodes, *rz = ry + n_nodes, *inv = rz + n_nodes;
    double *ux = inv + n_nodes, *uy = ux + n_edges, *uz = uy + n_edges;
    for (int p = 0; p < n_points; ++p) {
        double *o = out + (long)p * n_rings * 3;
        for (int k = 0; k < n_rings * 3; ++k) o[k] = 0.0;
        for (int image = 0; image <= mirror; ++image) {
            const double sign = image ? -1.0 : 1.0;
            const double px = points[3 * p], py = sign * points[3 * p + 1], pz = points[3 * p + 2];
            node_distances(px, py, pz, n_nodes, rings, rx, ry, rz, inv);
            for (int i = 0; i < span_rows; ++i) {
                const int a = i * nodes, e = i * n_cols;
                line_edges(n_cols, rx + a, ry + a, rz + a, inv + a, rx + a + 1, ry + a + 1, rz + a + 1,
                           inv + a + 1, core2, ux + e, uy + e, uz + e);
            }
            for (int i = 0; i < n_rows; ++i) {
                const int a = i * nodes, b = a + nodes, e = n_span + i * nodes;
                line_edges(nodes, rx + a, ry + a, rz + a, inv + a, rx + b, ry + b, rz + b, inv + b,
                           core2, ux + e, uy + e, uz + e);
            }
            for (int i = 0; i < n_rows; ++i) {
                const int has_rear = i + 1 < span_rows;
                for (int j = 0; j < n_cols; ++j) {
                    const int front = i * n_cols + j, rear = front + n_cols;
                    const int left = n_span + i * nodes + j, right = left + 1;
                    double *r = o + 3 * (i * n_cols + j);
                    r[0] += ux[front] - (has_rear ? ux[rear] : 0.0) + ux[right] - ux[left];
                    r[1] += sign * (uy[front] - (has_rear ? uy[rear] : 0.0) + uy[right] - uy[left]);
                    r[2] += uz[front] - (has_rear ? uz[rear] : 0.0) + uz[right] - uz[left];
                }
            }
            if (steady_wake) {
                for (int j = 0; j <= n_cols; ++j) {
                    double v[3] = {0.0, 0.0, 0.0};
                    semi_infinite(px, py, pz, rings + 3 * (n_rows * nodes + j), direction, core2, sign, v);
                    if (j > 0) { double *r = o + 3 * ((n_rows - 1) * n_cols + j - 1);
                        r[0] += v[0]; r[1] += v[1]; r[2] += v[2]; }
                    if (j < n_cols) { double *r = o + 3 * ((n_rows - 1) * n_cols + j);
                        r[0] -= v[0]; r[1] -= v[1]; r[2] -= v[2]; }
                }
            }
        }
    }
    free(buffer);
}

/* Summed velocity out[p * 3 + k] of the ring grid with circulations gamma[i * n_cols + j]; each
   edge carries the difference of the two rings sharing it. Node distances are shared
   (node_distances) and the edges follow the grid's lines, so the loops run over contiguous memory;
   the sum is fused into the edge loop (no per-edge arrays). */
static void ring_field_point(double px, double py, double pz, int n_rows, int n_cols,
                             const double *restrict rings, const double *restrict g_span,
                             const double *restrict g_chord, double core2, double *restrict rx,
                             double *restrict ry, double *restrict rz, double *restrict inv, double *v)
{
    const int nodes = n_cols + 1;
    node_distances(px, py, pz, (n_rows + 1) * nodes, rings, rx, ry, rz, inv);
    double vx = 0.0, vy = 0.0, vz = 0.0;
    for (int e = 0; e < 2; ++e) {
        /* e = 0: spanwise edges a -> a + 1; e = 1: chordwise edges a -> a + nodes */
        const int rows = e == 0 ? n_rows + 1 : n_rows, cols = e == 0 ? n_cols : nodes;
        const int step = e == 0 ? 1 : nodes;
        const double *restrict g = e == 0 ? g_span : g_chord;
        for (int i = 0; i < rows; ++i) {
            const double *restrict ax = rx + i * nodes, *restrict ay = ry + i * nodes;
            const double *restrict az = rz + i * nodes, *restrict ai = inv + i * nodes;
            const double *restrict bx = ax + step, *restrict by = ay + step;
            const double *restrict bz = az + step, *restrict bi = ai + step;
            const double *restrict gi = g + i * cols;
#pragma omp simd reduction(+:vx, vy, vz)
            for (int j = 0; j < cols; ++j) {
                const double r0x = ax[j] - bx[j], r0y = ay[j] - by[j], r0z = az[j] - bz[j];
                const double cx = ay[j] * bz[j] - az[j] * by[j];
                const double cy = az[j] * bx[j] - ax[j] * bz[j];
                const double cz = ax[j] * by[j] - ay[j] * bx[j];
                const double along = (r0x * ax[j] + r0y * ay[j] + r0z * az[j]) * ai[j]
                                   - (r0x * bx[j] + r0y * by[j] + r0z * bz[j]) * bi[j];
                const double scale = gi[j] * INV_4PI * along
                    / (cx * cx + cy * cy + cz * cz + core2 * (r0x * r0x + r0y * r0y + r0z * r0z) + TINY);
                vx += cx * scale; vy += cy * scale; vz += cz * scale;
            }
        }
    }
    v[0] = vx; v[1] = vy; v[2] = vz;
}

void bs_ring_field(int n_points, const double *points, int n_rows, int n_cols, const double *rings,
                   const double *gamma, double core2, int mirror, double *out)
{
    const int nodes = n_cols + 1, n_nodes = (n_rows + 1) * nodes;
    const int n_span = (n_rows + 1) * n_cols, n_chord = n_rows * nodes;
    double *buffer = (double *)malloc(sizeof(double) * ((size_t)4 * n_nodes + n_span + n_chord));
    if (buffer == NULL) return;
    double *rx = buffer, *ry = rx + n_nodes, *rz = ry + n_nodes, *inv = rz + n_nodes;
    double *g_span = inv + n_nodes, *g_chord = g_span + n_span;
    for (int i = 0; i <= n_rows; ++i)
        for (int j = 0; j < n_cols; ++j)
            g_span[i * n_cols + j] = (i < n_rows ? gamma[i * n_cols + j] : 0.0)
                                   - (i > 0 ? gamma[(i - 1) * n_cols + j] : 0.0);
    for (int i = 0; i < n_rows; ++i)
        for (int j = 0; j <= n_cols; ++j)
            g_chord[i * nodes + j] = (j > 0 ? gamma[i * n_cols + j - 1] : 0.0)
                                   - (j < n_cols ? gamma[i * n_cols + j] : 0.0);
    for (int p = 0; p < n_points; ++p) {
        double total[3] = {0.0, 0.0, 0.0};
        for (int image = 0; image <= mirror; ++image) {
            const double sign = image ? -1.0 : 1.0;
            double v[3];
            ring_field_point(points[3 * p], sign * points[3 * p + 1], points[3 * p + 2], n_rows, n_cols,
                             rings, g_span, g_chord, core2, rx, ry, rz, inv, v);
            total[0] += v[0]; total[1] += sign * v[1]; total[2] += v[2];
        }
        out[3 * p] = total[0]; out[3 * p + 1] = total[1]; out[3 * p + 2] = total[2];
    }
    free(buffer);
}

/* LU factorisation with partial pivoting of the row-major n x n matrix a, in place (Doolittle,
   unit lower triangle). Returns 0, or k + 1 if the pivot of column k is zero. Written here rather
   than called from LAPACK: OpenBLAS runs getrs/trsm on its thread pool even at n = 40, and waking
   the pool costs milliseconds on a loaded machine for a solve that takes microseconds. */
int dense_lu_factor(int n, double *a, int *pivots)
{
    for (int k = 0; k < n; ++k) {
        int pivot = k;
        double largest = fabs(a[k * n + k]);
        for (int i = k + 1; i < n; ++i)
            if (fabs(a[i * n + k]) > largest) { largest = fabs(a[i * n + k]); pivot = i; }
        pivots[k] = pivot;
        if (largest == 0.0) return k + 1;
        if (pivot != k)
            for (int j = 0; j < n; ++j) { const double t = a[k * n + j]; a[k * n + j] = a[pivot * n + j]; a[pivot * n + j] = t; }
        const double inverse = 1.0 / a[k * n + k];
        const double *restrict row_k = a + k * n;
        for (int i = k + 1; i < n; ++i) {
            double *restrict row_i = a + i * n;  /* i != k: the rows do not overlap */
            const double factor = row_i[k] * inverse;
            row_i[k] = factor;
            for (int j = k + 1; j < n; ++j) row_i[j] -= factor * row_k[j];
        }
    }
    return 0;
}

/* Solve with the factors of dense_lu_factor; b is row-major n x n_rhs, overwritten. */
void dense_lu_solve(int n, const double *lu, const int *pivots, int n_rhs, double *b)
{
    for (int k = 0; k < n; ++k)
        if (pivots[k] != k)
            for (int r = 0; r < n_rhs; ++r) { const double t = b[k * n_rhs + r]; b[k * n_rhs + r] = b[pivots[k] * n_rhs + r]; b[pivots[k] * n_rhs + r] = t; }
    for (int i = 1; i < n; ++i)
        for (int j = 0; j < i; ++j)
            for (int r = 0; r < n_rhs; ++r) b[i * n_rhs + r] -= lu[i * n + j] * b[j * n_rhs + r];
    for (int i = n - 1; i >= 0; --i) {
        for (int j = i + 1; j < n; ++j)
            for (int r = 0; r < n_rhs; ++r) b[i * n_rhs + r] -= lu[i * n + j] * b[j * n_rhs + r];
        for (int r = 0; r < n_rhs; ++r) b[i * n_rhs + r] /= lu[i * n + i];
    }
}
