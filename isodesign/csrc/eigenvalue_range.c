/* isodesign batched symmetric eigenvalue range: Householder tridiagonalisation + implicit QL. */
#include <float.h>
#include <math.h>

#include "iso_parallel.h"

/* Inlined with a constant n below, so the 6 x 6 case gets fixed-size arrays and unrolled
   loops; the arithmetic, and so every result bit, is the same for any n. */
static inline __attribute__((always_inline)) void iso_range(const double* m, int n, double* lo,
                                                             double* hi) {
  double a[n][n], d[n], e[n];
  int i, j, k, l, iter;
  for (i = 0; i < n; ++i)
    for (j = 0; j < n; ++j) a[i][j] = m[i * n + j];
  for (i = n - 1; i > 0; --i) {
    double h = 0.0, scale = 0.0;
    l = i - 1;
    if (l > 0) {
      for (k = 0; k <= l; ++k) scale += fabs(a[i][k]);
      if (scale == 0.0) {
        e[i] = a[i][l];
      } else {
        double f, g, hh;
        for (k = 0; k <= l; ++k) {
          a[i][k] /= scale;
          h += a[i][k] * a[i][k];
        }
        f = a[i][l];
        g = f >= 0.0 ? -sqrt(h) : sqrt(h);
        e[i] = scale * g;
        h -= f * g;
        a[i][l] = f - g;
        f = 0.0;
        for (j = 0; j <= l; ++j) {
          g = 0.0;
          for (k = 0; k <= j; ++k) g += a[j][k] * a[i][k];
          for (k = j + 1; k <= l; ++k) g += a[k][j] * a[i][k];
          e[j] = g / h;
          f += e[j] * a[i][j];
        }
        hh = f / (h + h);
        for (j = 0; j <= l; ++j) {
          f = a[i][j];
          e[j] = g = e[j] - hh * f;
          for (k = 0; k <= j; ++k) a[j][k] -= f * e[k] + g * a[i][k];
        }
      }
    } else {
      e[i] = a[i][l];
    }
  }
  for (i = 0; i < n; ++i) d[i] = a[i][i];
  for (i = 1; i < n; ++i) e[i - 1] = e[i];
  e[n - 1] = 0.0;
  for (l = 0; l < n; ++l) {
    int mm;
    iter = 0;
    do {
      for (mm = l; mm < n - 1; ++mm) {
        double dd = fabs(d[mm]) + fabs(d[mm + 1]);
        if (fabs(e[mm]) <= DBL_EPSILON * dd) break;
      }
      if (mm != l) {
        double g, r, s, c, p, f, b;
        int underflow = 0;
        if (iter++ == 60) break;
        g = (d[l + 1] - d[l]) / (2.0 * e[l]);
        r = sqrt(g * g + 1.0);
        g = d[mm] - d[l] + e[l] / (g + (g >= 0.0 ? r : -r));
        s = c = 1.0;
        p = 0.0;
        for (i = mm - 1; i >= l; --i) {
          f = s * e[i];
          b = c * e[i];
          e[i + 1] = r = sqrt(f * f + g * g);
          if (r == 0.0) {
            d[i + 1] -= p;
            e[mm] = 0.0;
            underflow = 1;
            break;
          }
          s = f / r;
          c = g / r;
          g = d[i + 1] - p;
          r = (d[i] - g) * s + 2.0 * c * b;
          d[i + 1] = g + (p = s * r);
          g = c * r - b;
        }
        if (underflow) continue;
        d[l] -= p;
        e[l] = g;
        e[mm] = 0.0;
      }
    } while (mm != l);
  }
  *lo = *hi = d[0];
  for (i = 1; i < n; ++i) {
    if (d[i] < *lo) *lo = d[i];
    if (d[i] > *hi) *hi = d[i];
  }
}

typedef struct {
  const double* m;
  int n;
  double *lo, *hi;
} iso_range_batch;

static long iso_range_slice(void* context, long start, long stop) {
  iso_range_batch* t = (iso_range_batch*)context;
  long k;
  if (t->n == 6)
    for (k = start; k < stop; ++k) iso_range(t->m + k * 36, 6, t->lo + k, t->hi + k);
  else
    for (k = start; k < stop; ++k) iso_range(t->m + k * t->n * t->n, t->n, t->lo + k, t->hi + k);
  return 0;
}

/* Eigenvalue extremes of count row-major symmetric n x n matrices (lower triangle read). */
int isodesign_eigenvalue_range(const double* m, long count, int n, double* lo, double* hi,
                               int threads) {
  iso_range_batch batch;
  batch.m = m;
  batch.n = n;
  batch.lo = lo;
  batch.hi = hi;
  iso_parallel_for(iso_range_slice, &batch, count, threads, 256);
  return 0;
}
