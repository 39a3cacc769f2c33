/* isodesign batched symmetric eigenvalue range: Householder tridiagonalisation + implicit QL. */
#include <float.h>
#include <math.h>

#include "iso_parallel.h"

/* Householder reduction of the symmetric n x n m to the tridiagonal (d, e), e[n - 1] = 0.
   Inlined with a constant n below, so the 6 x 6 case gets fixed-size arrays and unrolled
   loops; the arithmetic, and so every result bit, is the same for any n. */
static inline __attribute__((always_inline)) void iso_tridiagonal(const double* m, int n,
                                                                   double* d, double* e) {
  double a[n][n];
  int i, j, k, l;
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
}

#define ISO_EIGEN_MAX 64 /* largest matrix (EIGEN_MAX_SIZE of spectra.py) */
#define ISO_EIGEN_GROUP 3 /* matrices whose QL iterations are interleaved */

/* The implicit QL iteration of one tridiagonal matrix as a sequence of small steps, so that
   the steps of several matrices can alternate: their dependent square roots and divisions
   then overlap in the processor. Each matrix still sees exactly the operations of the plain
   loop (tqli): the same results, bit for bit. */
typedef struct {
  double d[ISO_EIGEN_MAX], e[ISO_EIGEN_MAX];
  double g, s, c, p;
  int n, l, mm, i, iter, phase; /* phase: 0 find the next split, 1 rotate at i, 2 done */
} iso_ql;

static inline void iso_ql_step(iso_ql* q) {
  double* d = q->d;
  double* e = q->e;
  if (q->phase == 0) {
    int mm, l = q->l;
    double g, r;
    for (mm = l; mm < q->n - 1; ++mm) {
      double dd = fabs(d[mm]) + fabs(d[mm + 1]);
      if (fabs(e[mm]) <= DBL_EPSILON * dd) break;
    }
    if (mm == l || q->iter++ == 60) { /* d[l] has converged (or given up): next l */
      q->iter = 0;
      if (++q->l == q->n) q->phase = 2;
      return;
    }
    g = (d[l + 1] - d[l]) / (2.0 * e[l]);
    r = sqrt(g * g + 1.0);
    q->g = d[mm] - d[l] + e[l] / (g + (g >= 0.0 ? r : -r));
    q->s = q->c = 1.0;
    q->p = 0.0;
    q->mm = mm;
    q->i = mm - 1;
    q->phase = 1;
    return;
  }
  {
    int i = q->i;
    double f = q->s * e[i], b = q->c * e[i], g = q->g, r, s, c;
    e[i + 1] = r = sqrt(f * f + g * g);
    if (r == 0.0) { /* underflow: search again from the same l */
      d[i + 1] -= q->p;
      e[q->mm] = 0.0;
      q->phase = 0;
      return;
    }
    q->s = s = f / r;
    q->c = c = g / r;
    g = d[i + 1] - q->p;
    r = (d[i] - g) * s + 2.0 * c * b;
    d[i + 1] = g + (q->p = s * r);
    q->g = c * r - b;
    if (--q->i < q->l) {
      d[q->l] -= q->p;
      e[q->l] = q->g;
      e[q->mm] = 0.0;
      q->phase = 0;
    }
  }
}

/* Extreme eigenvalues of count consecutive symmetric n x n matrices, ISO_EIGEN_GROUP at a time. */
static inline __attribute__((always_inline)) void iso_range_group(const double* m, int n,
                                                                   long count, double* lo,
                                                                   double* hi) {
  iso_ql q[ISO_EIGEN_GROUP];
  int busy, g, i;
  for (g = 0; g < count; ++g) {
    iso_tridiagonal(m + g * n * n, n, q[g].d, q[g].e);
    q[g].n = n;
    q[g].l = q[g].iter = q[g].phase = 0;
  }
  do {
    busy = 0;
    for (g = 0; g < count; ++g)
      if (q[g].phase != 2) {
        iso_ql_step(&q[g]);
        busy = 1;
      }
  } while (busy);
  for (g = 0; g < count; ++g) {
    double* d = q[g].d;
    lo[g] = hi[g] = d[0];
    for (i = 1; i < n; ++i) {
      if (d[i] < lo[g]) lo[g] = d[i];
      if (d[i] > hi[g]) hi[g] = d[i];
    }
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
  for (k = start; k < stop; k += ISO_EIGEN_GROUP) {
    long size = stop - k < ISO_EIGEN_GROUP ? stop - k : ISO_EIGEN_GROUP;
    if (t->n == 6)
      iso_range_group(t->m + k * 36, 6, size, t->lo + k, t->hi + k);
    else
      iso_range_group(t->m + k * t->n * t->n, t->n, size, t->lo + k, t->hi + k);
  }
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
