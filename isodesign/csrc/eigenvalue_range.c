/* isodesign batched symmetric eigenvalue range: Householder tridiagonalisation + implicit QL,
   and cheap bounds on it (Gershgorin) that tell which ranges need computing. */
#include <float.h>
#include <math.h>
#include <stdlib.h>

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

#define ISO_BOUND_MARGIN 1e-12 /* relative to the largest absolute row sum */

/* The Rayleigh quotient x^T w x / x^T x of the symmetric n x n w for x = column k of w
   (one step of the power iteration from the unit vector e_k); NAN for a zero column. */
static inline __attribute__((always_inline)) double iso_rayleigh(int n, const double* w, int k) {
  double top = 0.0, bottom = 0.0;
  int a, c;
  for (a = 0; a < n; ++a) {
    double row = 0.0;
    for (c = 0; c < n; ++c) row += w[a * n + c] * w[c * n + k];
    top += w[a * n + k] * row;
    bottom += w[a * n + k] * w[a * n + k];
  }
  return bottom > 0.0 ? top / bottom : NAN;
}

/* Bounds on the extreme eigenvalues of the symmetric n x n matrix m (lower triangle read),
   weighted to m[a][b] * (scale[a] * scale[b]) first unless scale is NULL: b[0] <= lambda_min
   <= b[1] and b[2] <= lambda_max <= b[3]. The outer bounds are Gershgorin's discs; the inner
   ones are Rayleigh quotients, which lie between the extremes: those of the unit vectors (the
   diagonal) and of the columns with the largest and the smallest diagonal entry. Wolkowicz and
   Styan's bounds from the mean and the spread of the eigenvalues (trace and |m - mean I|_F)
   tighten both (Linear Algebra Appl. 29, 1980, 471-506). Each is widened by ISO_BOUND_MARGIN
   times the largest absolute row sum, a norm of m: thousands of times the rounding of the
   quotients and of the QL iteration, so the eigenvalues it computes lie inside too. NaN for a
   matrix with a non-finite entry. */
static inline __attribute__((always_inline)) void iso_eigen_bounds(const double* m, int n,
                                                                   const double* scale,
                                                                   double* b) {
  double w[n * n];
  double lowest_outer = INFINITY, lowest_inner = INFINITY;
  double highest_outer = -INFINITY, highest_inner = -INFINITY, norm = 0.0, total = 0.0, margin;
  int a, c, largest = 0, smallest = 0;
  for (a = 0; a < n; ++a)
    for (c = 0; c <= a; ++c) {
      double x = scale ? m[a * n + c] * (scale[a] * scale[c]) : m[a * n + c];
      w[a * n + c] = w[c * n + a] = x;
    }
  for (a = 0; a < n; ++a) {
    double diagonal = w[a * n + a], radius = 0.0;
    for (c = 0; c < n; ++c)
      if (c != a) radius += fabs(w[a * n + c]);
    if (diagonal - radius < lowest_outer) lowest_outer = diagonal - radius;
    if (diagonal < lowest_inner) {
      lowest_inner = diagonal;
      smallest = a;
    }
    if (diagonal > highest_inner) {
      highest_inner = diagonal;
      largest = a;
    }
    if (diagonal + radius > highest_outer) highest_outer = diagonal + radius;
    if (fabs(diagonal) + radius > norm) norm = fabs(diagonal) + radius;
    total += diagonal + radius; /* NaN or infinite with any entry */
  }
  if (!isfinite(total)) {
    b[0] = b[1] = b[2] = b[3] = NAN;
    return;
  }
  for (a = 0; a < 2; ++a) {
    double quotient = iso_rayleigh(n, w, a ? smallest : largest);
    if (quotient < lowest_inner) lowest_inner = quotient; /* false for NAN */
    if (quotient > highest_inner) highest_inner = quotient;
  }
  if (n > 1) { /* Wolkowicz and Styan's bounds from the mean and spread of the eigenvalues */
    double mean = 0.0, spread = 0.0, root = sqrt(n - 1.0);
    for (a = 0; a < n; ++a) mean += w[a * n + a];
    mean /= n;
    for (a = 0; a < n; ++a)
      for (c = 0; c < n; ++c) {
        double x = w[a * n + c] - (a == c ? mean : 0.0);
        spread += x * x;
      }
    spread = sqrt(spread / n);
    if (mean - spread * root > lowest_outer) lowest_outer = mean - spread * root;
    if (mean - spread / root < lowest_inner) lowest_inner = mean - spread / root;
    if (mean + spread / root > highest_inner) highest_inner = mean + spread / root;
    if (mean + spread * root < highest_outer) highest_outer = mean + spread * root;
  }
  margin = ISO_BOUND_MARGIN * norm;
  b[0] = lowest_outer - margin;
  b[1] = lowest_inner + margin;
  b[2] = highest_inner - margin;
  b[3] = highest_outer + margin;
}

typedef struct {
  const double* m;
  const double* scale;
  const unsigned char* where;
  int n;
  double *lo, *hi, *bounds;
} iso_range_batch;

/* The matrices k of [start, stop) with where[k] (all when where is NULL), weighted, in groups
   of ISO_EIGEN_GROUP: each matrix sees the same operations whatever its group. */
static long iso_range_slice(void* context, long start, long stop) {
  iso_range_batch* t = (iso_range_batch*)context;
  long n2 = (long)t->n * t->n, chosen[ISO_EIGEN_GROUP], k = start;
  double lo[ISO_EIGEN_GROUP], hi[ISO_EIGEN_GROUP];
  double* group = (double*)malloc(sizeof(double) * ISO_EIGEN_GROUP * n2);
  if (!group) return 1;
  while (k < stop) {
    int size = 0, g, a, b;
    for (; k < stop && size < ISO_EIGEN_GROUP; ++k) {
      const double* m = t->m + k * n2;
      double* copy = group + size * n2;
      if (t->where && !t->where[k]) continue;
      for (a = 0; a < t->n; ++a)
        for (b = 0; b < t->n; ++b)
          copy[a * t->n + b] = t->scale ? m[a * t->n + b] * (t->scale[a] * t->scale[b])
                                        : m[a * t->n + b];
      chosen[size++] = k;
    }
    if (size == 0) break;
    if (t->n == 6)
      iso_range_group(group, 6, size, lo, hi);
    else
      iso_range_group(group, t->n, size, lo, hi);
    for (g = 0; g < size; ++g) {
      t->lo[chosen[g]] = lo[g];
      t->hi[chosen[g]] = hi[g];
    }
  }
  free(group);
  return 0;
}

static long iso_bounds_slice(void* context, long start, long stop) {
  iso_range_batch* t = (iso_range_batch*)context;
  long n2 = (long)t->n * t->n, k;
  for (k = start; k < stop; ++k) {
    if (t->n == 6)
      iso_eigen_bounds(t->m + k * 36, 6, t->scale, t->bounds + 4 * k);
    else
      iso_eigen_bounds(t->m + k * n2, t->n, t->scale, t->bounds + 4 * k);
  }
  return 0;
}

/* Eigenvalue extremes of count row-major symmetric n x n matrices (lower triangle read),
   each weighted to m[a][b] * (scale[a] * scale[b]) first unless scale is NULL, computed only
   where where[k] is non-zero (every matrix when where is NULL; lo and hi are left untouched
   elsewhere). Non-zero if memory ran out. */
int isodesign_eigenvalue_range(const double* m, long count, int n, const double* scale,
                               const unsigned char* where, double* lo, double* hi,
                               int threads) {
  iso_range_batch batch;
  batch.m = m;
  batch.n = n;
  batch.scale = scale;
  batch.where = where;
  batch.lo = lo;
  batch.hi = hi;
  batch.bounds = 0;
  return iso_parallel_for(iso_range_slice, &batch, count, threads, 256) != 0;
}

/* iso_eigen_bounds of count row-major symmetric n x n matrices into bounds (count x 4). */
int isodesign_eigenvalue_bounds(const double* m, long count, int n, const double* scale,
                                double* bounds, int threads) {
  iso_range_batch batch;
  batch.m = m;
  batch.n = n;
  batch.scale = scale;
  batch.where = 0;
  batch.lo = batch.hi = 0;
  batch.bounds = bounds;
  iso_parallel_for(iso_bounds_slice, &batch, count, threads, 1024);
  return 0;
}
