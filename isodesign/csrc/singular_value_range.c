/* isodesign batched singular value range: one-sided (Hestenes) Jacobi, m x k, m >= k. */
#include <float.h>
#include <math.h>

#include "iso_parallel.h"

#define ISO_SV_ROWS 64
#define ISO_SV_COLUMNS 6
#define ISO_SV_SWEEPS 60
#define ISO_SV_GROUP 4 /* matrices rotated in lockstep, so their dependent chains overlap */

typedef struct {
  double a[ISO_SV_COLUMNS][ISO_SV_ROWS];
  int exponent, loaded, busy; /* loaded: to rotate (a finite non-zero matrix); busy: still rotating */
} iso_sv;

/* Load the row-major m x k x, scaled by a power of two (exactly) so that no square over- or
   underflows needlessly; 0 if it needs no rotation (extremes already in lo, hi: NaN for a
   non-finite entry, 0 for a zero matrix), else 1. */
static inline __attribute__((always_inline)) int iso_sv_load(const double* x, int m, int k,
                                                             iso_sv* v, double* lo, double* hi) {
  double largest = 0.0, unit;
  int r, j;
  for (r = 0; r < m; ++r)
    for (j = 0; j < k; ++j) {
      double value = fabs(x[r * k + j]);
      if (!(value <= DBL_MAX)) {
        *lo = *hi = NAN;
        return 0;
      }
      if (value > largest) largest = value;
    }
  if (largest == 0.0) {
    *lo = *hi = 0.0;
    return 0;
  }
  frexp(largest, &v->exponent);
  unit = ldexp(1.0, -v->exponent);
  for (r = 0; r < m; ++r)
    for (j = 0; j < k; ++j) v->a[j][r] = x[r * k + j] * unit;
  return 1;
}

/* Rotate columns i and j of v unless orthogonal to tolerance relative to their norms; 1 if
   it rotated. */
static inline __attribute__((always_inline)) int iso_sv_rotate(iso_sv* v, int m, int i, int j,
                                                               double tolerance) {
  double alpha = 0.0, beta = 0.0, gamma = 0.0, zeta, t, c, s;
  int r;
  for (r = 0; r < m; ++r) {
    alpha += v->a[i][r] * v->a[i][r];
    beta += v->a[j][r] * v->a[j][r];
    gamma += v->a[i][r] * v->a[j][r];
  }
  if (fabs(gamma) <= tolerance * sqrt(alpha) * sqrt(beta)) return 0;
  zeta = (beta - alpha) / (2.0 * gamma);
  if (fabs(zeta) < 1e150)
    t = (zeta >= 0.0 ? 1.0 : -1.0) / (fabs(zeta) + sqrt(1.0 + zeta * zeta));
  else
    t = 0.5 / zeta;
  c = 1.0 / sqrt(1.0 + t * t);
  s = c * t;
  for (r = 0; r < m; ++r) {
    double u = v->a[i][r], w = v->a[j][r];
    v->a[i][r] = c * u - s * w;
    v->a[j][r] = s * u + c * w;
  }
  return 1;
}

/* Smallest and largest singular values of count (<= ISO_SV_GROUP) consecutive row-major
   m x k matrices. Column pairs are rotated until each pair is orthogonal to m * eps relative
   to its norms; the column norms are then the singular values (no Gram matrix is formed, so
   small ones keep their accuracy, and are to full relative precision when the
   ill-conditioning is in the column scaling). Each matrix sees exactly the operations it
   would alone: the group only interleaves them. Returns the number with a non-finite entry
   (NaN extremes). */
static inline __attribute__((always_inline)) int iso_singular_group(const double* x, int m,
                                                                    int k, int count,
                                                                    double* lo, double* hi) {
  iso_sv v[ISO_SV_GROUP];
  double tolerance = m * DBL_EPSILON;
  int g, i, j, r, sweep, busy = 0, bad = 0;
  for (g = 0; g < count; ++g) {
    v[g].loaded = v[g].busy = iso_sv_load(x + g * m * k, m, k, &v[g], lo + g, hi + g);
    bad += !v[g].loaded && isnan(lo[g]);
    busy |= v[g].busy;
  }
  for (sweep = 0; sweep < ISO_SV_SWEEPS && busy; ++sweep) {
    int rotated[ISO_SV_GROUP] = {0};
    for (i = 0; i < k - 1; ++i)
      for (j = i + 1; j < k; ++j)
        for (g = 0; g < count; ++g)
          if (v[g].busy) rotated[g] |= iso_sv_rotate(&v[g], m, i, j, tolerance);
    busy = 0;
    for (g = 0; g < count; ++g) {
      v[g].busy &= rotated[g];
      busy |= v[g].busy;
    }
  }
  for (g = 0; g < count; ++g) {
    double smallest = INFINITY, largest = 0.0;
    if (!v[g].loaded) continue;
    for (j = 0; j < k; ++j) {
      double norm = 0.0;
      for (r = 0; r < m; ++r) norm += v[g].a[j][r] * v[g].a[j][r];
      norm = sqrt(norm);
      if (norm < smallest) smallest = norm;
      if (norm > largest) largest = norm;
    }
    lo[g] = ldexp(smallest, v[g].exponent);
    hi[g] = ldexp(largest, v[g].exponent);
  }
  return bad;
}

typedef struct {
  const double* x;
  int m, k;
  double *lo, *hi;
} iso_singular_batch;

static long iso_singular_slice(void* context, long start, long stop) {
  iso_singular_batch* t = (iso_singular_batch*)context;
  long i, bad = 0;
  for (i = start; i < stop; i += ISO_SV_GROUP) {
    int size = stop - i < ISO_SV_GROUP ? (int)(stop - i) : ISO_SV_GROUP;
    if (t->m == 6 && t->k == 3) /* the linear or angular part of a 6-joint arm's E */
      bad += iso_singular_group(t->x + i * 18, 6, 3, size, t->lo + i, t->hi + i);
    else
      bad += iso_singular_group(t->x + i * t->m * t->k, t->m, t->k, size, t->lo + i, t->hi + i);
  }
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
