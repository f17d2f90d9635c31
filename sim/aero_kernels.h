/* The C kernels of aerolang.sim.aero_ckernel; this text is also cffi's cdef, so it holds
   declarations only (no preprocessor lines). */
void bs_segments(int n_points, const double *points, int n_segments, const double *a,
                 const double *b, double core2, int mirror, double *out);
void bs_semi_infinite(int n_points, const double *points, int n_segments, const double *a,
                      const double *direction, double core2, int mirror, double *out);
void bs_ring_lattice(int n_points, const double *points, int n_rows, int n_cols, const double *rings,
                     int steady_wake, const double *direction, double core2, int mirror, double *out);
void bs_ring_field(int n_points, const double *points, int n_rows, int n_cols, const double *rings,
                   const double *gamma, double core2, int mirror, double *out);
int dense_lu_factor(int n, double *a, int *pivots);
void dense_lu_solve(int n, const double *lu, const int *pivots, int n_rhs, double *b);
