/* isodesign batched singular value range: one-sided (Hestenes) Jacobi, m x k, m >= k. */
#include <float.h>
#include <math.h>

#include "iso_parallel.h"

#define ISO_SV_ROWS 64
#define ISO_SV_COLUMNS 6
#define ISO_SV_SWEEPS 60

/* Smallest and largest singular values of the row-major m x k matrix x. Column pairs are
   rotated until each pair is orthogonal to m * eps relative to its norms; the column norms are
   then the singular values (no Gram matrix is formed, so small ones keep their accuracy, and
   are to full relative precision when the ill-conditioning is in the column scaling). The
   matrix is first scaled by a power of two (exactly) so that no square over- or underflows
   needlessly. Returns 1, with NaN extremes, if x has a non-finite entry. */
static int iso_singular(const double* x, int m, int k, double* lo, double* hi) {
  double a[ISO_SV_COLUMNS][ISO_SV_ROWS], largest = 0.0, unit, tolerance = m * DBL_EPSILON;
  int i, j, r, sweep, exponent;
  for (r = 0; r < m; ++r)
    for (j = 0; j < k; ++j) {
      double v = fabs(x[r * k + j]);
      if (!(v <= DBL_MAX)) {
        *lo = *hi = NAN;
        return 1;
      }
      if (v > largest) largest = v;
    }
  if (largest == 0.0) {
    *lo = *hi = 0.0;
    return 0;
  }
  frexp(largest, &exponent);
  unit = ldexp(1.0, -exponent);
  for (r = 0; r < m; ++r)
    for (j = 0; j < k; ++j) a[j][r] = x[r * k + j] * unit;
  for (sweep = 0; sweep < ISO_SV_SWEEPS; ++sweep) {
    int rotated = 0;
    for (i = 0; i < k - 1; ++i)
      for (j = i + 1; j < k; ++j) {
        double alpha = 0.0, beta = 0.0, gamma = 0.0, zeta, t, c, s;
        for (r = 0; r < m; ++r) {
          alpha += a[i][r] * a[i][r];
          beta += a[j][r] * a[j][r];
          gamma += a[i][r] * a[j][r];
        }
        if (fabs(gamma) <= tolerance * sqrt(alpha) * sqrt(beta)) continue;
        rotated = 1;
        zeta = (beta - alpha) / (2.0 * gamma);
        if (fabs(zeta) < 1e150)
          t = (zeta >= 0.0 ? 1.0 : -1.0) / (fabs(zeta) + sqrt(1.0 + zeta * zeta));
        else
          t = 0.5 / zeta;
        c = 1.0 / sqrt(1.0 + t * t);
        s = c * t;
        for (r = 0; r < m; ++r) {
          double u = a[i][r], w = a[j][r];
          a[i][r] = c * u - s * w;
          a[j][r] = s * u + c * w;
        }
      }
    if (!rotated) break;
  }
  *lo = INFINITY;
  *hi = 0.0;
  for (j = 0; j < k; ++j) {
    double norm = 0.0;
    for (r = 0; r < m; ++r) norm += a[j][r] * a[j][r];
    norm = sqrt(norm);
    if (norm < *lo) *lo = norm;
    if (norm > *hi) *hi = norm;
  }
  *lo = ldexp(*lo, exponent);
  *hi = ldexp(*hi, exponent);
  return 0;
}

typedef struct {
  const double* x;
  int m, k;
  double *lo, *hi;
} iso_singular_batch;

static long iso_singular_slice(void* context, long start, long stop) {
  iso_singular_batch* t = (iso_singular_batch*)context;
  long i, bad = 0;
  for (i = start; i < stop; ++i)
    bad += iso_singular(t->x + i * t->m * t->k, t->m, t->k, t->lo + i, t->hi + i);
  return bad;
}

/* Singular value extremes of count row-major m x k matrices (k <= m <= ISO_SV_ROWS,
   1 <= k <= ISO_SV_COLUMNS) on threads. Returns the number of matrices with a non-finite
   entry (their extremes are NaN), or -1 for a shape out of range. */
long isodesign_singular_value_range(const double* x, long count, int m, int k, double* lo,
                                    double* hi, int threads) {
  iso_singular_batch batch;
  if (k < 1 || k > ISO_SV_COLUMNS || m < k || m > ISO_SV_ROWS) return -1;
  batch.x = x;
  batch.m = m;
  batch.k = k;
  batch.lo = lo;
  batch.hi = hi;
  return iso_parallel_for(iso_singular_slice, &batch, count, threads, 256);
}
